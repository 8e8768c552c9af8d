//! External disturbances: a constant wind and a gust (force in the world
//! frame, torque about the body axes), added to eq. 6 as F/m and τ/J.

use crate::plant::Wrench;
use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Gust {
    /// Start time, s.
    pub start: f64,
    /// Duration, s.
    pub duration: f64,
    /// Force during the gust, N (world frame).
    pub force: [f64; 3],
    /// Torque during the gust, N·m.
    pub torque: [f64; 3],
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DisturbanceConfig {
    /// Constant wind force, N (world frame).
    pub wind_force: [f64; 3],
    /// Constant torque, N·m.
    pub wind_torque: [f64; 3],
    pub gust: Option<Gust>,
}

impl DisturbanceConfig {
    pub fn is_zero(&self) -> bool {
        self.wind_force == [0.0; 3] && self.wind_torque == [0.0; 3] && self.gust.is_none()
    }

    /// The wrench at time t: wind plus the gust while start ≤ t < start + duration.
    pub fn at(&self, t: f64) -> Wrench {
        let mut w = Wrench {
            force: self.wind_force,
            torque: self.wind_torque,
        };
        if let Some(g) = &self.gust
            && t >= g.start
            && t < g.start + g.duration
        {
            for i in 0..3 {
                w.force[i] += g.force[i];
                w.torque[i] += g.torque[i];
            }
        }
        w
    }
}
