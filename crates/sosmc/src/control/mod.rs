//! Controllers: a [`Controller`] maps what it measures (time, state, the
//! reference sample with its derivatives) to u1…u4, and may keep state of its
//! own (integrators, filters) between calls.
//!
//! The simulation runs any controller on the same plant, mixer, noise,
//! disturbances, integrator, divergence checks and metrics
//! ([`crate::sim::run_with_controller`]); [`crate::realised_poles_of`]
//! linearises any controller's closed loop, its own states included.

pub mod linear_step;
pub mod offset;
pub mod pid;
pub mod placement;
pub mod shape;
pub mod sliding;
pub mod sosmc;
pub mod super_twisting;

use crate::reference::RefSample;
use crate::state::{Inputs, State, Trig};

/// What a controller returns for one control step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ControlOutput {
    /// Commanded inputs u1…u4.
    pub u: Inputs,
    /// Sliding variables s1…s4 (zero for controllers that have none).
    pub s: [f64; 4],
    /// Sliding-surface coefficients c1…c8 in use at this step (zero for
    /// controllers that have none).
    pub c: [f64; 8],
}

/// What a controller sees at one evaluation.
#[derive(Clone, Copy, Debug)]
pub struct ControlInput<'a> {
    /// Time, s (t_k = k·dt at a step's start; t_k + dt/2 or t_k + dt at an RK4
    /// stage when the control is evaluated per stage).
    pub t: f64,
    /// The control step, s: what an internal integrator advances by per step.
    pub dt: f64,
    /// The measured state (with the scenario's measurement noise, if any).
    pub x: &'a State,
    /// sin/cos of the measured state's angles.
    pub trig: &'a Trig,
    /// The reference at `t`: position, velocity and acceleration of x, y, z, ψ.
    pub r: &'a RefSample,
}

/// A feedback law.
///
/// The simulation calls [`Controller::compute`] once per step, at the step's
/// start, and holds the output over the step (zero-order hold); with
/// `control_update: "stage"` it also calls [`Controller::peek`] at each RK4
/// stage. A controller with internal state advances it in `compute` only.
pub trait Controller {
    /// The output at a step's start; advances internal state by `inp.dt`.
    fn compute(&mut self, inp: &ControlInput) -> ControlOutput;

    /// The output at an intermediate point (an RK4 stage) without advancing
    /// internal state. The default suits laws without state.
    fn peek(&mut self, inp: &ControlInput) -> ControlOutput {
        self.compute(inp)
    }

    /// Back to the state before the first step (integrators at zero).
    fn reset(&mut self) {}

    /// The controller's own continuous states (e.g. integrals of errors), for
    /// linearising the closed loop with them; empty for laws without state.
    fn internal(&self) -> Vec<f64> {
        Vec::new()
    }

    /// Sets the states [`Controller::internal`] returns.
    fn set_internal(&mut self, _z: &[f64]) {}

    /// The time derivative of the internal states at `inp` (for an integrator
    /// of e, that is e). Same length as [`Controller::internal`].
    fn internal_rate(&self, _inp: &ControlInput) -> Vec<f64> {
        Vec::new()
    }
}

/// Convenience for laws and tests that only have (x, trig, r): time 0, dt 1 ms.
pub fn input<'a>(x: &'a State, trig: &'a Trig, r: &'a RefSample) -> ControlInput<'a> {
    ControlInput {
        t: 0.0,
        dt: 1e-3,
        x,
        trig,
        r,
    }
}

/// Commanded inputs of a [`ControlOutput`], for laws that only set u.
impl From<Inputs> for ControlOutput {
    fn from(u: Inputs) -> Self {
        Self {
            u,
            ..Default::default()
        }
    }
}
