//! The loop between the law and the plant: the controller sampled at its own
//! period with its output held (zero-order hold), a computation delay, and the
//! rotors' own dynamics. Off by default: for the paper's ideal loop
//! [`Loop::new`] returns `None` and the simulation runs `Ideal`, which
//! compiles to exactly the loop it was before these options (same bits).
//!
//! Per step k of the simulation (t_k = k·dt), with N the period in steps and
//! D_s the delay in steps ([`timing`]):
//!
//! ```text
//! k mod N = 0:  y_k = law(x_k)          (else y_k = y_{k−1}: held)
//! demand:       ω²_d(k) = M⁻¹ · y_{j},  j the latest sample with j + D_s ≤ k
//! delivered:    ω²(t) from the rotors' lag ([`motor`]), or ω²_d itself without it
//! plant:        ẋ = f(x, M·ω²(t))        (RK4; ω²(t) as its mean over each half step)
//! ```
//!
//! The law's own clock is its period: a controller with internal states
//! (the PID's integrators) advances them by N·dt per sample.

pub mod motor;
pub mod timing;

pub use crate::loop_config::mixer::is_active;
pub use crate::loop_config::tau;
pub use crate::loop_config::tau::Tau;
pub use crate::scenario::loop_checks::validate;
pub use motor::{Lag, MotorConfig, Rotors, StepDecay};

use crate::control::ControlOutput;
use crate::integrate::rk4_stage_step;
use crate::mixer::{Mixed, Mixer, inputs_from_omega_sq};
use crate::params::Derived;
use crate::plant::Wrench;
use crate::scenario::Scenario;
use crate::state::{Inputs, State};
use timing::{DelayLine, Jitter, delay_steps, whole_steps};

/// What the simulation loop asks of the path from the law to the plant.
/// [`Ideal`] answers with constants, so its loop is today's.
pub(crate) trait Actuation {
    /// True when the law runs at step `k`.
    fn samples_at(&self, k: u64) -> bool;
    /// The law's sampling period, given the step.
    fn control_dt(&self, dt: f64) -> f64;
    /// The output held since the last sample.
    fn held(&self) -> ControlOutput;
    /// The rotors' demand and the u the plant gets at step `k`, given the
    /// law's output at that step (fresh when `sampled`, else held).
    fn actuate(&mut self, k: u64, sampled: bool, out: &ControlOutput, mixer: &Mixer) -> Mixed;
    /// One step of the plant when the input varies within it (rotor
    /// dynamics), the rotors moved to its end; `None`: the held-input step applies.
    fn step(&mut self, d: &Derived, x: &State, w: &Wrench, h: f64) -> Option<State>;
}

/// The paper's loop: the law at every step, no delay, instant rotors.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Ideal;

impl Actuation for Ideal {
    #[inline(always)]
    fn samples_at(&self, _k: u64) -> bool {
        true
    }
    #[inline(always)]
    fn control_dt(&self, dt: f64) -> f64 {
        dt
    }
    #[inline(always)]
    fn held(&self) -> ControlOutput {
        ControlOutput::default()
    }
    #[inline(always)]
    fn actuate(&mut self, _k: u64, _s: bool, out: &ControlOutput, mixer: &Mixer) -> Mixed {
        mixer.mix(&out.u)
    }
    #[inline(always)]
    fn step(&mut self, _d: &Derived, _x: &State, _w: &Wrench, _h: f64) -> Option<State> {
        None
    }
}

/// The sampled, delayed loop with optional rotor dynamics, over one run.
#[derive(Clone, Debug)]
pub struct Loop {
    /// Control period in steps (N ≥ 1).
    pub period: u64,
    /// Delay in steps (D_s ≥ 0).
    pub delay: u64,
    held: ControlOutput,
    line: DelayLine,
    rotors: Option<Rotors>,
    /// Each rotor's lag exponentials over one step (unused without motors).
    decay: [StepDecay; 4],
    saturate: Option<f64>,
    b: f64,
    k: f64,
    /// With jitter: the release times' draws and the step of the next sample.
    jitter: Option<Jitter>,
}

impl Loop {
    /// The loop of a validated scenario, or `None` for the ideal one.
    pub fn new(sc: &Scenario) -> Option<Self> {
        let m = &sc.mixer;
        if !is_active(m) {
            return None;
        }
        let period = m
            .control_period
            .and_then(|p| whole_steps(p, sc.dt))
            .unwrap_or(1);
        let delay = delay_steps(m.delay, sc.dt);
        Some(Self {
            period,
            delay,
            held: ControlOutput::default(),
            line: DelayLine::new(delay),
            rotors: m.motor.map(Rotors::new),
            decay: StepDecay::per_rotor(&m.motor.map_or(Tau::uniform(1.0), |mo| mo.tau), sc.dt),
            saturate: m.saturate.then_some(m.omega_sq_max),
            b: sc.plant.b,
            k: sc.plant.k,
            jitter: (m.jitter > 0.0).then(|| Jitter::new(m.jitter / sc.dt, period, m.jitter_seed)),
        })
    }
}

impl Loop {
    /// The u the actuators get at step `k`: when the law `sampled`, its
    /// output `u` goes on the delay line (and a jittered clock draws its next
    /// release); the line gives the latest output due. Shared by
    /// [`Actuation::actuate`] and the lockstep lanes.
    pub(crate) fn delayed(&mut self, k: u64, sampled: bool, u: Inputs) -> Inputs {
        if sampled {
            self.line.push(k, u);
            if let Some(j) = self.jitter.as_mut() {
                j.advance();
            }
        }
        self.line.at(k)
    }
}

impl Actuation for Loop {
    #[inline]
    fn samples_at(&self, k: u64) -> bool {
        match &self.jitter {
            None => k.is_multiple_of(self.period),
            Some(j) => k == j.next,
        }
    }
    #[inline]
    fn control_dt(&self, dt: f64) -> f64 {
        self.period as f64 * dt
    }
    fn held(&self) -> ControlOutput {
        self.held
    }
    fn actuate(&mut self, k: u64, sampled: bool, out: &ControlOutput, mixer: &Mixer) -> Mixed {
        if sampled {
            self.held = *out;
        }
        let mut mixed = mixer.mix(&self.delayed(k, sampled, out.u));
        if let Some(r) = self.rotors.as_mut() {
            let demand = match self.saturate {
                Some(max) => mixed.omega_sq.map(|v| v.clamp(0.0, max)),
                None => mixed.omega_sq,
            };
            mixed.u = inputs_from_omega_sq(self.b, self.k, &r.demand(&demand));
        }
        mixed
    }
    fn step(&mut self, d: &Derived, x: &State, w: &Wrench, h: f64) -> Option<State> {
        let r = self.rotors.as_mut()?;
        // The mean delivered u over each half of the step: RK4's k1 and k2
        // see the first half's, k3 and k4 the second's, so its weights
        // (1, 2, 2, 1)/6 integrate the thrust over the step exactly, however
        // fast the lag (sampled at the stages, a lag much faster than the step
        // would give k1 the old speed and a first-order error). The held
        // input's own ZOH error (first order in dt) is what is left.
        let [m1, m2] = r.half_step_means(h, &self.decay);
        let first = inputs_from_omega_sq(self.b, self.k, &m1);
        let second = inputs_from_omega_sq(self.b, self.k, &m2);
        let mut stage = 0;
        let mut u_at = |_: f64, _: &State| {
            stage += 1;
            if stage == 1 { first } else { second }
        };
        let y = rk4_stage_step(d, x, 0.0, first, &mut u_at, w, h);
        r.advance_step(h, &self.decay);
        Some(y)
    }
}
