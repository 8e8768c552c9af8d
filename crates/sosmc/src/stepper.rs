//! The simulation driven from outside: the law's output comes in one control
//! sample at a time (from Python, a learning agent, another process) instead
//! of from a [`crate::Controller`] inside the loop.
//!
//! It is the run's loop ([`crate::sim`]) cut at the law: the same reference
//! lookup, divergence checks (`sim::divergence`), sin/cos chaining
//! (`sim::step_trig`), measurement noise, mixer and actuation (sampled
//! period, delay, rotors), disturbance and plant step (`sim::held_step`), in
//! the same order. Driven with a controller's outputs it gives that run's
//! states bit for bit (`tests::driven_stepper_reproduces_the_run`).
//!
//! Per [`Vehicle::step`], with N the control period in steps:
//!
//! ```text
//! y_k = u (the given output), held for k+1 … k+N−1
//! x_{j+1} = Φ(x_j, M·ω²(y)) for j = k … k+N−1, stopping at a divergence or at the end
//! observe at k+N: the measured state x̃ = x + σ ⊙ N(0, 1), the reference r(t_{k+N})
//! ```
//!
//! Not supported: `control_update: "stage"` (the law at each RK4 stage needs
//! the law inside the step) and metrics (a caller that wants the run's metrics
//! flies it with [`crate::run_with_controller`]).

use crate::actuation::{Actuation, Ideal, Loop};
use crate::control::ControlOutput;
use crate::mixer::{Mixed, Mixer};
use crate::noise::{Pcg32, corrupt};
use crate::params::Derived;
use crate::plant::Wrench;
use crate::reference::{RefSample, Track};
use crate::scenario::{ControlUpdate, Scenario, ScenarioError};
use crate::sim::{RK45_COLLAPSED, divergence, held_step, step_trig};
use crate::state::{Inputs, State, Trig, idx};

/// A validated scenario compiled once for any number of [`Vehicle`]s.
#[derive(Clone, Debug)]
pub struct Stepper {
    sc: Scenario,
    plant: Derived,
    track: Track,
    mixer: Mixer,
    sigma: State,
    noisy: bool,
    disturbed: bool,
    steps: u64,
    period: u64,
}

/// Where a vehicle is.
#[derive(Clone, Debug, PartialEq)]
pub enum Status {
    /// Waiting for the law's output at the current step.
    Flying,
    /// Stopped by the divergence checks at `t` (step `step`), for `reason`.
    Diverged { t: f64, step: u64, reason: String },
    /// At the scenario's end (t = duration): nothing is left to step.
    Ended,
}

/// The ideal loop or the sampled one, chosen per scenario as the run does.
#[derive(Clone, Debug)]
enum Act {
    Ideal(Ideal),
    Loop(Box<Loop>),
}

impl Act {
    fn samples_at(&self, k: u64) -> bool {
        match self {
            Act::Ideal(a) => a.samples_at(k),
            Act::Loop(a) => a.samples_at(k),
        }
    }
    fn held(&self) -> ControlOutput {
        match self {
            Act::Ideal(a) => a.held(),
            Act::Loop(a) => a.held(),
        }
    }
    fn actuate(&mut self, k: u64, sampled: bool, out: &ControlOutput, m: &Mixer) -> Mixed {
        match self {
            Act::Ideal(a) => a.actuate(k, sampled, out, m),
            Act::Loop(a) => a.actuate(k, sampled, out, m),
        }
    }
    fn step(
        &mut self,
        sc: &Scenario,
        d: &Derived,
        x: &State,
        trig: &Trig,
        u: &Inputs,
        w: &Wrench,
    ) -> Option<State> {
        match self {
            Act::Ideal(a) => held_step(sc, d, a, x, trig, u, w),
            Act::Loop(a) => held_step(sc, d, a.as_mut(), x, trig, u, w),
        }
    }
}

impl Stepper {
    /// Validates the scenario and compiles its reference, plant and mixer.
    pub fn new(sc: &Scenario) -> Result<Self, ScenarioError> {
        sc.validate()?;
        if sc.control_update == ControlUpdate::Stage {
            return Err(ScenarioError::Invalid {
                field: "control_update".into(),
                problem: "\"stage\" evaluates the law at every RK4 stage, inside the step; \
                          a law driven from outside gives one output per step: use \"held\""
                    .into(),
            });
        }
        if sc.sensors.is_some() {
            return Err(ScenarioError::Invalid {
                field: "sensors".into(),
                problem: "a law driven from outside is handed the true state (with `noise`, if any); \
                          the sensors and their estimator run only in the lab's own loop: remove sensors"
                    .into(),
            });
        }
        if sc.mixer.jitter != 0.0 {
            return Err(ScenarioError::Invalid {
                field: "mixer.jitter".into(),
                problem: "a law driven from outside samples when it is stepped: its jitter is the caller's; set mixer.jitter to 0"
                    .into(),
            });
        }
        let x0 = sc.initial;
        let start = [x0[idx::X], x0[idx::Y], x0[idx::Z], x0[idx::PSI]];
        let steps = sc.steps();
        Ok(Self {
            plant: sc.plant.derived(),
            track: Track::new(&sc.reference, sc.dt, start, steps as f64 * sc.dt),
            mixer: Mixer::new(&sc.mixer, sc.plant.b, sc.plant.k),
            sigma: sc.noise.sigmas(),
            noisy: sc.noise.is_active(),
            disturbed: !sc.disturbance.is_zero(),
            steps,
            period: Loop::new(sc).map_or(1, |l| l.period),
            sc: sc.clone(),
        })
    }

    pub fn scenario(&self) -> &Scenario {
        &self.sc
    }

    /// Plant steps of the whole scenario (t runs from 0 to `steps`·dt).
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Plant steps per control sample (the sampled loop's N; 1 in the ideal loop).
    pub fn period(&self) -> u64 {
        self.period
    }

    /// The law's sampling period N·dt, s: what a law's internal integrator advances by.
    pub fn control_dt(&self) -> f64 {
        self.period as f64 * self.sc.dt
    }

    /// A vehicle at the scenario's initial state, observed at t = 0, drawing its
    /// measurement noise from `noise_seed` (a run of the scenario draws from
    /// `noise.seed`).
    pub fn vehicle(&self, noise_seed: u64) -> Vehicle {
        let mut v = Vehicle {
            x: self.sc.initial,
            k: 0,
            trig: Trig::of(&self.sc.initial),
            prev: None,
            rng: Pcg32::new(noise_seed, 0),
            seg: None,
            hint: 0,
            next_switch: 0,
            held_ref: None,
            r: RefSample::default(),
            measured: self.sc.initial,
            act: match Loop::new(&self.sc) {
                None => Act::Ideal(Ideal),
                Some(l) => Act::Loop(Box::new(l)),
            },
            status: Status::Flying,
        };
        v.arrive(self);
        v
    }
}

/// One quadrotor flown by a [`Stepper`]'s scenario.
#[derive(Clone, Debug)]
pub struct Vehicle {
    x: State,
    k: u64,
    trig: Trig,
    prev: Option<([f64; 3], Trig)>,
    rng: Pcg32,
    seg: Option<usize>,
    hint: usize,
    next_switch: u64,
    held_ref: Option<RefSample>,
    r: RefSample,
    measured: State,
    act: Act,
    status: Status,
}

impl Vehicle {
    /// The true state.
    pub fn state(&self) -> &State {
        &self.x
    }

    /// What the law measures at this sample: the state with the scenario's
    /// noise (the true state without noise).
    pub fn measured(&self) -> &State {
        &self.measured
    }

    /// sin/cos of the true state's angles as the run's loop computes them
    /// (what it hands a law when there is no noise).
    pub fn trig(&self) -> &Trig {
        &self.trig
    }

    /// The reference at this step: position, velocity, acceleration of x, y, z, ψ.
    pub fn reference(&self) -> &RefSample {
        &self.r
    }

    /// The plant step index k (t = k·dt).
    pub fn step_index(&self) -> u64 {
        self.k
    }

    /// t_k = k·dt, computed as the run's loop does.
    pub fn t(&self, st: &Stepper) -> f64 {
        (self.k as i64) as f64 * st.sc.dt
    }

    pub fn status(&self) -> &Status {
        &self.status
    }

    pub fn is_flying(&self) -> bool {
        self.status == Status::Flying
    }

    /// Stops a flying vehicle here, as diverged for `reason` (an output the
    /// caller found unusable, such as a NaN).
    pub fn fail(&mut self, st: &Stepper, reason: String) {
        if self.is_flying() {
            self.status = Status::Diverged {
                t: self.t(st),
                step: self.k,
                reason,
            };
        }
    }

    /// Applies the law's output `u` (u1…u4) and advances to the next control
    /// sample, the end of the scenario, or a divergence. Does nothing and
    /// returns false if the vehicle was not flying.
    pub fn step(&mut self, st: &Stepper, u: &Inputs) -> bool {
        if !self.is_flying() {
            return false;
        }
        let out = ControlOutput::from(*u);
        loop {
            let k = self.k;
            let t = self.t(st);
            let sampled = self.act.samples_at(k);
            let o = if sampled { out } else { self.act.held() };
            let mixed = self.act.actuate(k, sampled, &o, &st.mixer);
            let w = if st.disturbed {
                st.sc.disturbance.at(t)
            } else {
                Wrench::default()
            };
            let x = self.x;
            self.prev = Some(([x[idx::PHI], x[idx::THETA], x[idx::PSI]], self.trig));
            match self
                .act
                .step(&st.sc, &st.plant, &x, &self.trig, &mixed.u, &w)
            {
                Some(y) => self.x = y,
                None => {
                    self.status = Status::Diverged {
                        t,
                        step: k,
                        reason: RK45_COLLAPSED.into(),
                    };
                    return true;
                }
            }
            self.k += 1;
            self.arrive(st);
            if !self.is_flying() || self.act.samples_at(self.k) {
                return true;
            }
        }
    }

    /// The start of step k, as the run's loop begins it: sin/cos, the
    /// divergence checks, the reference, the noise when the law samples.
    fn arrive(&mut self, st: &Stepper) {
        let k = self.k;
        self.trig = step_trig(self.prev.as_ref(), k, &self.x);
        if let Some(reason) = divergence(&self.x, &self.trig, &st.sc) {
            self.status = Status::Diverged {
                t: self.t(st),
                step: k,
                reason,
            };
            return;
        }
        if k >= self.next_switch {
            self.seg = st.track.segment_at(k, self.hint);
            if let Some(s) = self.seg {
                self.hint = s;
            }
            self.next_switch = st.track.next_switch_after(k);
            self.held_ref = st
                .track
                .is_constant_in(self.seg)
                .then(|| st.track.sample(k, self.seg));
        }
        self.r = match self.held_ref {
            Some(r) => r,
            None => st.track.sample(k, self.seg),
        };
        self.measured = if st.noisy && self.act.samples_at(k) {
            corrupt(&mut self.rng, &self.x, &st.sigma)
        } else {
            self.x
        };
        if k == st.steps {
            self.status = Status::Ended;
        }
    }
}

/// The reference as 12 numbers: (x, y, z, ψ), their velocities, their
/// accelerations, the layout the Python bindings hand out.
pub fn reference_row(r: &RefSample) -> [f64; 12] {
    let mut o = [0.0; 12];
    o[..4].copy_from_slice(&r.pos);
    o[4..8].copy_from_slice(&r.vel);
    o[8..].copy_from_slice(&r.acc);
    o
}

/// Squared tracking error of (x, y, z, ψ) against the reference's position:
/// (x − x_r)² + (y − y_r)² + (z − z_r)² + (ψ − ψ_r)².
pub fn tracking_error_sq(x: &State, r: &RefSample) -> f64 {
    let p = [x[idx::X], x[idx::Y], x[idx::Z], x[idx::PSI]];
    (0..4).map(|i| (p[i] - r.pos[i]) * (p[i] - r.pos[i])).sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::{ControlInput, Controller};
    use crate::sim::{RunOptions, run_with};
    use crate::{Pid, Sosmc};

    const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
    const FNV_PRIME: u64 = 0x0000_0100_0000_01b3;

    fn fnv(mut h: u64, x: &State) -> u64 {
        for v in x {
            for b in v.to_bits().to_le_bytes() {
                h ^= u64::from(b);
                h = h.wrapping_mul(FNV_PRIME);
            }
        }
        h
    }

    /// Flies `sc` through the stepper with the scenario's own law, handed what
    /// the run's loop hands it; the checksum of every state at every step and
    /// the final status.
    fn drive<C: Controller>(sc: &Scenario, ctl: &mut C) -> (u64, Status, u64) {
        let st = Stepper::new(sc).expect("valid");
        let mut v = st.vehicle(sc.noise.seed);
        let mut h = FNV_OFFSET;
        // The stepper stops only at samples: at period 1 that is every step,
        // every state the run hashes.
        assert_eq!(st.period(), 1);
        while v.is_flying() {
            h = fnv(h, v.state());
            let noisy = sc.noise.is_active();
            let trig = if noisy {
                Trig::of(v.measured())
            } else {
                *v.trig()
            };
            let out = ctl.compute(&ControlInput {
                t: v.t(&st),
                dt: st.control_dt(),
                x: v.measured(),
                trig: &trig,
                r: v.reference(),
            });
            v.step(&st, &out.u);
        }
        if v.status() == &Status::Ended {
            h = fnv(h, v.state());
        }
        (h, v.status().clone(), v.step_index())
    }

    fn scenarios() -> Vec<Scenario> {
        let mut out = vec![Scenario::default()];
        let mut noisy = Scenario::default();
        noisy.duration = 8.0;
        noisy.noise.sigma_angle = 0.002;
        noisy.noise.sigma_position = 0.003;
        noisy.noise.seed = 9;
        noisy.disturbance.wind_force = [0.4, -0.3, 0.0];
        noisy.disturbance.gust = Some(crate::disturbance::Gust {
            start: 2.0,
            duration: 0.5,
            force: [1.0, 0.0, 0.0],
            torque: [0.0, 0.01, 0.0],
        });
        out.push(noisy);
        let mut sat = Scenario::default();
        sat.duration = 6.0;
        sat.mixer.saturate = true;
        sat.mixer.omega_sq_max = 0.8;
        sat.integrator = crate::integrate::Method::Rk45;
        out.push(sat);
        let mut pid = Scenario::default();
        pid.duration = 6.0;
        pid.controller.kind = crate::ControllerKind::Pid;
        pid.mixer.motor = Some(crate::actuation::MotorConfig::lag(0.02));
        out.push(pid);
        let mut stw = Scenario::default();
        stw.duration = 4.0;
        stw.controller.kind = crate::ControllerKind::SuperTwisting;
        out.push(stw);
        let mut implicit = Scenario::default();
        implicit.duration = 4.0;
        implicit.controller.gains.boundary_layer = 0.0;
        implicit.controller.gains.sliding = crate::Sliding::Implicit;
        out.push(implicit);
        // Diverges mid-run: the limits tighter than the path's first leg.
        let mut bad = Scenario::default();
        bad.duration = 10.0;
        bad.limits.max_translation = 0.3;
        out.push(bad);
        out
    }

    /// Driven with the scenario's own law, the stepper gives the run's states
    /// bit for bit (the checksum of every state at every step), and stops
    /// where the run stops, on the paper run and on noisy, gusty, saturated,
    /// RK45, PID-with-motors and diverging scenarios.
    #[test]
    fn driven_stepper_reproduces_the_run() {
        let mut diverged = 0;
        for (i, sc) in scenarios().iter().enumerate() {
            let run = run_with(sc, RunOptions { checksum: true }).expect("valid");
            let c = &sc.controller;
            let (h, status, k) = match c.kind {
                crate::ControllerKind::Sosmc => {
                    drive(sc, &mut Sosmc::new(&c.model, c.gains, c.placement))
                }
                crate::ControllerKind::Pid => drive(sc, &mut Pid::new(&c.model, c.pid)),
                crate::ControllerKind::SuperTwisting => drive(
                    sc,
                    &mut crate::SuperTwisting::new(
                        &c.model,
                        c.gains,
                        c.placement,
                        c.super_twisting,
                    ),
                ),
            };
            assert_eq!(Some(h), run.checksum, "case {i}: checksum");
            match (&run.outcome, &status) {
                (crate::Outcome::Completed, Status::Ended) => {
                    assert_eq!(k, sc.steps(), "case {i}")
                }
                (
                    crate::Outcome::Diverged { step, reason, .. },
                    Status::Diverged {
                        step: s, reason: r, ..
                    },
                ) => {
                    diverged += 1;
                    assert_eq!((step, reason), (s, r), "case {i}");
                }
                (a, b) => panic!("case {i}: run {a:?}, stepper {b:?}"),
            }
        }
        assert_eq!(diverged, 1, "the diverging case must diverge");
    }

    /// With a control period, a delay and the rotors' lag, the stepper's
    /// states at the samples are the run's (recorded every period) bit for bit.
    #[test]
    fn the_sampled_loop_is_the_runs_at_every_sample() {
        let mut sc = Scenario::default();
        sc.duration = 5.0;
        sc.mixer.control_period = Some(0.003);
        sc.mixer.delay = 0.002;
        sc.mixer.motor = Some(crate::actuation::MotorConfig::lag(0.02));
        sc.record_every = 3;
        let run = run_with(&sc, RunOptions::default()).expect("valid");
        let st = Stepper::new(&sc).expect("valid");
        let c = &sc.controller;
        let mut law = Sosmc::new(&c.model, c.gains, c.placement);
        let mut v = st.vehicle(sc.noise.seed);
        let mut i = 0;
        while v.is_flying() {
            let s = &run.samples[i];
            assert_eq!(s.t.to_bits(), v.t(&st).to_bits(), "sample {i}");
            assert_eq!(
                format!("{:?}", s.x),
                format!("{:?}", v.state()),
                "sample {i}"
            );
            let out = law.compute(&ControlInput {
                t: v.t(&st),
                dt: st.control_dt(),
                x: v.measured(),
                trig: v.trig(),
                r: v.reference(),
            });
            v.step(&st, &out.u);
            i += 1;
        }
        assert_eq!(v.status(), &Status::Ended);
        // 5 s at 3 ms: 1,667 samples (k = 0, 3, …, 4,998) and the last state at k = 5,000.
        assert_eq!(i, 1667);
        let last = run.samples.last().expect("samples");
        assert_eq!(format!("{:?}", last.x), format!("{:?}", v.state()));
    }

    /// With a control period of N steps, one `step` advances N plant steps,
    /// and the law is asked only at the samples.
    #[test]
    fn a_control_period_steps_whole_samples() {
        let mut sc = Scenario::default();
        sc.duration = 1.0;
        sc.mixer.control_period = Some(0.004);
        let st = Stepper::new(&sc).expect("valid");
        assert_eq!(st.period(), 4);
        let mut v = st.vehicle(1);
        let hover = [sc.plant.m * sc.plant.g, 0.0, 0.0, 0.0];
        let mut n = 0;
        while v.step(&st, &hover) {
            n += 1;
        }
        assert_eq!(n, 250);
        assert_eq!(v.status(), &Status::Ended);
        assert_eq!(v.step_index(), 1000);
        assert!(!v.step(&st, &hover), "an ended vehicle does not step");
    }

    /// A NaN output makes the state non-finite and the next check stops the vehicle.
    #[test]
    fn a_nan_output_diverges_at_the_next_step() {
        let st = Stepper::new(&Scenario::default()).expect("valid");
        let mut v = st.vehicle(1);
        v.step(&st, &[f64::NAN, 0.0, 0.0, 0.0]);
        match v.status() {
            Status::Diverged { step, reason, .. } => {
                assert_eq!(*step, 1);
                assert!(reason.contains("not finite"), "{reason}");
            }
            s => panic!("{s:?}"),
        }
    }

    #[test]
    fn per_stage_control_is_refused_by_name() {
        let mut sc = Scenario::default();
        sc.control_update = ControlUpdate::Stage;
        let e = Stepper::new(&sc).expect_err("refused").to_string();
        assert!(e.starts_with("control_update:"), "{e}");
    }
}
