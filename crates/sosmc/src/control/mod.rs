//! Controllers: a [`Controller`] maps (measured state, reference) to u1…u4.

pub mod placement;
pub mod sosmc;

use crate::reference::RefSample;
use crate::state::{Inputs, State, Trig};

/// What a controller returns for one control step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ControlOutput {
    /// Commanded inputs u1…u4.
    pub u: Inputs,
    /// Sliding variables s1…s4 (zero for controllers that have none).
    pub s: [f64; 4],
    /// Sliding-surface coefficients c1…c8 in use at this step.
    pub c: [f64; 8],
}

/// A feedback law. `trig` holds sin/cos of the measured state's angles.
///
/// The simulation calls it once per step, at the step's start, and holds the
/// output over the step (zero-order hold).
pub trait Controller {
    fn compute(&mut self, x: &State, trig: &Trig, r: &RefSample) -> ControlOutput;
}
