//! The scenario's `mixer.motor` section: the rotors' lag and limits as a file
//! gives them. Their dynamics (the closed-form lag, `Lag`) are
//! `crate::actuation::motor`'s.

use super::tau::Tau;
use serde::{Deserialize, Serialize};

/// The rotors' dynamics and limits (`mixer.motor` in a scenario; absent for
/// the paper's instant rotors).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotorConfig {
    /// Time constants τ of the rotor-speed lag, s (> 0): one for all rotors
    /// or one per rotor.
    pub tau: Tau,
    /// Lowest rotor speed, rad/s (≥ 0; a demand below it, ω² < 0 included, gets it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub omega_min: Option<f64>,
    /// Highest rotor speed, rad/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub omega_max: Option<f64>,
    /// Largest |ω̇|, rad/s² (> 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub slew: Option<f64>,
}

impl MotorConfig {
    /// A lag of τ seconds without limits.
    pub fn lag(tau: f64) -> Self {
        Self {
            tau: Tau::uniform(tau),
            omega_min: None,
            omega_max: None,
            slew: None,
        }
    }

    /// The speed a demand of ω²_d asks for, within the limits (NaN for a NaN
    /// demand, so that a law's NaN reaches the state and stops the run as
    /// diverged instead of reading as a stopped rotor).
    #[inline]
    pub fn target(&self, omega_sq: f64) -> f64 {
        if omega_sq.is_nan() {
            return f64::NAN;
        }
        let w = libm::sqrt(omega_sq.max(0.0)).max(self.omega_min.unwrap_or(0.0));
        match self.omega_max {
            Some(m) => w.min(m),
            None => w,
        }
    }
}
