//! The loop between the law and the plant (`mixer.control_period`,
//! `mixer.delay`, `mixer.motor`): what each option does, checked against an
//! independent construction, and that the ideal loop is left as it was.

use sosmc::actuation::MotorConfig;
use sosmc::control::pid::Pid;
use sosmc::{
    ControlInput, ControlOutput, Controller, ControllerKind, RunOptions, Scenario, SimResult,
    Sosmc, run_with, run_with_controller,
};

const CHECK: RunOptions = RunOptions { checksum: true };

fn paper(duration: f64) -> Scenario {
    Scenario {
        duration,
        record_every: 1,
        ..Default::default()
    }
}

fn sosmc_of(sc: &Scenario) -> Sosmc {
    let c = &sc.controller;
    Sosmc::new(&c.model, c.gains, c.placement)
}

/// Holds its law's output for `every` calls, the law stepping its own clock by
/// `every`·dt: a control period of `every` steps built outside the simulation.
struct HoldFor<C> {
    inner: C,
    every: u64,
    calls: u64,
    held: ControlOutput,
}

impl<C: Controller> Controller for HoldFor<C> {
    fn compute(&mut self, inp: &ControlInput) -> ControlOutput {
        if self.calls.is_multiple_of(self.every) {
            let own = ControlInput {
                dt: self.every as f64 * inp.dt,
                ..*inp
            };
            self.held = self.inner.compute(&own);
        }
        self.calls += 1;
        self.held
    }
    fn reset(&mut self) {
        self.inner.reset();
        self.calls = 0;
    }
}

/// An open-loop law: hover thrust and small moments that change every step
/// (its output depends on t alone, so a delayed run asks for the same u).
struct OpenLoop {
    hover: f64,
    step_at: f64,
    step_to: f64,
}

impl Controller for OpenLoop {
    fn compute(&mut self, inp: &ControlInput) -> ControlOutput {
        let t = inp.t;
        let u1 = if t >= self.step_at {
            self.step_to
        } else {
            self.hover
        };
        [
            u1,
            1e-3 * libm::sin(7.0 * t),
            1e-3 * libm::cos(5.0 * t),
            1e-4 * t,
        ]
        .into()
    }
}

fn hover_of(sc: &Scenario) -> f64 {
    sc.plant.m * sc.plant.g
}

#[test]
fn a_period_of_one_step_without_delay_or_motors_is_the_ideal_run_bit_for_bit() {
    let mut sc = Scenario::default();
    let ideal = run_with(&sc, CHECK).expect("valid");
    assert_eq!(ideal.checksum, Some(0x05b3_ecac_beca_dd85));
    sc.mixer.control_period = Some(sc.dt);
    let sampled = run_with(&sc, CHECK).expect("valid");
    assert_eq!(format!("{ideal:?}"), format!("{sampled:?}"));
    // The PID too (its integrators see the period as their step).
    let mut sc = paper(10.0);
    sc.controller.kind = ControllerKind::Pid;
    let a = run_with(&sc, CHECK).expect("valid");
    sc.mixer.control_period = Some(sc.dt);
    let b = run_with(&sc, CHECK).expect("valid");
    assert_eq!(format!("{a:?}"), format!("{b:?}"));
}

/// A control period of k steps equals holding the law's output k steps, built
/// outside the simulation (the law's clock at k·dt): the same bits.
#[test]
fn a_period_of_k_steps_is_the_output_held_k_steps() {
    for (k, kind) in [
        (4u64, ControllerKind::Sosmc),
        (10, ControllerKind::Sosmc),
        (5, ControllerKind::Pid),
        (4, ControllerKind::SuperTwisting),
    ] {
        let mut sc = paper(12.0);
        sc.controller.kind = kind;
        let c = &sc.controller;
        let by_hand = match kind {
            ControllerKind::Sosmc => {
                let mut h = HoldFor {
                    inner: sosmc_of(&sc),
                    every: k,
                    calls: 0,
                    held: ControlOutput::default(),
                };
                run_with_controller(&sc, &mut h, CHECK)
            }
            ControllerKind::Pid => {
                let mut h = HoldFor {
                    inner: Pid::new(&c.model, c.pid),
                    every: k,
                    calls: 0,
                    held: ControlOutput::default(),
                };
                run_with_controller(&sc, &mut h, CHECK)
            }
            ControllerKind::SuperTwisting => {
                let mut h = HoldFor {
                    inner: sosmc::SuperTwisting::new(
                        &c.model,
                        c.gains,
                        c.placement,
                        c.super_twisting,
                    ),
                    every: k,
                    calls: 0,
                    held: ControlOutput::default(),
                };
                run_with_controller(&sc, &mut h, CHECK)
            }
        }
        .expect("valid");
        sc.mixer.control_period = Some(k as f64 * sc.dt);
        let sampled = run_with(&sc, CHECK).expect("valid");
        assert_eq!(by_hand.checksum, sampled.checksum, "k = {k}, {kind:?}");
        assert_eq!(
            format!("{:?}", by_hand.samples),
            format!("{:?}", sampled.samples),
            "k = {k}, {kind:?}"
        );
        // And it is not the ideal run.
        let ideal = run_with(&paper(12.0), CHECK).expect("valid");
        assert_ne!(ideal.checksum, sampled.checksum);
    }
}

#[test]
fn the_held_output_is_constant_between_samples_and_changes_at_them() {
    let mut sc = paper(10.0);
    sc.mixer.control_period = Some(0.004);
    let r = run_with(&sc, RunOptions::default()).expect("valid");
    assert_eq!(r.samples.len(), 10_001);
    let mut changes = 0;
    for (k, w) in r.samples.windows(2).enumerate() {
        let next = k as u64 + 1;
        if !next.is_multiple_of(4) {
            assert_eq!(w[0].u, w[1].u, "u changed at step {next}, not a sample");
            assert_eq!(w[0].s, w[1].s, "s changed at step {next}");
            assert_eq!(w[0].u_applied, w[1].u_applied, "applied u at {next}");
        } else if w[0].u != w[1].u {
            changes += 1;
        }
    }
    // The law's output does move at (nearly) every sample.
    assert!(changes > 2400, "{changes} changes over 2500 samples");
}

/// The u applied at step k is the law's output at step k − d, in the same
/// run, for d = ⌈D/dt⌉; before the first output arrives, the first output.
#[test]
fn a_delay_of_d_steps_shifts_the_applied_u_by_exactly_d_steps() {
    for (delay, d, period) in [(0.003, 3usize, 1u64), (0.0025, 3, 1), (0.002, 2, 4)] {
        let mut sc = paper(8.0);
        sc.mixer.delay = delay;
        if period > 1 {
            sc.mixer.control_period = Some(period as f64 * sc.dt);
        }
        let r = run_with(&sc, RunOptions::default()).expect("valid");
        assert!(!r.outcome.is_diverged());
        let s = &r.samples;
        for k in 0..s.len() - 1 {
            let want = if k >= d { s[k - d].u } else { s[0].u };
            assert_eq!(s[k].u_applied, want, "delay {delay}: step {k}");
        }
        assert!(s.iter().any(|q| q.u != q.u_applied), "delay {delay}");
    }
    // Against an undelayed run of an open-loop law (same u asked for).
    let sc = paper(1.0);
    let law = || OpenLoop {
        hover: hover_of(&sc),
        step_at: 0.3,
        step_to: 1.1 * hover_of(&sc),
    };
    let a = run_with_controller(&sc, &mut law(), RunOptions::default()).expect("valid");
    let mut sd = sc.clone();
    sd.mixer.delay = 0.007;
    let b = run_with_controller(&sd, &mut law(), RunOptions::default()).expect("valid");
    for k in 7..a.samples.len() - 1 {
        assert_eq!(b.samples[k].u_applied, a.samples[k - 7].u_applied, "{k}");
    }
}

fn max_pose_gap(a: &SimResult, b: &SimResult) -> f64 {
    a.samples
        .iter()
        .zip(&b.samples)
        .flat_map(|(p, q)| p.x.iter().zip(q.x.iter()).map(|(u, v)| (u - v).abs()))
        .fold(0.0, f64::max)
}

/// Rotors deliver ω² ≥ 0 only, so the instant rotors they tend to are the
/// ideal loop's with ω² clamped at 0 (the paper's run asks for ω² < 0 at
/// some steps).
#[test]
fn motors_with_a_vanishing_lag_approach_the_ideal_run() {
    let sc = paper(10.0);
    let mut clamped = sc.clone();
    clamped.mixer.saturate = true;
    clamped.mixer.omega_sq_max = 1e12;
    let ideal = run_with(&clamped, RunOptions::default()).expect("valid");
    assert!(
        ideal.metrics.unrealisable_steps > 0,
        "the case needs ω² < 0 asked for"
    );
    let gap = |tau: f64| {
        let mut s = sc.clone();
        s.mixer.motor = Some(MotorConfig::lag(tau));
        let r = run_with(&s, RunOptions::default()).expect("valid");
        assert!(!r.outcome.is_diverged(), "tau {tau}");
        max_pose_gap(&ideal, &r)
    };
    // The gap shrinks in proportion to τ (measured: 1.2e-2, 1.2e-3, 1.2e-4).
    let (g3, g4, g5) = (gap(1e-3), gap(1e-4), gap(1e-5));
    assert!(g3 > 0.0 && g4 < g3 / 5.0 && g5 < g4 / 5.0, "{g3} {g4} {g5}");
    assert!(g5 < 2e-4, "{g3} {g4} {g5}");
}

/// A step in the thrust demand through motors of lag τ: the delivered u1 =
/// b·Σω² at every step is 4b·(ω_d − (ω_d − ω₀)·e^{−(t − t_s)/τ})².
#[test]
fn the_delivered_thrust_follows_the_lag_for_a_step_in_demand() {
    let mut sc = paper(0.4);
    let tau = 0.02;
    sc.mixer.motor = Some(MotorConfig::lag(tau));
    let (hover, to, at) = (hover_of(&sc), 1.3 * hover_of(&sc), 0.1);
    let mut law = OpenLoop {
        hover,
        step_at: at,
        step_to: to,
    };
    // Without moments: the four rotors ask for the same ω².
    struct Thrust<'a>(&'a mut OpenLoop);
    impl Controller for Thrust<'_> {
        fn compute(&mut self, inp: &ControlInput) -> ControlOutput {
            let u = self.0.compute(inp).u;
            [u[0], 0.0, 0.0, 0.0].into()
        }
    }
    let r = run_with_controller(&sc, &mut Thrust(&mut law), RunOptions::default()).expect("ok");
    let b = sc.plant.b;
    let (w0, wd) = ((hover / (4.0 * b)).sqrt(), (to / (4.0 * b)).sqrt());
    // The step starts at the first sample whose demand is the new thrust.
    let ts = r.samples.iter().find(|q| q.u[0] == to).expect("the step").t;
    assert!((ts - at).abs() < 1.5e-3, "{ts}");
    let mut checked = 0;
    for q in &r.samples[..r.samples.len() - 1] {
        let want = if q.t < ts {
            hover
        } else {
            let w = wd - (wd - w0) * libm::exp(-(q.t - ts) / tau);
            4.0 * b * w * w
        };
        assert!(
            (q.u_applied[0] - want).abs() < 1e-9 * want,
            "t = {}: {} vs {want}",
            q.t,
            q.u_applied[0]
        );
        // The demand is the law's, not the delivered ω².
        assert!((4.0 * b * q.omega_sq[0] - q.u[0]).abs() < 1e-12 * q.u[0]);
        checked += 1;
    }
    assert_eq!(checked, 400);
}

/// The paper's run at 250 Hz, 2 ms of delay and 20 ms motors still flies,
/// with finite metrics, and is worse than the ideal loop where the loop
/// shows: yaw tracking, peak tilt, chattering and effort of u2, steps asking
/// for ω² < 0. (Its x and y RMSE, set by the reference's steps, are not
/// worse: 0.1228 and 0.1200 m against 0.1253 and 0.1205.) With the pure sign
/// (Φ = 0) its z tracking is several times worse.
#[test]
fn the_paper_run_through_a_realistic_loop_flies_and_tracks_worse() {
    let realistic = |mut sc: Scenario| {
        sc.mixer.control_period = Some(1.0 / 250.0);
        sc.mixer.delay = 0.002;
        sc.mixer.motor = Some(MotorConfig::lag(0.02));
        sc
    };
    let ideal = run_with(&Scenario::default(), RunOptions::default()).expect("valid");
    let real = run_with(&realistic(Scenario::default()), RunOptions::default()).expect("valid");
    assert!(!real.outcome.is_diverged(), "{:?}", real.outcome);
    let (a, b) = (&ideal.metrics, &real.metrics);
    for v in b.rmse.to_array().into_iter().chain(b.effort).chain([
        b.chattering.u2,
        b.chattering.u3,
        b.peak_tilt.phi,
        b.peak_tilt.theta,
    ]) {
        assert!(v.is_finite());
    }
    assert!(
        b.rmse.psi > 1.03 * a.rmse.psi,
        "{:?} vs {:?}",
        b.rmse,
        a.rmse
    );
    assert!(b.peak_tilt.theta > 1.1 * a.peak_tilt.theta);
    assert!(b.chattering.u2 > 1.1 * a.chattering.u2);
    assert!(b.effort[1] > 1.5 * a.effort[1]);
    assert!(b.unrealisable_steps > 2 * a.unrealisable_steps);

    let mut sign = Scenario::default();
    sign.controller.gains.boundary_layer = 0.0;
    let ideal = run_with(&sign, RunOptions::default()).expect("valid");
    let real = run_with(&realistic(sign), RunOptions::default()).expect("valid");
    assert!(!real.outcome.is_diverged(), "{:?}", real.outcome);
    let (a, b) = (&ideal.metrics.rmse, &real.metrics.rmse);
    assert!(b.z > 2.0 * a.z, "Φ = 0: {b:?} vs {a:?}");
}

/// Loops drawn at random, valid or not, on short runs of the paper's and the
/// PID's: each is refused with a named field, completes or diverges; none
/// panics, and a completed one has finite metrics.
#[test]
fn random_loops_never_panic() {
    let mut rng = sosmc::noise::Pcg32::new(7, 0);
    let mut u = |a: f64, b: f64| a + (b - a) * rng.next_f64();
    let (mut refused, mut flown) = (0, 0);
    for case in 0..60 {
        let mut sc = paper(2.0);
        sc.record_every = 10;
        if u(0.0, 1.0) < 0.3 {
            sc.controller.kind = ControllerKind::Pid;
        }
        if u(0.0, 1.0) < 0.3 {
            sc.controller.gains.boundary_layer = 0.0;
        }
        sc.dt = [1e-3, 2e-3, 5e-4][(u(0.0, 3.0) as usize).min(2)];
        if u(0.0, 1.0) < 0.8 {
            let jitter = if u(0.0, 1.0) < 0.15 {
                u(0.98, 1.02)
            } else {
                1.0
            };
            sc.mixer.control_period = Some(sc.dt * u(0.5, 12.0).round() * jitter);
        }
        if u(0.0, 1.0) < 0.7 {
            sc.mixer.delay = u(-0.002, 0.05);
        }
        if u(0.0, 1.0) < 0.7 {
            let lo = u(-1.0, 2.0);
            sc.mixer.motor = Some(MotorConfig {
                tau: u(-0.005, 0.1).into(),
                omega_min: (u(0.0, 1.0) < 0.3).then_some(lo),
                omega_max: (u(0.0, 1.0) < 0.3).then(|| u(0.5, 3.0)),
                slew: (u(0.0, 1.0) < 0.3).then(|| u(-10.0, 500.0)),
            });
        }
        sc.mixer.saturate = u(0.0, 1.0) < 0.3;
        let r = std::panic::catch_unwind(|| run_with(&sc, RunOptions::default()));
        let Ok(r) = r else {
            panic!("case {case} panicked: {sc:?}");
        };
        match r {
            Err(e) => {
                let text = e.to_string();
                assert!(text.starts_with("mixer."), "case {case}: {text}");
                refused += 1;
            }
            Ok(res) => {
                if !res.outcome.is_diverged() {
                    assert!(res.metrics.rmse.to_array().iter().all(|v| v.is_finite()));
                }
                flown += 1;
            }
        }
    }
    assert!(refused > 5 && flown > 5, "{refused} refused, {flown} flown");
}

/// Records the times the simulation asks its law for a fresh output.
struct Recorder<C> {
    inner: C,
    times: Vec<f64>,
}

impl<C: Controller> Controller for Recorder<C> {
    fn compute(&mut self, inp: &ControlInput) -> ControlOutput {
        self.times.push(inp.t);
        self.inner.compute(inp)
    }
    fn reset(&mut self) {
        self.inner.reset();
        self.times.clear();
    }
}

/// With jitter J the sample j runs within [j·T, j·T + J] on the step grid,
/// one per period, late by amounts spread over that window; the seed repeats
/// them, another seed does not; without jitter the samples are j·T exactly.
#[test]
fn jittered_samples_run_late_within_their_window_and_repeat_by_seed() {
    let mut sc = paper(5.0);
    sc.mixer.control_period = Some(0.01);
    sc.mixer.jitter = 0.006;
    sc.mixer.jitter_seed = 9;
    let times = |sc: &Scenario| {
        let mut rec = Recorder {
            inner: sosmc_of(sc),
            times: Vec::new(),
        };
        run_with_controller(sc, &mut rec, CHECK).expect("valid");
        rec.times
    };
    let t = times(&sc);
    assert_eq!(t.len(), 500, "one sample per 10 ms period over 5 s");
    let mut lates = Vec::new();
    for (j, ti) in t.iter().enumerate() {
        let late = ti - j as f64 * 0.01;
        assert!((-1e-9..=0.006 + 1e-9).contains(&late), "sample {j} at {ti}");
        lates.push((late / 1e-3).round() as i64);
    }
    assert_eq!(lates[0], 0, "the first sample is at t = 0");
    // Every whole-step lateness 0…6 ms occurs (0 and 6 at half the others' rate).
    for ms in 0..=6 {
        assert!(lates.contains(&ms), "no sample {ms} ms late");
    }
    assert_eq!(times(&sc), t);
    sc.mixer.jitter_seed = 10;
    assert_ne!(times(&sc), t);
    sc.mixer.jitter = 0.0;
    let plain = times(&sc);
    assert!(
        plain
            .iter()
            .enumerate()
            .all(|(j, ti)| (ti - j as f64 * 0.01).abs() < 1e-12)
    );
}

#[test]
fn jitter_needs_a_period_longer_than_itself() {
    let mut sc = paper(1.0);
    sc.mixer.jitter = 0.002;
    let e = sc.validate().expect_err("no period").to_string();
    assert!(
        e.starts_with("mixer.jitter:") && e.contains("control_period"),
        "{e}"
    );
    sc.mixer.control_period = Some(0.002);
    let e = sc.validate().expect_err("not shorter").to_string();
    assert!(
        e.starts_with("mixer.jitter:") && e.contains("not shorter"),
        "{e}"
    );
    sc.mixer.jitter = -0.001;
    assert!(
        sc.validate()
            .expect_err("negative")
            .to_string()
            .starts_with("mixer.jitter:")
    );
    sc.mixer.jitter = 0.001;
    assert!(sc.validate().is_ok());
}
