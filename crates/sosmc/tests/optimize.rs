//! The optimiser: never worse than its best start, always inside the region
//! (Re p ≤ −α, ζ ≥ ζmin, |p| ≤ R), the same answer for the same inputs, a
//! robust cost that really averages over plants, and a stop that is honoured.

use sosmc::batch::{Row, Spec, run_serial};
use sosmc::cost::Cost;
use sosmc::optimize::{Form, Limit, Problem, Robust, optimize};
use sosmc::{Design, Preset, Scenario};

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

fn problem() -> Problem {
    let mut sc = Scenario::default();
    sc.duration = 12.0;
    let mut p = Problem::new(sc);
    p.max_evals = 30;
    p.cost = Cost::parse("rmse.x + rmse.y + 0.002*chattering.u2").expect("valid");
    p
}

/// Re p ≤ −α and |p| ≤ R for every pole, ζ ≥ ζmin for a complex pair.
fn in_region(p: &Problem, d: &Design) {
    assert!(d.cubic().is_hurwitz(), "{d:?}");
    for z in d.poles() {
        assert!(z.re <= -p.min_decay + 1e-12, "{z:?} decays slower than α");
        assert!(z.abs() <= p.max_pole + 1e-12, "{z:?} beyond R");
        if z.im != 0.0 {
            let zeta = -z.re / z.abs();
            assert!(zeta >= p.min_zeta - 1e-12, "{z:?}: ζ = {zeta}");
        }
    }
}

fn serial(spec: &Spec) -> Vec<Row> {
    run_serial(spec, 0..spec.len())
}

#[test]
fn the_result_is_no_worse_than_the_best_start_and_is_hurwitz() {
    let p = problem();
    let f = optimize(&p, &serial, &mut |_| true);
    let best_start = f
        .presets
        .iter()
        .map(|(_, c)| *c)
        .fold(f64::INFINITY, f64::min);
    assert!(f.best.cost <= best_start, "{} > {best_start}", f.best.cost);
    assert!(f.path.len() <= p.max_evals, "{} evaluations", f.path.len());
    assert_eq!(f.runs, f.path.len());
    // Every point the search itself tried lies in the region, checked here
    // from the poles, not through the region's own test.
    for e in f.path.iter().filter(|e| e.start.is_some()) {
        in_region(&p, &e.design);
    }
    in_region(&p, &f.best.design);
    // The preset evaluations are the presets' own costs.
    let s33 = f
        .presets
        .iter()
        .find(|(q, _)| *q == Preset::S33)
        .expect("s33");
    let own = p.cost_of(&serial(&p.spec(Preset::S33.design())));
    assert_eq!(s33.1, own);
    // The search moved: its best is strictly better than every preset here.
    assert!(f.best.cost < best_start);
}

#[test]
fn the_same_inputs_give_the_same_optimum() {
    let mut p = problem();
    p.robust = Some(Robust {
        draws: 2,
        spread_pct: 20.0,
        seed: 4,
    });
    p.max_evals = 14;
    let a = optimize(&p, &serial, &mut |_| true);
    let b = optimize(&p, &serial, &mut |_| true);
    assert_eq!(a, b);
    assert_eq!(a.runs, 2 * a.path.len());
    // Another seed draws other plants, so other costs.
    p.robust = Some(Robust {
        draws: 2,
        spread_pct: 20.0,
        seed: 5,
    });
    let c = optimize(&p, &serial, &mut |_| true);
    assert_ne!(a.presets, c.presets);
}

#[test]
fn the_robust_cost_is_the_mean_over_its_plants() {
    let mut p = problem();
    p.robust = Some(Robust {
        draws: 3,
        spread_pct: 30.0,
        seed: 1,
    });
    let d = Preset::Reference.design();
    let rows = serial(&p.spec(d));
    assert_eq!(rows.len(), 3);
    let each: Vec<f64> = rows.iter().map(|r| p.cost.of_row(r)).collect();
    assert!(each[0] != each[1], "the plants differ");
    assert_eq!(p.cost_of(&rows), (each[0] + each[1] + each[2]) / 3.0);
}

#[test]
fn a_stop_is_honoured_and_reals_stay_real() {
    let mut p = problem();
    p.form = Form::Reals;
    let mut seen = 0;
    let f = optimize(&p, &serial, &mut |_| {
        seen += 1;
        seen < 8
    });
    assert!(f.stopped);
    assert_eq!(f.path.len(), 8);
    for e in f.path.iter().filter(|e| e.start.is_some()) {
        assert!(
            e.design.poles().iter().all(|z| z.im == 0.0),
            "{:?}",
            e.design
        );
    }
}

#[test]
fn bad_problems_name_the_setting() {
    let mut p = problem();
    p.max_evals = 3;
    assert_eq!(p.validate().unwrap_err().0, "max-evals");
    let mut p = problem();
    p.max_pole = 0.0;
    assert_eq!(p.validate().unwrap_err().0, "max-pole");
    let mut p = problem();
    p.min_zeta = 1.0;
    assert_eq!(p.validate().unwrap_err().0, "min-zeta");
    let mut p = problem();
    p.min_decay = -0.1;
    assert_eq!(p.validate().unwrap_err().0, "min-decay");
    let mut p = problem();
    p.min_decay = p.max_pole;
    let e = p.validate().unwrap_err();
    assert_eq!(e.0, "min-decay");
    assert!(e.1.contains("leaves no poles"), "{}", e.1);
    let mut p = problem();
    p.robust = Some(Robust {
        draws: 0,
        spread_pct: 10.0,
        seed: 1,
    });
    assert_eq!(p.validate().unwrap_err().0, "robust");
}

#[test]
fn a_tighter_region_moves_the_optimum_inside_it() {
    // eq19 and eq19-complex have a pole at −0.5: with α = 0.8 both lie
    // outside. They are still priced, but the optimum is inside.
    let mut p = problem();
    p.min_decay = 0.8;
    p.min_zeta = 0.8;
    assert!(!p.admits(&Preset::Eq19.design()));
    assert!(!p.admits(&Preset::Eq19Complex.design()));
    assert!(p.admits(&Preset::Reference.design()));
    let f = optimize(&p, &serial, &mut |_| true);
    assert_eq!(f.presets.len(), Preset::ALL.len());
    in_region(&p, &f.best.design);
    for e in f.path.iter().filter(|e| e.start.is_some()) {
        in_region(&p, &e.design);
    }
    // Never worse than the best start inside the region.
    let inside = f
        .presets
        .iter()
        .filter(|(q, _)| p.admits(&q.design()))
        .map(|(_, c)| *c)
        .fold(f64::INFINITY, f64::min);
    assert!(f.best.cost <= inside);
}

#[test]
fn search_points_and_designs_map_both_ways() {
    for form in [Form::Pair, Form::Reals] {
        let mut p = problem();
        p.form = form;
        for x in [[0.3, -1.2, 2.0], [-3.0, 0.0, 1.0], [4.0, 4.0, -4.0]] {
            let d = p.design(&x);
            in_region(&p, &d);
            let back = p.point(&d);
            let again = p.design(&back);
            let sorted = |d: &Design| {
                let mut v = d.poles();
                v.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
                v
            };
            for (a, b) in sorted(&d).iter().zip(sorted(&again)) {
                assert!((a.re - b.re).abs() < 1e-9 && (a.im - b.im).abs() < 1e-9);
            }
        }
    }
}

#[test]
fn the_limits_a_design_sits_on_are_named() {
    let p = problem();
    let on_zeta = Design::RealAndPair {
        real: -2.0,
        re: -p.min_zeta * 2.0,
        im: 2.0 * (1.0 - p.min_zeta * p.min_zeta).sqrt(),
    };
    assert_eq!(p.limits_at(&on_zeta), vec![Limit::MinZeta]);
    let slow_and_fast = Design::RealAndPair {
        real: -p.min_decay,
        re: -0.95 * p.max_pole,
        im: 0.3 * p.max_pole,
    };
    assert_eq!(
        p.limits_at(&slow_and_fast),
        vec![Limit::MinDecay, Limit::MaxPole]
    );
    assert!(p.limits_at(&Preset::S33.design()).is_empty());
}

#[test]
fn weights_set_the_terms_they_name() {
    let c = Cost::default()
        .with_weights("chattering=0.01,tilt=0,effort=2")
        .expect("valid");
    assert_eq!(
        c.to_string(),
        "rmse.x + rmse.y + 0.01*chattering.u2 + 0.01*chattering.u3 + 2*effort.u2 + 2*effort.u3"
    );
}

#[test]
fn a_decay_rate_above_zeta_min_times_r_still_maps_inside() {
    // α = 8 > ζmin·R = 7: a pair needs ζ ≥ α/R = 0.8, which the map keeps.
    let mut p = problem();
    p.min_decay = 8.0;
    p.validate().expect("the region is not empty");
    for x in [
        [0.0, 0.0, 0.0],
        [-40.0, -40.0, -40.0],
        [40.0, 40.0, 40.0],
        [3.0, -2.0, 1.0],
    ] {
        in_region(&p, &p.design(&x));
    }
}

#[test]
fn a_reals_search_ends_on_three_real_poles() {
    let mut p = problem();
    p.form = Form::Reals;
    // table1's pair is inside the damping and decay limits, but not three reals.
    assert!(!p.admits(&Preset::Table1.design()));
    assert!(p.admits(&Preset::Eq19.design()));
    let f = optimize(&p, &serial, &mut |_| true);
    assert!(
        f.best.design.poles().iter().all(|z| z.im == 0.0),
        "{:?}",
        f.best.design
    );
    in_region(&p, &f.best.design);
}
