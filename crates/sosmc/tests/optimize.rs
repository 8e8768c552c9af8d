//! The optimiser: never worse than its best start, always inside the left
//! half-plane and the bound, the same answer for the same inputs, a robust
//! cost that really averages over plants, and a stop that is honoured.

use sosmc::batch::{Row, Spec, run_serial};
use sosmc::cost::Cost;
use sosmc::optimize::{Form, Problem, Robust, optimize};
use sosmc::{Preset, Scenario};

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
    for e in &f.path {
        assert!(e.design.cubic().is_hurwitz(), "{:?}", e.design);
        for z in e.design.poles() {
            assert!(
                z.re < 0.0 && z.re > -p.max_pole && z.im.abs() < p.max_pole,
                "{z:?}"
            );
        }
    }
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
    p.robust = Some(Robust {
        draws: 0,
        spread_pct: 10.0,
        seed: 1,
    });
    assert_eq!(p.validate().unwrap_err().0, "robust");
}
