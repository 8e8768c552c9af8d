//! The simulation loop: reference → controller → mixer → plant, with
//! divergence detection and online metrics.
//!
//! Conventions: t_k = k·dt; the control is computed from the (measured) state
//! at t_k and held over [t_k, t_k+1); waypoint segments switch at integer step
//! indices; the disturbance is sampled at t_k and held like the control.
//! With a control period, delay or motor model the law is sampled every N
//! steps and its output reaches the rotors later ([`crate::actuation`]).

use crate::actuation::{Actuation, Ideal, Loop};
use crate::complex::Complex;
use crate::control::pid::Pid;
use crate::control::placement::{Cubic, settling_estimate, zeta_wn};
use crate::control::sliding::Sliding;
use crate::control::sosmc::{COS_GUARD, ExplicitSosmc, Sosmc};
use crate::control::super_twisting::SuperTwisting;
use crate::control::{ControlInput, Controller};
use crate::integrate::{Method, rk4_stage_step, rk4_step, rk45_interval};
use crate::metrics::{Accumulator, Metrics};
use crate::mixer::Mixer;
use crate::noise::{Pcg32, corrupt};
use crate::plant::Wrench;
use crate::reference::Track;
use crate::scenario::{ControlUpdate, ControllerKind, Scenario, ScenarioError};
use crate::sensing::{Estimator, Measure, TrueState};
use crate::state::{Inputs, State, Trig, idx};
use serde::{Deserialize, Serialize};

/// One stored trajectory sample.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    pub t: f64,
    pub x: State,
    /// Commanded u1…u4 at this sample (with a control period: the law's held output).
    pub u: Inputs,
    /// The u1…u4 the plant received over the step (differs from `u` only when the
    /// mixer saturates, or with a delay or motors: then the u the rotors
    /// deliver at the step's start).
    pub u_applied: Inputs,
    /// Sliding variables s1…s4.
    pub s: [f64; 4],
    /// Sliding-surface coefficients c1…c8 in use at this sample.
    pub c: [f64; 8],
    /// Reference (x, y, z, ψ).
    pub r: [f64; 4],
    /// Commanded rotor ω² (with a delay: of the delayed output; with motors:
    /// their demand, not what they deliver).
    pub omega_sq: [f64; 4],
}

/// How a run ended.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum Outcome {
    Completed,
    /// Stopped at `t` (step `step`) for `reason`; the result holds the run up to there.
    Diverged {
        t: f64,
        step: u64,
        reason: String,
    },
}

impl Outcome {
    pub fn is_diverged(&self) -> bool {
        matches!(self, Outcome::Diverged { .. })
    }
}

/// The designed characteristic polynomial of one under-actuated channel.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ChannelDesign {
    pub cubic: Cubic,
    pub poles: [Complex; 3],
    pub hurwitz: bool,
    /// ζ and ωn of the complex pair, if there is one.
    pub zeta: Option<f64>,
    pub wn: Option<f64>,
    /// Predicted 2 % settling time from the slowest pole, s.
    pub settling_estimate: Option<f64>,
}

impl ChannelDesign {
    pub fn of(d: &crate::control::placement::Design) -> Self {
        let cubic = d.cubic();
        let poles = d.poles();
        let pair = poles.iter().find(|p| p.im > 0.0).copied();
        let zw = pair.map(zeta_wn);
        Self {
            cubic,
            poles,
            hurwitz: cubic.is_hurwitz(),
            zeta: zw.map(|z| z.0),
            wn: zw.map(|z| z.1),
            settling_estimate: settling_estimate(&poles),
        }
    }
}

/// What a run returns.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SimResult {
    pub outcome: Outcome,
    pub metrics: Metrics,
    /// x–θ and y–φ designs.
    pub design: [ChannelDesign; 2],
    /// Decimated trajectory (every `record_every` steps, plus the last state).
    pub samples: Vec<Sample>,
    /// Steps integrated.
    pub steps: u64,
    /// FNV-1a hash of the bits of every state at every step, if asked for.
    pub checksum: Option<u64>,
    /// With sensors ([`crate::sensing`]): the controller's estimate at each
    /// stored sample (same length as `samples`); empty when it saw the true state.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub estimated: Vec<State>,
    /// With sensors: how far the estimate was from the truth.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub estimation: Option<crate::sensing::EstimationError>,
}

impl SimResult {
    /// True when both channels' designed polynomials are Hurwitz.
    pub fn design_stable(&self) -> bool {
        self.design.iter().all(|d| d.hurwitz)
    }
    pub fn final_state(&self) -> Option<&State> {
        self.samples.last().map(|s| &s.x)
    }
}

/// Options that change what is recorded, not what is simulated.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RunOptions {
    /// Hash every state at every step (for cross-platform determinism checks).
    pub checksum: bool,
}

/// Steps between fresh sin/cos evaluations of the step-start angles. In between,
/// sin(a+δ) = sin a·cos δ + cos a·sin δ carries them on for up to 15 steps; on
/// the paper run the values so chained stay within 1.3e-15 (6·2⁻⁵²) of fresh ones
/// (measured; the unit test checks one rotation to 4·2⁻⁵²).
pub(crate) const TRIG_REFRESH: u64 = 16;

pub(crate) const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
const FNV_PRIME: u64 = 0x0000_0100_0000_01b3;

#[inline]
pub(crate) fn fnv_state(mut h: u64, x: &State) -> u64 {
    for v in x {
        for b in v.to_bits().to_le_bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(FNV_PRIME);
        }
    }
    h
}

/// sin/cos of the step-start angles at step `k`: fresh every [`TRIG_REFRESH`]
/// steps (and at the first), in between rotated on from the previous step's
/// (`prev`: its angles and their sin/cos) by the small increment,
/// sin(a+δ) = sin a·cos δ + cos a·sin δ. Shared by the run's loop and
/// [`crate::stepper`], so that both see the same bits.
#[inline(always)]
pub(crate) fn step_trig(prev: Option<&([f64; 3], Trig)>, k: u64, x: &State) -> Trig {
    match prev {
        Some((ap, tp)) if !k.is_multiple_of(TRIG_REFRESH) => tp.shifted_by(
            x[idx::PHI] - ap[0],
            x[idx::THETA] - ap[1],
            x[idx::PSI] - ap[2],
            &[x[idx::PHI], x[idx::THETA], x[idx::PSI]],
        ),
        _ => Trig::of(x),
    }
}

/// Why a run stops when RK45 cannot meet its tolerances within a step.
pub(crate) const RK45_COLLAPSED: &str = "adaptive step size collapsed";

/// One plant step x(t+dt) = Φ(x(t), u) with the input and the wrench held
/// (zero-order hold), by the scenario's integrator, or by the actuation's own
/// step when the rotors move within it. `None`: RK45's step size collapsed.
/// Shared by the run's loop and [`crate::stepper`].
#[inline(always)]
pub(crate) fn held_step<A: Actuation>(
    sc: &Scenario,
    plant: &crate::params::Derived,
    act: &mut A,
    x: &State,
    trig: &Trig,
    u: &Inputs,
    w: &Wrench,
) -> Option<State> {
    let dt = sc.dt;
    if let Some(y) = act.step(plant, x, w, dt) {
        return Some(y);
    }
    match sc.integrator {
        Method::Rk4 => Some(rk4_step(plant, x, trig, u, w, dt)),
        Method::Rk45 => rk45_interval(plant, x, u, w, dt, &sc.rk45).map(|(y, _)| y),
    }
}

/// The divergence checks at a step's start: the reason the run stops, or `None`.
#[inline]
pub(crate) fn divergence(x: &State, trig: &Trig, sc: &Scenario) -> Option<String> {
    // A filter for the common case, the slow path below decides and names the
    // culprit. Every comparison is false for NaN, and the bounds are capped at
    // f64::MAX so that an infinite state fails them even under an infinite
    // limit: passing them means every state is finite and within its limit,
    // and cos φ·cos θ (NaN if φ or θ is) is above the guard, so the slow path
    // would find nothing. No short-circuit: the twelve tests run side by side.
    let lim = &sc.limits;
    let lt = lim.max_translation.min(f64::MAX);
    let lr = lim.max_rate.min(f64::MAX);
    let bound = |i: usize| match i {
        idx::X | idx::DX | idx::Y | idx::DY | idx::Z | idx::DZ => lt,
        idx::DPHI | idx::DTHETA | idx::DPSI => lr,
        _ => f64::MAX,
    };
    let within = (0..x.len()).fold(true, |ok, i| ok & (x[i].abs() <= bound(i)));
    let cc = trig.cphi * trig.ctheta;
    if within & (cc >= COS_GUARD) {
        return None;
    }
    divergence_reason(x, cc, sc)
}

#[cold]
fn divergence_reason(x: &State, cc: f64, sc: &Scenario) -> Option<String> {
    use crate::state::STATE_NAMES;
    if let Some(i) = x.iter().position(|v| !v.is_finite()) {
        return Some(format!("state {} is not finite", STATE_NAMES[i]));
    }
    let lim = &sc.limits;
    for i in [idx::X, idx::DX, idx::Y, idx::DY, idx::Z, idx::DZ] {
        if x[i].abs() > lim.max_translation {
            return Some(format!(
                "|{}| = {:.3e} exceeds {}",
                STATE_NAMES[i],
                x[i].abs(),
                lim.max_translation
            ));
        }
    }
    for i in [idx::DPHI, idx::DTHETA, idx::DPSI] {
        if x[i].abs() > lim.max_rate {
            return Some(format!(
                "|{}| = {:.3e} rad/s exceeds {}",
                STATE_NAMES[i],
                x[i].abs(),
                lim.max_rate
            ));
        }
    }
    if cc < COS_GUARD {
        return Some(format!(
            "tilted past the guard: cos(phi)·cos(theta) = {cc:.6} < {COS_GUARD}"
        ));
    }
    // cos φ·cos θ can be NaN only if an angle is, which the first check caught.
    None
}

/// Validates and runs a scenario.
pub fn run(sc: &Scenario) -> Result<SimResult, ScenarioError> {
    run_with(sc, RunOptions::default())
}

/// Validates and runs a scenario with options, with the controller its
/// `controller.kind` names.
pub fn run_with(sc: &Scenario, opts: RunOptions) -> Result<SimResult, ScenarioError> {
    sc.validate()?;
    let c = &sc.controller;
    Ok(match c.kind {
        ControllerKind::Sosmc => {
            let law = Sosmc::new(&c.model, c.gains, c.placement);
            match c.gains.sliding {
                Sliding::Explicit => simulate(sc, &mut ExplicitSosmc(law), opts),
                Sliding::Implicit => simulate(sc, &mut { law }, opts),
            }
        }
        ControllerKind::Pid => simulate(sc, &mut Pid::new(&c.model, c.pid), opts),
        ControllerKind::SuperTwisting => simulate(
            sc,
            &mut SuperTwisting::new(&c.model, c.gains, c.placement, c.super_twisting),
            opts,
        ),
    })
}

/// Runs any controller on the scenario's plant, mixer, noise, disturbances,
/// integrator, divergence checks and metrics (the scenario's `controller`
/// section is then only used for the designs reported in the result). The
/// controller is [`Controller::reset`] first.
pub fn run_with_controller<C: Controller>(
    sc: &Scenario,
    ctl: &mut C,
    opts: RunOptions,
) -> Result<SimResult, ScenarioError> {
    sc.validate()?;
    ctl.reset();
    Ok(simulate(sc, ctl, opts))
}

/// Runs an already validated scenario: on an x86-64 CPU with AVX2, the same
/// loop compiled for it ([`simulate_avx2`]), else for the baseline target.
///
/// Why: the loop is bound by how many instructions it issues, not by its
/// arithmetic. Compiled for baseline x86-64 (SSE2, two-operand instructions,
/// 128-bit registers), a third of its instructions were register copies and
/// the packing of pairs; with AVX's three-operand forms the paper run issues
/// 19 % fewer instructions (callgrind: 1,625 → 1,316 per step). The results are
/// the same bits: Rust never fuses a multiply and an add (no FMA contraction)
/// and never reassociates, so the same IEEE operations run in the same order
/// whichever encoding carries them (`avx2_and_baseline_loops_agree_bit_for_bit`).
///
/// The paper's ideal loop runs [`Ideal`], whose answers are constants, so its
/// loop compiles to what it was before the sampled loop existed; a scenario
/// with a control period, delay or motor model runs [`Loop`]
/// ([`crate::actuation`]).
///
/// Likewise the law sees the true state through [`TrueState`], whose answers
/// are constants, unless the scenario has sensors ([`Estimator`]).
fn simulate<C: Controller>(sc: &Scenario, ctl: &mut C, opts: RunOptions) -> SimResult {
    match (Loop::new(sc), Estimator::new(sc)) {
        (None, None) => simulate_on(sc, ctl, opts, Ideal, TrueState),
        (Some(l), None) => simulate_on(sc, ctl, opts, l, TrueState),
        (None, Some(e)) => simulate_on(sc, ctl, opts, Ideal, e),
        (Some(l), Some(e)) => simulate_on(sc, ctl, opts, l, e),
    }
}

#[inline(always)]
fn simulate_on<C: Controller, A: Actuation, M: Measure>(
    sc: &Scenario,
    ctl: &mut C,
    opts: RunOptions,
    act: A,
    sense: M,
) -> SimResult {
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx2") {
        // SAFETY: `simulate_avx2` needs AVX2, which the CPU was just seen to have.
        return unsafe { simulate_avx2(sc, ctl, opts, act, sense) };
    }
    simulate_body(sc, ctl, opts, act, sense)
}

/// [`simulate_body`] compiled with AVX2 enabled (see [`simulate`]).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn simulate_avx2<C: Controller, A: Actuation, M: Measure>(
    sc: &Scenario,
    ctl: &mut C,
    opts: RunOptions,
    act: A,
    sense: M,
) -> SimResult {
    simulate_body(sc, ctl, opts, act, sense)
}

/// The loop for the baseline target, for the test that compares it with
/// [`simulate_avx2`].
#[cfg(all(test, target_arch = "x86_64"))]
fn simulate_baseline<C: Controller, A: Actuation, M: Measure>(
    sc: &Scenario,
    ctl: &mut C,
    opts: RunOptions,
    act: A,
    sense: M,
) -> SimResult {
    simulate_body(sc, ctl, opts, act, sense)
}

/// The simulation loop, inlined into each of its compiled forms.
#[inline(always)]
fn simulate_body<C: Controller, A: Actuation, M: Measure>(
    sc: &Scenario,
    ctl: &mut C,
    opts: RunOptions,
    mut act: A,
    mut sensing: M,
) -> SimResult {
    let plant = sc.plant.derived();
    let pl = sc.controller.placement;
    let stage = sc.control_update == ControlUpdate::Stage;
    let dt = sc.dt;
    let n = sc.steps();
    let x0 = sc.initial;
    let start = [x0[idx::X], x0[idx::Y], x0[idx::Z], x0[idx::PSI]];
    let track = Track::new(&sc.reference, dt, start, n as f64 * dt);
    let mut acc = Accumulator::new(
        &track,
        dt,
        start,
        n,
        sc.mixer.saturate || crate::actuation::is_active(&sc.mixer),
    );
    let control_dt = act.control_dt(dt);
    let noisy = sc.noise.is_active();
    let sigma = sc.noise.sigmas();
    let mut rng = Pcg32::new(sc.noise.seed, 0);
    let disturbed = !sc.disturbance.is_zero();
    let every = u64::from(sc.record_every);
    let mut samples = Vec::with_capacity((n / every + 2) as usize);
    let mut checksum = opts.checksum.then_some(FNV_OFFSET);
    let mixer = Mixer::new(&sc.mixer, sc.plant.b, sc.plant.k);

    let mut x = x0;
    let mut hint = 0usize;
    let mut seg = None;
    let mut next_switch = 0u64;
    let mut target = track.target(None);
    let mut held = None;
    let mut until_record = 0u64;
    let mut outcome = Outcome::Completed;
    let mut k_end = 0;
    let mut prev: Option<([f64; 3], Trig)> = None;
    let mut estimated = Vec::new();
    for k in 0..=n {
        // t_k = k·dt. Through i64: the same value for every k below 2⁶³, and
        // one conversion instruction where u64 → f64 takes several on x86-64.
        let t = (k as i64) as f64 * dt;
        // sin/cos of the step-start angles: fresh every TRIG_REFRESH steps, in
        // between rotated on from the previous step's by the (small) increment.
        let trig = step_trig(prev.as_ref(), k, &x);
        if let Some(reason) = divergence(&x, &trig, sc) {
            outcome = Outcome::Diverged { t, step: k, reason };
            break;
        }
        if let Some(h) = checksum.as_mut() {
            *h = fnv_state(*h, &x);
        }
        // The active segment changes only at switch steps: look it up then,
        // with its target pose and, when it is constant over the segment, the
        // reference sample.
        if k >= next_switch {
            seg = track.segment_at(k, hint);
            if let Some(s) = seg {
                hint = s;
            }
            next_switch = track.next_switch_after(k);
            target = track.target(seg);
            held = track.is_constant_in(seg).then(|| track.sample(k, seg));
        }
        let r = match held {
            Some(r) => r,
            None => track.sample(k, seg),
        };
        // The law runs at this step (always, in the ideal loop).
        let sampled = act.samples_at(k);
        // The noise drawn at the step's start (when the law samples); a
        // per-stage evaluation sees the same measurement error on the stage's state.
        // With sensors, the estimate (advanced every step, at the sensors'
        // own rates) is what the law samples.
        let offset = |xm: State| {
            let mut d = [0.0; crate::state::N_STATES];
            for i in 0..d.len() {
                d[i] = xm[i] - x[i];
            }
            (xm, d)
        };
        let noise = match sensing.step(k, &x) {
            Some(xm) => sampled.then(|| offset(xm)),
            None => (noisy & sampled).then(|| offset(corrupt(&mut rng, &x, &sigma))),
        };
        let out = match &noise {
            _ if !sampled => act.held(),
            Some((xm, _)) => ctl.compute(&ControlInput {
                t,
                dt: control_dt,
                x: xm,
                trig: &Trig::of(xm),
                r: &r,
            }),
            None => ctl.compute(&ControlInput {
                t,
                dt: control_dt,
                x: &x,
                trig: &trig,
                r: &r,
            }),
        };
        let mixed = act.actuate(k, sampled, &out, &mixer);
        let last = k == n;
        acc.record(
            k,
            &x,
            &r.pos,
            seg,
            &target,
            (!last).then_some((&out.u, &mixed.u, mixed.realisable)),
        );
        k_end = k + 1;
        if until_record == 0 || last {
            until_record = every;
            samples.push(Sample {
                t,
                x,
                u: out.u,
                u_applied: mixed.u,
                s: out.s,
                c: out.c,
                r: r.pos,
                omega_sq: mixed.omega_sq,
            });
            if let Some(e) = sensing.estimate() {
                estimated.push(*e);
            }
        }
        until_record -= 1;
        if last {
            break;
        }
        let w = if disturbed {
            sc.disturbance.at(t)
        } else {
            Wrench::default()
        };
        // The angles and their sin/cos are all the next step's rotation needs.
        prev = Some(([x[idx::PHI], x[idx::THETA], x[idx::PSI]], trig));
        let next = match sc.integrator {
            Method::Rk4 if stage => Some(match act.step(&plant, &x, &w, dt) {
                Some(y) => y,
                None => {
                    let offset = noise.as_ref().map(|(_, d)| *d);
                    let mut stage_u = |ts: f64, xs: &State| {
                        let xm = match offset {
                            Some(d) => std::array::from_fn(|i| xs[i] + d[i]),
                            None => *xs,
                        };
                        let rs = track.sample_at(ts, seg);
                        let o = ctl.peek(&ControlInput {
                            t: ts,
                            dt,
                            x: &xm,
                            trig: &Trig::of(&xm),
                            r: &rs,
                        });
                        mixer.mix(&o.u).u
                    };
                    rk4_stage_step(&plant, &x, t, mixed.u, &mut stage_u, &w, dt)
                }
            }),
            _ => held_step(sc, &plant, &mut act, &x, &trig, &mixed.u, &w),
        };
        x = match next {
            Some(y) => y,
            None => {
                outcome = Outcome::Diverged {
                    t,
                    step: k,
                    reason: RK45_COLLAPSED.into(),
                };
                break;
            }
        };
    }
    SimResult {
        outcome,
        metrics: acc.finish(k_end),
        design: [
            ChannelDesign::of(&pl.x_theta),
            ChannelDesign::of(&pl.y_design()),
        ],
        samples,
        steps: k_end.saturating_sub(1),
        checksum,
        estimated,
        estimation: sensing.finish(),
    }
}

#[cfg(all(test, target_arch = "x86_64"))]
mod tests {
    use super::*;
    use crate::noise::Pcg32;
    use crate::{Design, Preset, Schedule};

    /// A scenario off the paper's in many directions at once, from `rng`:
    /// presets and poles anywhere, Φ = 0 or not, dt, both integrators, the
    /// control per stage, the PID, noise, wind and gust, a model error, the
    /// yaw frame, drag-aware placement, the mixer's clamp, a tilted start.
    fn random_scenario(rng: &mut Pcg32) -> Scenario {
        let mut u = |a: f64, b: f64| a + (b - a) * rng.next_f64();
        let mut sc = Scenario::default();
        sc.duration = u(0.5, 6.0);
        sc.dt = [1e-3, 5e-4, 2e-3][(u(0.0, 3.0) as usize).min(2)];
        sc.record_every = 1 + u(0.0, 20.0) as u32;
        let pick = u(0.0, 1.0);
        let pl = &mut sc.controller.placement;
        pl.x_theta = if pick < 0.5 {
            Preset::ALL[(u(0.0, 5.0) as usize).min(4)].design()
        } else {
            Design::RealAndPair {
                real: u(-6.0, 1.0),
                re: u(-6.0, 1.0),
                im: u(0.01, 4.0),
            }
        };
        pl.yaw_frame = u(0.0, 1.0) < 0.3;
        pl.drag_aware = u(0.0, 1.0) < 0.3;
        if u(0.0, 1.0) < 0.3 {
            pl.schedule = Schedule::Hover;
        }
        sc.controller.gains.boundary_layer = if u(0.0, 1.0) < 0.2 { 0.0 } else { u(1e-3, 0.3) };
        if u(0.0, 1.0) < 0.2 {
            sc.controller.kind = ControllerKind::Pid;
        }
        if u(0.0, 1.0) < 0.2 {
            sc.control_update = ControlUpdate::Stage;
        }
        if u(0.0, 1.0) < 0.15 {
            sc.integrator = Method::Rk45;
        }
        if u(0.0, 1.0) < 0.3 {
            sc.noise.seed = u(0.0, 1e6) as u64;
            sc.noise.sigma_angle = u(0.0, 0.01);
            sc.noise.sigma_position = u(0.0, 0.01);
        }
        if u(0.0, 1.0) < 0.3 {
            sc.disturbance.wind_force = [u(-1.0, 1.0), u(-1.0, 1.0), 0.0];
        }
        if u(0.0, 1.0) < 0.3 {
            sc.mixer.saturate = true;
            sc.mixer.omega_sq_max = u(0.55, 2.0);
        }
        sc.controller.model.m *= u(0.8, 1.25);
        sc.initial[idx::PHI] = u(-0.6, 0.6);
        sc.initial[idx::DTHETA] = u(-3.0, 3.0);
        sc
    }

    /// Adds a sampled loop to some of the scenarios, from its own generator
    /// (so the cases [`random_scenario`] draws stay what they were).
    fn with_random_loop(mut sc: Scenario, rng: &mut Pcg32) -> Scenario {
        let mut u = |a: f64, b: f64| a + (b - a) * rng.next_f64();
        if sc.control_update == ControlUpdate::Held && u(0.0, 1.0) < 0.4 {
            sc.mixer.control_period = Some(sc.dt * (1.0 + u(0.0, 5.0).floor()));
            sc.mixer.delay = u(0.0, 3.0) * sc.dt;
            if sc.integrator == Method::Rk4 && u(0.0, 1.0) < 0.5 {
                sc.mixer.motor = Some(crate::actuation::MotorConfig {
                    slew: (u(0.0, 1.0) < 0.5).then(|| u(20.0, 500.0)),
                    omega_max: (u(0.0, 1.0) < 0.5).then(|| u(1.0, 3.0)),
                    ..crate::actuation::MotorConfig::lag(u(1e-3, 0.05))
                });
            }
        }
        sc
    }

    /// Runs `sc` with its controller and the loop it asks for, in the AVX2
    /// form or the baseline one.
    fn run_form(sc: &Scenario, avx: bool, opts: RunOptions) -> SimResult {
        fn with<C: Controller>(sc: &Scenario, ctl: &mut C, avx: bool, o: RunOptions) -> SimResult {
            match (Loop::new(sc), avx) {
                // SAFETY (all four `unsafe`): AVX2 was detected by the caller.
                (None, true) => unsafe { simulate_avx2(sc, ctl, o, Ideal, TrueState) },
                (None, false) => simulate_baseline(sc, ctl, o, Ideal, TrueState),
                (Some(l), true) => unsafe { simulate_avx2(sc, ctl, o, l, TrueState) },
                (Some(l), false) => simulate_baseline(sc, ctl, o, l, TrueState),
            }
        }
        let c = &sc.controller;
        match c.kind {
            ControllerKind::Sosmc => with(
                sc,
                &mut Sosmc::new(&c.model, c.gains, c.placement),
                avx,
                opts,
            ),
            ControllerKind::Pid => with(sc, &mut Pid::new(&c.model, c.pid), avx, opts),
            ControllerKind::SuperTwisting => with(
                sc,
                &mut SuperTwisting::new(&c.model, c.gains, c.placement, c.super_twisting),
                avx,
                opts,
            ),
        }
    }

    /// The AVX2 loop and the baseline loop give the same bits: every state at
    /// every step (the checksum), every sample and metric, the outcome. Over
    /// random scenarios, some of which diverge mid-run.
    #[test]
    fn avx2_and_baseline_loops_agree_bit_for_bit() {
        if !std::is_x86_feature_detected!("avx2") {
            eprintln!("no AVX2 on this CPU: only the baseline loop exists here");
            return;
        }
        let opts = RunOptions { checksum: true };
        let mut rng = Pcg32::new(22, 0);
        let mut loop_rng = Pcg32::new(23, 0);
        let mut diverged = 0;
        for case in 0..60 {
            let sc = with_random_loop(random_scenario(&mut rng), &mut loop_rng);
            sc.validate().expect("a valid scenario");
            let (a, b) = (run_form(&sc, true, opts), run_form(&sc, false, opts));
            diverged += usize::from(a.outcome.is_diverged());
            // Debug prints every f64 so that it reads back to the same bits (NaN too).
            assert_eq!(format!("{a:?}"), format!("{b:?}"), "case {case}: {sc:?}");
        }
        assert!(
            diverged > 0 && diverged < 60,
            "{diverged} of 60 diverged: widen the cases"
        );
    }

    /// The paper run's checksum is the one `scripts/test` compares with wasm32.
    #[test]
    fn the_paper_run_keeps_its_checksum() {
        let r = run_with(&Scenario::default(), RunOptions { checksum: true }).expect("valid");
        assert_eq!(r.checksum, Some(0x05b3_ecac_beca_dd85));
    }
}
