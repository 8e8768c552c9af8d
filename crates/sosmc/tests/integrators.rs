//! RK45 (adaptive, tight tolerance) agrees with fixed-step RK4 on the paper's run.

use sosmc::integrate::Method;
use sosmc::state::idx;
use sosmc::{Outcome, Scenario, run};

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

#[test]
fn rk45_agrees_with_rk4() {
    let mut s = Scenario {
        duration: 12.0,
        ..Default::default()
    };
    let a = run(&s).expect("valid");
    s.integrator = Method::Rk45;
    let b = run(&s).expect("valid");
    assert_eq!(b.outcome, Outcome::Completed);
    assert_eq!(a.samples.len(), b.samples.len());
    let mut worst = 0.0f64;
    for (p, q) in a.samples.iter().zip(&b.samples) {
        for i in [idx::X, idx::Y, idx::Z, idx::PHI, idx::THETA, idx::PSI] {
            worst = worst.max((p.x[i] - q.x[i]).abs());
        }
    }
    assert!(worst < 1e-7, "RK45 vs RK4 differ by {worst}");
    assert!(
        worst > 0.0,
        "the two methods must really be different code paths"
    );
}

/// RK4 on the full loop converges: halving dt changes the trajectory by
/// much less than doubling it does (with the control held per step, the
/// zero-order hold makes the loop first order in dt, so compare ratios ≈ 2).
#[test]
fn closed_loop_converges_in_dt() {
    let final_x = |dt: f64| {
        let s = Scenario {
            duration: 4.0,
            dt,
            record_every: 1,
            ..Default::default()
        };
        let r = run(&s).expect("valid");
        let x = r.final_state().copied().expect("samples");
        x[idx::X]
    };
    let (a, b, c) = (final_x(0.004), final_x(0.002), final_x(0.001));
    let ratio = (a - b).abs() / (b - c).abs();
    assert!(ratio > 1.5 && ratio < 3.0, "convergence ratio {ratio}");
}
