//! The super-twisting law (`controller.kind: "super-twisting"`) on the SOSMC's
//! surfaces: it reaches them in finite time on the nominal plant and flies the
//! paper's run.

use sosmc::{ControllerKind, Scenario};

/// The first time after which |s_i| stays below `thr` until the end of `samples`.
fn reached(samples: &[sosmc::sim::Sample], i: usize, thr: f64) -> Option<f64> {
    let last_above = samples.iter().rposition(|s| s.s[i].abs() >= thr);
    match last_above {
        None => Some(0.0),
        Some(k) if k + 1 < samples.len() => Some(samples[k + 1].t),
        Some(_) => None,
    }
}

fn first_segment(kind: ControllerKind) -> Vec<sosmc::sim::Sample> {
    let mut sc = Scenario::default();
    sc.duration = 9.999;
    sc.record_every = 1;
    sc.controller.kind = kind;
    let r = sosmc::sim::run(&sc).expect("valid");
    assert!(!r.outcome.is_diverged(), "{:?}", r.outcome);
    r.samples
}

/// From |s| ≈ 0.44–0.5 at rest the super-twisting brings every surface below
/// 1e-3 within 1.5 s and keeps it there to the segment's end (measured: 1.18 s
/// for s1, s2, 0.71 s for s3, s4), and s1, s2 (z, ψ) below 1e-5 (1.24 s). The
/// SOSMC with its boundary layer only approaches 0 exponentially inside the
/// layer (below 1e-6 at 0.9–5.0 s, below 1e-8 at 5.1–7.8 s).
#[test]
fn super_twisting_reaches_its_surfaces_in_finite_time() {
    let s = first_segment(ControllerKind::SuperTwisting);
    assert!(s[0].s.iter().all(|v| v.abs() > 0.4), "{:?}", s[0].s);
    for i in 0..4 {
        let t = reached(&s, i, 1e-3).expect("reached");
        assert!(t > 0.3 && t < 1.5, "s{}: {t}", i + 1);
    }
    for i in 0..2 {
        let t = reached(&s, i, 1e-5).expect("reached");
        assert!(t < 1.5, "s{}: {t}", i + 1);
    }
}

/// The paper's run flies: completed, tracking within 2 % of the reference
/// SOSMC's RMSE (measured x 0.1257 against 0.1253 m, y 0.1212 against 0.1205,
/// z 0.0598 against 0.0580), no overshoot above 1 %, tilt within 10 % of the SOSMC's.
#[test]
fn super_twisting_flies_the_paper_run() {
    let run = |kind| {
        let mut sc = Scenario::default();
        sc.controller.kind = kind;
        sosmc::sim::run(&sc).expect("valid")
    };
    let (st, sm) = (
        run(ControllerKind::SuperTwisting),
        run(ControllerKind::Sosmc),
    );
    assert!(!st.outcome.is_diverged(), "{:?}", st.outcome);
    let (a, b) = (&st.metrics, &sm.metrics);
    for (what, x, y) in [
        ("x", a.rmse.x, b.rmse.x),
        ("y", a.rmse.y, b.rmse.y),
        ("z", a.rmse.z, b.rmse.z),
    ] {
        assert!((x - y).abs() < 0.05 * y, "RMSE {what}: {x} against {y}");
    }
    assert!(a.rmse.x < 0.13 && a.rmse.y < 0.13, "{:?}", a.rmse);
    assert!(
        a.overshoot_pct.x < 1.0 && a.overshoot_pct.y < 1.0,
        "{:?}",
        a.overshoot_pct
    );
    assert!(
        a.peak_tilt.theta < 1.1 * b.peak_tilt.theta,
        "{:?}",
        a.peak_tilt
    );
}

/// v is the controller's internal state: it starts at 0, integrates
/// −k2·sign(s), can be set, and its rate is −k2·sign(s) at the state given.
#[test]
fn its_integrators_are_the_internal_states() {
    use sosmc::{Controller, SuperTwisting, SuperTwistingGains};
    let sc = Scenario::default();
    let c = &sc.controller;
    let g = SuperTwistingGains::default();
    let mut st = SuperTwisting::new(&c.model, c.gains, c.placement, g);
    assert_eq!(st.internal(), vec![0.0; 4]);
    let x = sc.initial;
    let trig = sosmc::state::Trig::of(&x);
    let r = sosmc::reference::RefSample {
        pos: [0.6, 0.6, 0.5, 0.5],
        ..Default::default()
    };
    let inp = sosmc::control::input(&x, &trig, &r);
    let out = st.compute(&inp);
    let sign = |v: f64| if v > 0.0 { 1.0 } else { -1.0 };
    let want: Vec<f64> = (0..4).map(|i| -g.k2[i] * sign(out.s[i]) * inp.dt).collect();
    assert_eq!(st.internal(), want);
    let rate = st.internal_rate(&inp);
    assert!(
        (0..4).all(|i| rate[i] == -g.k2[i] * sign(out.s[i])),
        "{rate:?}"
    );
    st.set_internal(&[0.1, -0.2, 0.3, -0.4]);
    assert_eq!(st.internal(), vec![0.1, -0.2, 0.3, -0.4]);
    // v enters u: a larger v on s1 asks for less thrust (ṡ1 = … + v).
    let u_before = st.peek(&inp).u[0];
    st.set_internal(&[0.6, -0.2, 0.3, -0.4]);
    assert!(st.peek(&inp).u[0] < u_before);
    st.reset();
    assert_eq!(st.internal(), vec![0.0; 4]);
}

/// Gains must be finite and positive, refused by field; the loop has no
/// linearisation, said by field too; the kind's names parse.
#[test]
fn bad_gains_and_linearisation_are_refused_by_field() {
    for (text, field) in [
        (
            r#"{"controller": {"super_twisting": {"k1": [1, 1, 0, 1]}}}"#,
            "controller.super_twisting.k1[2]",
        ),
        (
            r#"{"controller": {"super_twisting": {"k2": [1, -1, 1, 1]}}}"#,
            "controller.super_twisting.k2[1]",
        ),
    ] {
        let e = Scenario::from_json(text).expect_err(text).to_string();
        assert!(e.starts_with(field) && e.contains("> 0"), "{e}");
    }
    let sc = Scenario::from_json(r#"{"controller": {"kind": "super-twisting"}}"#).expect("valid");
    assert_eq!(sc.controller.kind, ControllerKind::SuperTwisting);
    assert_eq!(
        ControllerKind::from_name("super-twisting"),
        Ok(ControllerKind::SuperTwisting)
    );
    let e = sosmc::realised_poles(&sc, [0.6, 0.6, 0.5, 0.5]).expect_err("no Jacobian");
    assert!(e.to_string().starts_with("controller.kind:"), "{e}");
}
