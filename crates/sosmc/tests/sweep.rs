//! The pole-grid sweep: axes parse or are refused by name, a cell at a
//! preset's poles flies that preset's run, right-half-plane cells are marked,
//! the pair's four parameters agree with each other, shards merge to the whole.

use sosmc::batch::{self, Part, Shard, Spec, Status};
use sosmc::sweep::{Axis, Coords, Param, Sweep};
use sosmc::{Design, Preset, Scenario};

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

fn short() -> Scenario {
    let mut sc = Scenario::default();
    sc.duration = 8.0;
    sc
}

fn axis(s: &str) -> Axis {
    Axis::parse(s).unwrap_or_else(|e| panic!("{s}: {e}"))
}

#[test]
fn axes_parse_either_way_and_bad_ones_are_named() {
    let a = axis("real=0.5:-3:8");
    assert_eq!(a.param, Param::Real);
    let v = a.values();
    assert_eq!(v.len(), 8);
    assert_eq!((v[0], v[7]), (0.5, -3.0));
    assert!(v.windows(2).all(|w| w[1] < w[0]), "descending: {v:?}");
    assert_eq!(axis("im=2:2:1").values(), [2.0]);
    for (bad, needle) in [
        ("re=-2:-2:5", "FROM = TO"),
        ("re=-2:-3:0", "count must be 1..=200"),
        ("re=-2:-3:201", "count must be 1..=200"),
        ("foo=-2:-3:4", "unknown axis `foo`"),
        ("re=-2:-3", "FROM:TO:COUNT"),
        ("re=-2:x:3", "`x` is not a finite number"),
        ("re", "NAME=FROM:TO:COUNT"),
    ] {
        let e = Axis::parse(bad).unwrap_err();
        assert!(e.contains(needle), "{bad}: {e}");
    }
}

#[test]
fn the_pair_parameters_agree() {
    let (d, c) = Coords::design(-0.5, [(Param::Re, -2.2), (Param::Im, 2.2)]).expect("a pair");
    assert_eq!(d, Preset::Eq19Complex.design());
    for (given, _) in [
        ([(Param::Zeta, c.zeta), (Param::Wn, c.wn)], "zeta, wn"),
        ([(Param::Re, c.re), (Param::Zeta, c.zeta)], "re, zeta"),
        ([(Param::Re, c.re), (Param::Wn, c.wn)], "re, wn"),
        ([(Param::Im, c.im), (Param::Zeta, c.zeta)], "im, zeta"),
        ([(Param::Im, c.im), (Param::Wn, c.wn)], "im, wn"),
    ] {
        let (_, c2) = Coords::design(-0.5, given).expect("a pair");
        for p in Param::DESIGN {
            assert!(
                (c2.get(p) - c.get(p)).abs() < 1e-12,
                "{given:?}: {p} {} vs {}",
                c2.get(p),
                c.get(p)
            );
        }
    }
    // ζ > 1: two real poles −ζωn ± ωn√(ζ² − 1).
    let (d, c) = Coords::design(-1.0, [(Param::Zeta, 1.25), (Param::Wn, 2.0)]).expect("reals");
    assert_eq!(d, Design::RealPoles([-1.0, -1.0, -4.0]));
    assert_eq!((c.im, c.zeta, c.wn, c.real), (0.0, 1.25, 2.0, -1.0));
    // No pair: an imaginary part larger than ωn, or ζ ≥ 1 with an imaginary part.
    assert!(Coords::design(-1.0, [(Param::Im, 3.0), (Param::Wn, 2.0)]).is_none());
    assert!(Coords::design(-1.0, [(Param::Im, 1.0), (Param::Zeta, 1.0)]).is_none());
}

fn sweep(x: &str, y: &str, hold: &[(Param, f64)]) -> Sweep {
    Sweep {
        base: short(),
        x: axis(x),
        y: axis(y),
        hold: hold.to_vec(),
    }
}

#[test]
fn a_cell_at_a_preset_flies_that_presets_run() {
    // The x axis starts at −0.5 and the y axis at −2.2 with im = 2.2 held:
    // cell (0, 0) is eq19-complex; (λ+2)³ is cell (0, 0) of the second sweep.
    let a = sweep("real=-0.5:-1.5:3", "re=-2.2:-3.2:2", &[(Param::Im, 2.2)]);
    let b = sweep("real=-2:-3:2", "re=-2:-3:2", &[(Param::Im, 0.0)]);
    for (sw, preset) in [(a, Preset::Eq19Complex), (b, Preset::Reference)] {
        let spec = Spec::Sweep(Box::new(sw));
        let row = batch::run_one(&spec, 0).expect("cell 0");
        let own = batch::run_one(
            &Spec::List(vec![batch::Variant {
                name: "sweep".into(),
                scenario: short().with_preset(preset),
            }]),
            0,
        )
        .expect("the preset's run");
        assert_eq!(row.status, Status::Ok, "{}: {}", preset.name(), row.reason);
        assert_eq!(row.metrics, own.metrics, "{}", preset.name());
    }
}

#[test]
fn right_half_plane_cells_are_marked_unstable() {
    let sw = sweep("real=0.5:-1:2", "re=-2:-2.5:2", &[(Param::Im, 2.0)]);
    assert!(sw.validate().is_ok());
    let spec = Spec::Sweep(Box::new(sw));
    let rows = batch::run_serial(&spec, 0..spec.len());
    let status: Vec<Status> = rows.iter().map(|r| r.status).collect();
    assert_eq!(
        status,
        [Status::Unstable, Status::Ok, Status::Unstable, Status::Ok]
    );
    // The columns: ix, iy, real, re, im, zeta, wn.
    assert_eq!(&rows[2].params[..5], &[0.0, 1.0, 0.5, -2.5, 2.0]);
}

#[test]
fn the_base_design_fills_what_is_not_given() {
    // The paper's default design is (λ+2)³: real −2 and a pair at −2 with im 0.
    let sw = sweep("re=-1:-2:2", "wn=1:2:2", &[]);
    assert!(
        sw.from_base()
            .iter()
            .any(|(p, v)| *p == Param::Real && *v == -2.0)
    );
    let sw = sweep("real=-1:-2:2", "re=-1:-2:2", &[]);
    assert_eq!(sw.from_base(), [(Param::Im, 0.0)]);
    let bad = sweep("re=-1:-2:2", "wn=1:2:2", &[(Param::Im, 1.0)]);
    assert_eq!(bad.validate().unwrap_err().0, "hold");
    let bad = sweep("re=-1:-2:2", "wn=1:2:2", &[(Param::Re, 1.0)]);
    assert!(bad.validate().unwrap_err().1.contains("is an axis"));
    let mut same = sweep("re=-1:-2:2", "wn=1:2:2", &[]);
    same.y = axis("re=-3:-4:2");
    assert!(same.validate().unwrap_err().1.contains("both axes"));
}

#[test]
fn sweep_shards_merge_to_the_whole() {
    let spec = Spec::Sweep(Box::new(sweep(
        "real=0.3:-1:3",
        "re=-2:-3:2",
        &[(Param::Zeta, 0.7)],
    )));
    let whole = Part {
        batch: spec.header(None),
        rows: batch::run_serial(&spec, 0..spec.len()),
    };
    let parts: Vec<batch::PartFile> = (1..=2)
        .map(|index| {
            let s = Shard { index, count: 2 };
            let p = Part {
                batch: spec.header(Some(s)),
                rows: batch::run_serial(&spec, s.indices(spec.len())),
            };
            batch::PartFile {
                name: format!("p{index}.csv"),
                text: p.to_csv(),
                sidecar: Some(p.csv_sidecar()),
            }
        })
        .collect();
    let merged = batch::merge_files(&parts).expect("merges");
    assert_eq!(merged.text, whole.to_csv());
    assert_eq!(merged.sidecar, Some(whole.csv_sidecar()));
    assert!(whole.to_csv().starts_with("run,group,ix,iy,"));
    assert!(whole.csv_sidecar().contains("\"kind\": \"sweep\""));
}

#[test]
fn every_shape_at_one_speed_is_one_grid() {
    // a2 × a1 with ω0 held at 2: each cell's polynomial is
    // λ³ + a2·2 λ² + a1·4 λ + 8; a2·a1 ≤ 1 is not Hurwitz and names no design.
    let sw = sweep("a2=0.5:3:2", "a1=1:3:2", &[(Param::Omega0, 2.0)]);
    sw.validate().expect("a shape grid");
    assert!(sw.from_base().is_empty(), "{:?}", sw.from_base());
    let (bad, good) = (sw.cell(0), sw.cell(3));
    assert!(bad.design.is_none(), "a2·a1 = 0.5 is not Hurwitz");
    assert!(
        sw.job(0)
            .scenario
            .unwrap_err()
            .to_string()
            .contains("no Hurwitz design")
    );
    let d = good.design.expect("a2·a1 = 9 is Hurwitz");
    let c = d.cubic();
    assert_eq!((c.p2, c.p1, c.p0), (6.0, 12.0, 8.0));
    assert_eq!(
        (good.coords.omega0, good.coords.a2, good.coords.a1),
        (2.0, 3.0, 3.0)
    );
    // (λ+2)³: the pole coordinates of the same cell.
    assert!((good.coords.real + 2.0).abs() < 1e-5, "{:?}", good.coords);
}

#[test]
fn one_shape_over_speed_retimes_the_base_and_keeps_it_at_its_own_speed() {
    let base = short().with_preset(Preset::S33);
    let own = Coords::of(&base.controller.placement.x_theta);
    let x = axis(&format!("omega0={}:2:2", own.omega0));
    let y = Sweep::one_cell_y(&base, &x, &[]);
    assert_eq!((y.param, y.count, y.from), (Param::A2, 1, own.a2));
    let sw = Sweep {
        base: base.clone(),
        x,
        y,
        hold: vec![],
    };
    sw.validate().expect("an ω0 line");
    assert_eq!(sw.cell(0).design, Some(base.controller.placement.x_theta));
    let at2 = sw.cell(1).design.expect("s33 at ω0 = 2");
    assert_eq!(
        at2,
        sosmc::control::shape::retime(&base.controller.placement.x_theta, 2.0).unwrap()
    );
    let spec = Spec::Sweep(Box::new(sw));
    let row = batch::run_one(&spec, 0).expect("cell 0");
    let alone = batch::run_one(
        &Spec::List(vec![batch::Variant {
            name: "sweep".into(),
            scenario: base,
        }]),
        0,
    )
    .expect("s33's run");
    assert_eq!(row.metrics, alone.metrics);
    // The columns end with omega0, a2, a1.
    assert_eq!(row.params[7], own.omega0);
    assert_eq!(row.params.len(), sosmc::sweep::PARAM_COLUMNS.len());
}

#[test]
fn the_two_families_do_not_mix() {
    let e = sweep("omega0=1:2:2", "zeta=0.5:0.7:2", &[])
        .validate()
        .unwrap_err();
    assert_eq!(e.0, "y");
    assert!(e.1.contains("different families"), "{}", e.1);
    let e = sweep("real=-1:-2:2", "re=-1:-2:2", &[(Param::A2, 2.0)])
        .validate()
        .unwrap_err();
    assert_eq!(e.0, "hold");
    assert!(axis("a1=1:4:3").param == Param::A1);
    assert!(
        Axis::parse("omega=1:2:2")
            .unwrap_err()
            .contains("omega0, a2, a1")
    );
}
