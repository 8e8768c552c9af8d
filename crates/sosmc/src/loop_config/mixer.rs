//! The scenario's `mixer` section: rotor limits and the loop between the law
//! and the rotors. Its own module so that the mixer, the loop
//! (`crate::actuation`) and the scenario name it without naming each other.

use super::motor::MotorConfig;
use serde::{Deserialize, Serialize};

/// Rotor limits, and the loop between the law and the rotors. With
/// `saturate` the commanded ω² is clamped to [0, ω²max] and the realised u
/// (from the clamped ω²) is what the plant receives.
///
/// The loop's fields (`crate::actuation`) are absent from a file, and not
/// written, when ideal (the paper's loop: the law at every step, no delay,
/// instant rotors).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MixerConfig {
    pub saturate: bool,
    /// Upper bound on ω² (rad²/s²) when saturating.
    pub omega_sq_max: f64,
    /// The law's sampling period, s: a whole number of steps (none: every step).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub control_period: Option<f64>,
    /// Computation delay from a sample to its output taking effect, s (≥ 0;
    /// rounded up to whole steps).
    #[serde(skip_serializing_if = "is_zero")]
    pub delay: f64,
    /// The rotors' speed lag and limits (none: instant rotors).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub motor: Option<MotorConfig>,
    /// Release jitter of the law's samples, s (≥ 0, shorter than
    /// `control_period`): sample j runs at the step nearest to j·T + δ_j,
    /// δ_j uniform in [0, jitter) ([`crate::actuation::timing`]).
    #[serde(skip_serializing_if = "is_zero")]
    pub jitter: f64,
    /// Seed of the jitter's draws.
    #[serde(skip_serializing_if = "is_zero_u64")]
    pub jitter_seed: u64,
}

fn is_zero_u64(v: &u64) -> bool {
    *v == 0
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

impl Default for MixerConfig {
    fn default() -> Self {
        Self {
            saturate: false,
            omega_sq_max: 10.0,
            control_period: None,
            delay: 0.0,
            motor: None,
            jitter: 0.0,
            jitter_seed: 0,
        }
    }
}

/// True when the scenario asks for anything beyond the ideal loop.
pub fn is_active(m: &MixerConfig) -> bool {
    m.control_period.is_some() || m.delay != 0.0 || m.motor.is_some() || m.jitter != 0.0
}
