//! The fastest design of a shape within the bounds: inside at the speed it
//! reports and outside at the one above (both flown again here), a tighter
//! tilt bound gives a slower design, and bad bounds are refused by name.

use sosmc::Scenario;
use sosmc::batch::{Spec, Variant, run_one, run_serial};
use sosmc::control::shape::custom;
use sosmc::fastest::{Bounds, Range, breach, fastest};

fn short() -> Scenario {
    let mut sc = Scenario::default();
    sc.duration = 15.0;
    sc
}

fn flown(a2: f64, a1: f64, w: f64) -> sosmc::batch::Row {
    let mut sc = short();
    sc.controller.placement.x_theta = custom(a2, a1, w).expect("Hurwitz");
    sc.controller.placement.y_phi = None;
    run_one(
        &Spec::List(vec![Variant {
            name: "one".into(),
            scenario: sc,
        }]),
        0,
    )
    .expect("a row")
}

#[test]
fn the_fastest_speed_is_inside_and_the_next_one_outside() {
    let runner = |s: &Spec| run_serial(s, 0..s.len());
    let shapes = vec![
        ("binomial".to_string(), [3.0, 3.0]),
        ("butterworth".to_string(), [2.0, 2.0]),
    ];
    let b = Bounds {
        max_tilt: 0.06,
        realisable: false,
        settled: false,
    };
    let r = Range {
        lo: 0.5,
        hi: 6.0,
        steps: 6,
    };
    let found = fastest(&short(), &shapes, &b, &r, &runner).expect("searched");
    for f in &found {
        let w = f.omega0.expect("some speed is inside");
        let out = f.outside.expect("6 rad/s tilts past 0.06 rad");
        assert!(
            w < out && out - w <= (r.hi - r.lo) / (1u64 << r.steps) as f64 + 1e-12,
            "{f:?}"
        );
        assert_eq!(breach(&flown(f.a2, f.a1, w), &b), None, "{f:?}");
        assert!(breach(&flown(f.a2, f.a1, out), &b).is_some(), "{f:?}");
        assert!(f.why.contains("peak_tilt"), "{}", f.why);
    }
    // A tighter bound: no faster.
    let tight = Bounds {
        max_tilt: 0.03,
        ..b
    };
    let slower = fastest(&short(), &shapes[..1], &tight, &r, &runner).expect("searched");
    assert!(slower[0].omega0.unwrap_or(0.0) < found[0].omega0.unwrap_or(0.0));
}

#[test]
fn bounds_that_cannot_be_searched_are_refused_by_name() {
    let runner = |s: &Spec| run_serial(s, 0..s.len());
    let shapes = vec![("binomial".to_string(), [3.0, 3.0])];
    for (b, r, needle) in [
        (
            Bounds {
                max_tilt: 0.0,
                realisable: false,
                settled: false,
            },
            Range::default(),
            "--max-tilt",
        ),
        (
            Bounds::default(),
            Range {
                lo: 2.0,
                hi: 1.0,
                steps: 3,
            },
            "--range",
        ),
        (
            Bounds::default(),
            Range {
                lo: 0.5,
                hi: 1.0,
                steps: 99,
            },
            "--steps",
        ),
    ] {
        let e = fastest(&short(), &shapes, &b, &r, &runner).unwrap_err();
        assert!(e.starts_with(needle), "{e}");
    }
}

#[test]
fn bounds_no_shape_meets_name_the_least_violating_shape_flagged_infeasible() {
    let runner = |s: &Spec| run_serial(s, 0..s.len());
    let shapes = vec![
        ("binomial".to_string(), [3.0, 3.0]),
        ("butterworth".to_string(), [2.0, 2.0]),
    ];
    let b = Bounds {
        max_tilt: 1e-6,
        ..Bounds::default()
    };
    let r = Range {
        lo: 0.5,
        hi: 2.0,
        steps: 2,
    };
    let found = fastest(&short(), &shapes, &b, &r, &runner).expect("searched");
    assert!(found.iter().all(|f| f.omega0.is_none()));
    let (i, infeasible) = sosmc::fastest::fastest_of(&found).expect("an answer");
    assert!(infeasible);
    // Its violation is the relative tilt excess at lo, flown again here.
    let row = flown(found[i].a2, found[i].a1, r.lo);
    let tilt = row
        .value("peak_tilt.phi")
        .expect("phi")
        .max(row.value("peak_tilt.theta").expect("theta"));
    let v = found[i].violation.expect("measured");
    assert!(v >= (tilt - 1e-6) / 1e-6 * (1.0 - 1e-12), "{v} {tilt}");
    for f in &found {
        assert!(v <= f.violation.expect("measured"));
    }
    // A loose bound: the answer is feasible and the fastest shape.
    let loose = fastest(&short(), &shapes, &Bounds::default(), &r, &runner).expect("searched");
    let (j, infeasible) = sosmc::fastest::fastest_of(&loose).expect("an answer");
    assert!(!infeasible);
    assert!(
        loose
            .iter()
            .all(|f| f.omega0.unwrap_or(0.0) <= loose[j].omega0.unwrap_or(0.0))
    );
}

#[test]
fn settling_breaks_slow_speeds_and_the_search_finds_the_fastest_inside_above_them() {
    let runner = |s: &Spec| run_serial(s, 0..s.len());
    // The paper's run: every step has its whole 10 s leg to settle in.
    let sc = Scenario::default();
    let shapes = vec![("binomial".to_string(), [3.0, 3.0])];
    let b = Bounds {
        settled: true,
        ..Bounds::default()
    };
    let r = Range {
        lo: 0.25,
        hi: 6.0,
        steps: 4,
    };
    let fly = |w: f64| {
        let mut s = sc.clone();
        s.controller.placement.x_theta = custom(3.0, 3.0, w).expect("Hurwitz");
        s.controller.placement.y_phi = None;
        run_one(
            &Spec::List(vec![Variant {
                name: "one".into(),
                scenario: s,
            }]),
            0,
        )
        .expect("a row")
    };
    // Too slow to settle within a step at lo.
    let why = breach(&fly(r.lo), &b).expect("outside at lo");
    assert!(why.contains("never settled"), "{why}");
    let found = fastest(&sc, &shapes, &b, &r, &runner).expect("searched");
    let w = found[0].omega0.expect("inside somewhere above lo");
    assert!(w > r.lo);
    assert_eq!(breach(&fly(w), &b), None);
    let out = found[0].outside.expect("tilts past 0.1 rad by 6 rad/s");
    assert!(out > w);
    assert!(breach(&fly(out), &b).is_some());
    assert_eq!(found[0].violation, None);
}
