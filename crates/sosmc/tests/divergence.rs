//! A run that diverges stops and says when and why; it never panics.

use sosmc::{Design, Outcome, Scenario, run};

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

#[test]
fn unstable_poles_diverge_with_a_reason() {
    let mut s = Scenario::default();
    s.controller.placement.x_theta = Design::RealPoles([0.8, -2.0, -2.0]);
    let r = run(&s).expect("valid scenario");
    match &r.outcome {
        Outcome::Diverged { t, step, reason } => {
            assert!(*t > 0.0 && *t < 50.0, "t = {t}");
            assert_eq!(*step, (*t / s.dt).round() as u64);
            assert!(!reason.is_empty());
        }
        Outcome::Completed => panic!("an unstable design must diverge"),
    }
    // The run up to the divergence is kept, and it is all finite.
    assert!(!r.samples.is_empty());
    assert!(r.samples.iter().all(|p| p.x.iter().all(|v| v.is_finite())));
    assert!(r.metrics.rmse.x.is_finite());
}

#[test]
fn a_small_translation_limit_stops_the_run() {
    let mut s = Scenario::default();
    s.limits.max_translation = 0.2;
    let r = run(&s).expect("valid scenario");
    match r.outcome {
        Outcome::Diverged { reason, .. } => assert!(reason.contains("exceeds"), "{reason}"),
        Outcome::Completed => panic!("must stop at the limit"),
    }
}

#[test]
fn nan_initial_state_is_refused_not_run() {
    let mut s = Scenario::default();
    s.initial[3] = f64::NAN;
    assert!(run(&s).is_err());
}
