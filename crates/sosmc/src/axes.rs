//! The four tracked axes (x, y, z, ψ), in the reference's order: their names
//! and a number, or an optional number, per axis. Below `metrics`,
//! `oscillation` and `yardstick`, which all report per axis.
//!
//! Owns the three; imports nothing of the crate.

use serde::{Deserialize, Serialize};

/// Axis names in the order of [`Axes::to_array`].
pub const AXES: [&str; 4] = ["x", "y", "z", "psi"];

/// One number per tracked axis.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Axes {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub psi: f64,
}

impl Axes {
    pub fn from_array(a: [f64; 4]) -> Self {
        Self {
            x: a[0],
            y: a[1],
            z: a[2],
            psi: a[3],
        }
    }
    pub fn to_array(self) -> [f64; 4] {
        [self.x, self.y, self.z, self.psi]
    }
}

/// Optional number per axis (settling time may never come).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct AxesOpt {
    pub x: Option<f64>,
    pub y: Option<f64>,
    pub z: Option<f64>,
    pub psi: Option<f64>,
}

impl AxesOpt {
    pub fn to_array(self) -> [Option<f64>; 4] {
        [self.x, self.y, self.z, self.psi]
    }
}
