//! The implicit discretisation of the reaching law (`controller.gains.sliding:
//! "implicit"`) against the explicit one with the pure sign (Φ = 0) and the
//! ideal loop: the explicit law flips u2 and s4 at every step once on the
//! surface (numerical chattering), the implicit one holds s at 0 with u smooth.

use sosmc::{Scenario, Sliding};

/// Sign changes of consecutive nonzero values.
fn flips(v: &[f64]) -> usize {
    let nz: Vec<f64> = v.iter().copied().filter(|a| *a != 0.0).collect();
    nz.windows(2)
        .filter(|w| (w[0] > 0.0) != (w[1] > 0.0))
        .count()
}

/// Direction reversals: sign changes of the increments u_k − u_{k−1}.
fn reversals(v: &[f64]) -> usize {
    let d: Vec<f64> = v.windows(2).map(|w| w[1] - w[0]).collect();
    flips(&d)
}

struct Held {
    u2: Vec<f64>,
    s4: Vec<f64>,
    s1: Vec<f64>,
    max_s: [f64; 4],
}

/// The first segment's last 4 s (the vehicle has reached the surfaces and
/// holds x = y = 0.6 m), every step, with Φ = 0.
fn held_segment(form: Sliding, period: Option<f64>) -> Held {
    let mut sc = Scenario::default();
    sc.duration = 10.0;
    sc.record_every = 1;
    sc.controller.gains.boundary_layer = 0.0;
    sc.controller.gains.sliding = form;
    sc.mixer.control_period = period;
    let every = period.map_or(1, |p| (p / sc.dt).round() as usize);
    let r = sosmc::sim::run(&sc).expect("a valid scenario");
    assert!(!r.outcome.is_diverged(), "{form:?}: {:?}", r.outcome);
    // The law's own samples only (with a control period its output is held between them).
    let held: Vec<_> = r
        .samples
        .iter()
        .enumerate()
        .filter(|(k, s)| k % every == 0 && s.t >= 6.0 && s.t < 10.0)
        .map(|(_, s)| s)
        .collect();
    assert_eq!(held.len(), 4000 / every);
    let mut max_s = [0.0f64; 4];
    for s in &held {
        for i in 0..4 {
            max_s[i] = max_s[i].max(s.s[i].abs());
        }
    }
    Held {
        u2: held.iter().map(|s| s.u[1]).collect(),
        s4: held.iter().map(|s| s.s[3]).collect(),
        s1: held.iter().map(|s| s.s[0]).collect(),
        max_s,
    }
}

/// Measured (1 kHz; 250 Hz): the explicit law flips u2 and s4 at every one of
/// the 4000 (1000) samples, max |Δu2| 5.84 (5.94) N·m, |s| up to 5.4e-4
/// (1.6e-3) ≈ h·ε; the implicit one flips u2 once (the slow drift of its
/// equivalent control through 0) and s4 never, max |Δu2| 9e-8 (3.6e-7),
/// |s| ≤ 2.7e-9 (1.1e-8).
#[test]
fn implicit_sliding_holds_the_surface_without_chattering() {
    let jump = |v: &[f64]| {
        v.windows(2)
            .map(|w| (w[1] - w[0]).abs())
            .fold(0.0, f64::max)
    };
    for period in [None, Some(0.004)] {
        let ex = held_segment(Sliding::Explicit, period);
        let im = held_segment(Sliding::Implicit, period);
        let n = ex.u2.len();
        let what = format!("control period {period:?}");
        // Explicit: a sign flip at (nearly) every sample, u2 jumping by ~2·(Jx/l)·ε4.
        assert!(flips(&ex.u2) > n * 9 / 10, "{what}: {}", flips(&ex.u2));
        assert!(flips(&ex.s4) > n * 9 / 10, "{what}: {}", flips(&ex.s4));
        assert!(reversals(&ex.u2) > n * 9 / 10, "{what}");
        assert!(jump(&ex.u2) > 5.0, "{what}: {}", jump(&ex.u2));
        assert!(ex.max_s.iter().all(|s| *s > 1e-4), "{what}: {:?}", ex.max_s);
        // Implicit: s held at (numerically) 0, u2 smooth, a handful of flips at most.
        assert!(flips(&im.u2) <= 3, "{what}: {}", flips(&im.u2));
        assert!(flips(&im.s4) <= 3 && flips(&im.s1) <= 3, "{what}");
        assert!(reversals(&im.u2) <= 10, "{what}: {}", reversals(&im.u2));
        assert!(jump(&im.u2) < 1e-5, "{what}: {}", jump(&im.u2));
        assert!(im.max_s.iter().all(|s| *s < 1e-6), "{what}: {:?}", im.max_s);
    }
}

/// Both forms fly the whole paper run with Φ = 0 and track alike (the
/// implicit one changes how s is held, not where the vehicle goes): RMSE x
/// within 1 % of each other, and the implicit run's chattering Σ|Δu2| is a
/// thousandth of the explicit one's (measured 102.9 against 290,676).
#[test]
fn both_forms_fly_the_paper_run_with_the_pure_sign() {
    let run = |form| {
        let mut sc = Scenario::default();
        sc.controller.gains.boundary_layer = 0.0;
        sc.controller.gains.sliding = form;
        sosmc::sim::run(&sc).expect("valid")
    };
    let (ex, im) = (run(Sliding::Explicit), run(Sliding::Implicit));
    assert!(!ex.outcome.is_diverged() && !im.outcome.is_diverged());
    let (a, b) = (ex.metrics.rmse.x, im.metrics.rmse.x);
    assert!((a - b).abs() < 0.01 * a, "RMSE x {a} against {b}");
    let (ca, cb) = (ex.metrics.chattering.u2, im.metrics.chattering.u2);
    assert!(cb * 1000.0 < ca, "chattering {ca} against {cb}");
    assert!(cb < 200.0, "{cb}");
}

/// The default is today's explicit law: a scenario that names it gives the
/// same bits as one that does not (and the paper's checksum is checked in `sim`).
#[test]
fn explicit_is_the_default_and_parses() {
    let named = Scenario::from_json(r#"{"controller": {"gains": {"sliding": "explicit"}}}"#)
        .expect("valid");
    assert_eq!(named, Scenario::default());
    let im = Scenario::from_json(r#"{"controller": {"gains": {"sliding": "implicit"}}}"#)
        .expect("valid");
    assert_eq!(im.controller.gains.sliding, Sliding::Implicit);
    let e = Scenario::from_json(r#"{"controller": {"gains": {"sliding": "semi"}}}"#)
        .expect_err("unknown form");
    assert!(e.to_string().starts_with("controller.gains.sliding"), "{e}");
}
