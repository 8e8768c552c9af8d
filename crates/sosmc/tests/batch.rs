//! The batch engine's promises: a run depends only on the batch and its index,
//! shards put back together are the whole, and bad parts are refused by name.

use sosmc::batch::{self, Cell, Part, PartFile, Shard, Spec, Status, Variant};
use sosmc::montecarlo::MonteCarlo;
use sosmc::{Preset, Scenario};

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

/// The paper's scenario cut to its first 12 s (two setpoint switches), to keep
/// the tests quick.
fn short(p: Preset) -> Scenario {
    let mut sc = Scenario::default().with_preset(p);
    sc.duration = 12.0;
    sc
}

fn study(draws: usize, spread: f64, seed: u64) -> Spec {
    Spec::MonteCarlo(MonteCarlo::new(
        draws,
        spread,
        seed,
        vec![
            Variant {
                name: "S33".into(),
                scenario: short(Preset::S33),
            },
            Variant {
                name: "reference".into(),
                scenario: short(Preset::Reference),
            },
        ],
    ))
}

/// A CSV part file as `sosmc --csv` writes it: the table and its sidecar.
fn csv_file(name: String, p: &Part) -> PartFile {
    PartFile {
        name,
        text: p.to_csv(),
        sidecar: Some(p.csv_sidecar()),
    }
}

/// The merged text (the form of the parts).
fn merge_texts(parts: &[PartFile]) -> Result<String, String> {
    batch::merge_files(parts).map(|m| m.text)
}

fn whole(spec: &Spec) -> Part {
    Part {
        batch: spec.header(None),
        rows: batch::run_serial(spec, 0..spec.len()),
    }
}

#[test]
fn seeded_studies_reproduce_and_seeds_matter() {
    let a = whole(&study(3, 20.0, 7));
    let b = whole(&study(3, 20.0, 7));
    assert_eq!(a.to_csv(), b.to_csv());
    let c = whole(&study(3, 20.0, 8));
    assert_ne!(a.rows[0].params, c.rows[0].params);
    assert_ne!(a.batch.fingerprint, c.batch.fingerprint);
    // Both variants fly the same plant on each draw.
    for d in 0..3 {
        assert_eq!(a.rows[2 * d].params, a.rows[2 * d + 1].params);
        assert_eq!(a.rows[2 * d].group, "S33");
        assert_eq!(a.rows[2 * d + 1].group, "reference");
    }
}

#[test]
fn draws_stay_within_the_spread() {
    let Spec::MonteCarlo(mc) = study(200, 30.0, 1) else {
        unreachable!()
    };
    let (mut lo, mut hi) = (f64::MAX, f64::MIN);
    for d in 0..200 {
        for f in mc.draw(d).factors {
            assert!((0.7..=1.3).contains(&f), "draw {d}: factor {f}");
            lo = lo.min(f);
            hi = hi.max(f);
        }
    }
    // 2000 uniform factors reach close to both ends.
    assert!(lo < 0.72 && hi > 1.28, "{lo} {hi}");
}

#[test]
fn spread_zero_gives_copies_of_the_nominal_run() {
    let spec = study(3, 0.0, 99);
    let rows = batch::run_serial(&spec, 0..spec.len());
    for (v, p) in [(0, Preset::S33), (1, Preset::Reference)] {
        let nominal = sosmc::run(&short(p)).expect("valid");
        let want: Vec<Cell> = sosmc::table::metric_rows(&nominal.metrics)
            .into_iter()
            .map(|r| r.reading.into())
            .collect();
        for d in 0..3 {
            let r = &rows[2 * d + v];
            assert_eq!(r.status, Status::Ok);
            assert_eq!(r.metrics, want, "draw {d} variant {v}");
        }
    }
}

#[test]
fn shards_merged_are_the_whole_byte_for_byte() {
    let spec = study(4, 25.0, 3);
    let all = whole(&spec);
    for count in [1, 2, 3] {
        let parts: Vec<Part> = (1..=count)
            .map(|index| {
                let s = Shard { index, count };
                Part {
                    batch: spec.header(Some(s)),
                    rows: batch::run_serial(&spec, s.indices(spec.len())),
                }
            })
            .collect();
        // Given in any order.
        let csv: Vec<PartFile> = parts
            .iter()
            .rev()
            .enumerate()
            .map(|(i, p)| csv_file(format!("part{i}.csv"), p))
            .collect();
        let merged = batch::merge_files(&csv).expect("merges");
        assert_eq!(merged.text, all.to_csv(), "{count} shards");
        assert_eq!(merged.sidecar, Some(all.csv_sidecar()), "{count} shards");
        let json: Vec<PartFile> = parts
            .iter()
            .enumerate()
            .map(|(i, p)| PartFile {
                name: format!("part{i}.json"),
                text: p.to_json(),
                sidecar: None,
            })
            .collect();
        assert_eq!(
            merge_texts(&json).expect("merges"),
            all.to_json(),
            "{count} shards"
        );
    }
}

fn parts_of(spec: &Spec, count: usize) -> Vec<PartFile> {
    (1..=count)
        .map(|index| {
            let s = Shard { index, count };
            let p = Part {
                batch: spec.header(Some(s)),
                rows: batch::run_serial(spec, s.indices(spec.len())),
            };
            csv_file(format!("part{index}.csv"), &p)
        })
        .collect()
}

#[test]
fn bad_merges_are_refused_by_name() {
    let spec = study(2, 10.0, 5);
    let parts = parts_of(&spec, 2);
    let other = parts_of(&study(2, 10.0, 6), 2);

    let e = merge_texts(&parts[..1]).unwrap_err();
    assert!(e.contains("missing part: shard 2/2"), "{e}");

    let e = merge_texts(&[parts[0].clone(), other[1].clone()]).unwrap_err();
    assert!(
        e.contains("part2.csv") && e.contains("another batch"),
        "{e}"
    );

    let e = merge_texts(&[parts[0].clone(), parts[0].clone()]).unwrap_err();
    assert!(e.contains("given twice"), "{e}");

    // A part cut short (a shard stopped early).
    let mut cut = parts[1].clone();
    let keep: Vec<&str> = cut.text.lines().take(2).collect();
    cut.text = keep.join("\n") + "\n";
    let e = merge_texts(&[parts[0].clone(), cut]).unwrap_err();
    assert!(
        e.contains("part2.csv") && e.contains("holds 1 of shard 2/2's 2 runs"),
        "{e}"
    );

    let e = merge_texts(&[PartFile {
        name: "x.txt".into(),
        text: "hello".into(),
        sidecar: None,
    }])
    .unwrap_err();
    assert!(e.contains("x.txt"), "{e}");

    let e = merge_texts(&[csv_file("whole.csv".into(), &whole(&spec))]).unwrap_err();
    assert!(e.contains("whole batch"), "{e}");

    // A CSV without the sidecar that names its batch, or beside another's.
    let mut bare = parts[1].clone();
    bare.sidecar = None;
    let e = merge_texts(&[parts[0].clone(), bare]).unwrap_err();
    assert!(e.contains("part2.csv") && e.contains("no sidecar"), "{e}");
    let mut swapped = parts[1].clone();
    swapped.sidecar = other[1].sidecar.clone();
    let e = merge_texts(&[parts[0].clone(), swapped]).unwrap_err();
    assert!(
        e.contains("part2.csv") && e.contains("another batch"),
        "{e}"
    );
    let sweep = Spec::Sweep(Box::new(sosmc::sweep::Sweep {
        base: short(Preset::S33),
        x: sosmc::sweep::Axis::parse("real=-1:-2:2").expect("an axis"),
        y: sosmc::sweep::Axis::parse("re=-2:-3:1").expect("an axis"),
        hold: vec![],
    }));
    let mut foreign = parts[1].clone();
    foreign.sidecar = Some(
        Part {
            batch: sweep.header(Some(Shard { index: 2, count: 2 })),
            rows: vec![],
        }
        .csv_sidecar(),
    );
    let e = merge_texts(&[parts[0].clone(), foreign]).unwrap_err();
    assert!(e.contains("part2.csv") && e.contains("column line"), "{e}");
    let mut old = parts[1].clone();
    old.text = format!("# sosmc montecarlo version 0.1.0\n{}", old.text);
    let e = merge_texts(&[parts[0].clone(), old]).unwrap_err();
    assert!(e.contains("part2.csv") && e.contains("# sosmc"), "{e}");

    let json = Part {
        batch: spec.header(Some(Shard { index: 1, count: 2 })),
        rows: vec![],
    }
    .to_json();
    let e = merge_texts(&[
        parts[0].clone(),
        PartFile {
            name: "p.json".into(),
            text: json,
            sidecar: None,
        },
    ])
    .unwrap_err();
    assert!(
        e.contains("p.json") && e.contains("all CSV or all JSON"),
        "{e}"
    );
}

#[test]
fn a_diverged_run_is_kept_and_counted() {
    // A translation limit the first setpoint crosses: the run diverges; the batch goes on.
    let mut bad = short(Preset::S33);
    bad.limits.max_translation = 0.1;
    let spec = Spec::List(vec![
        Variant {
            name: "bad".into(),
            scenario: bad,
        },
        Variant {
            name: "good".into(),
            scenario: short(Preset::S33),
        },
    ]);
    let p = whole(&spec);
    assert_eq!(p.rows[0].status, Status::Diverged);
    assert!(p.rows[0].stopped_at.is_some() && !p.rows[0].reason.is_empty());
    assert_eq!(p.rows[1].status, Status::Ok);
    let s = p.summary();
    assert_eq!((s[0].group.as_str(), s[0].diverged, s[0].ok), ("bad", 1, 0));
    assert_eq!(s[0].stat("rmse.x").map(|st| st.n), Some(0));
    assert_eq!(s[1].stat("rmse.x").map(|st| st.n), Some(1));
    // The CSV keeps the reason, quoted if it needs to be.
    assert!(
        p.to_csv()
            .lines()
            .nth(1)
            .is_some_and(|l| l.contains(",diverged,"))
    );
}

#[test]
fn a_refused_patch_is_an_invalid_row() {
    let spec = Spec::Patches {
        base: Box::new(short(Preset::S33)),
        patches: vec![
            ("fine".into(), serde_json::json!({"dt": 0.002})),
            ("bad".into(), serde_json::json!({"dt": -1.0})),
        ],
    };
    let p = whole(&spec);
    assert_eq!(p.rows[0].status, Status::Ok);
    assert_eq!(p.rows[1].status, Status::Invalid);
    assert!(p.rows[1].reason.contains("dt"), "{}", p.rows[1].reason);
}

#[test]
fn bad_studies_name_the_setting() {
    let Spec::MonteCarlo(mut mc) = study(2, 10.0, 1) else {
        unreachable!()
    };
    assert!(mc.validate().is_ok());
    mc.draws = 0;
    assert_eq!(mc.validate().unwrap_err().0, "runs");
    mc.draws = 2;
    for s in [-1.0, 90.5, f64::NAN] {
        mc.spread_pct = s;
        assert_eq!(mc.validate().unwrap_err().0, "spread", "{s}");
    }
    mc.spread_pct = 90.0;
    assert!(mc.validate().is_ok());
}

#[test]
fn json_parts_read_back_to_the_same_rows() {
    let spec = study(2, 40.0, 11);
    let p = whole(&spec);
    let back = Part::from_json(&p.to_json()).expect("reads");
    assert_eq!(back, p);
}

#[test]
fn a_design_that_is_not_hurwitz_is_flown_and_marked_unstable() {
    let mut bad = short(Preset::S33);
    bad.controller.placement.x_theta = sosmc::Design::RealAndPair {
        real: 3.0,
        re: -2.0,
        im: 2.0,
    };
    let mut pid = bad.clone();
    pid.controller.kind = sosmc::ControllerKind::Pid;
    let spec = Spec::List(vec![
        Variant {
            name: "rhp".into(),
            scenario: bad,
        },
        Variant {
            name: "pid".into(),
            scenario: pid,
        },
    ]);
    let p = whole(&spec);
    assert_eq!(p.rows[0].status, Status::Unstable);
    assert!(p.rows[0].reason.contains("tilted"), "{}", p.rows[0].reason);
    // The PID does not fly the SOSMC's polynomial.
    assert_eq!(p.rows[1].status, Status::Ok);
    assert_eq!(p.summary()[0].unstable, 1);
}

/// A law given from outside (`run_job_with`, what Python's `controller=`
/// flies) gives each run the row its own law gives when it is that law; an
/// unstable design flown by another law is not marked unstable.
#[test]
fn a_law_from_outside_gives_the_rows_of_the_same_law_inside() {
    let spec = study(3, 20.0, 7);
    for i in 0..spec.len() {
        let job = spec.job(i).expect("job");
        let c = job.scenario.as_ref().expect("valid").controller.clone();
        let mut law =
            sosmc::control::sosmc::ExplicitSosmc(sosmc::Sosmc::new(&c.model, c.gains, c.placement));
        let inside = batch::run_job(spec.job(i).expect("job"));
        let outside = batch::run_job_with(job, &mut law);
        assert_eq!(inside, outside, "run {i}");
    }
    let mut bad = short(Preset::S33);
    bad.controller.placement.x_theta = sosmc::Design::RealAndPair {
        real: 3.0,
        re: -2.0,
        im: 2.0,
    };
    let spec = Spec::List(vec![Variant {
        name: "rhp".into(),
        scenario: bad,
    }]);
    assert_eq!(
        batch::run_one(&spec, 0).expect("row").status,
        Status::Unstable
    );
    let stable = short(Preset::S33).controller;
    let mut other = sosmc::control::sosmc::ExplicitSosmc(sosmc::Sosmc::new(
        &stable.model,
        stable.gains,
        stable.placement,
    ));
    let row = batch::run_job_with(spec.job(0).expect("job"), &mut other);
    assert_eq!(row.status, Status::Ok, "{}", row.reason);
    assert_eq!(
        row,
        batch::run_one(
            &Spec::List(vec![Variant {
                name: "rhp".into(),
                scenario: short(Preset::S33),
            }]),
            0
        )
        .expect("row")
    );
}
