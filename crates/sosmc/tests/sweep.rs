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
        for p in Param::ALL {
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
