//! A scenario turned into a hold under a constant force: the flight the
//! static offset (`crate::control::offset`) is measured on.

use super::Scenario;
use crate::reference::Waypoint;
use crate::state::{N_STATES, idx};

impl Scenario {
    /// This scenario turned into the hold the offset is measured on: the last
    /// waypoint held from t = 0 for `duration` s, the vehicle starting at rest
    /// on it (so the only thing that moves it is the force), and a constant
    /// world-frame force `force` (N) added to whatever wind it has.
    pub fn held_under(&self, force: [f64; 2], duration: f64) -> Scenario {
        let mut sc = self.clone();
        let last = self
            .reference
            .waypoints
            .last()
            .copied()
            .unwrap_or(Waypoint {
                t: 0.0,
                x: 0.0,
                y: 0.0,
                z: 0.0,
                psi: 0.0,
            });
        sc.reference.waypoints = vec![Waypoint { t: 0.0, ..last }];
        sc.reference.path = None;
        sc.duration = duration;
        let mut x0 = [0.0; N_STATES];
        x0[idx::X] = last.x;
        x0[idx::Y] = last.y;
        x0[idx::Z] = last.z;
        x0[idx::PSI] = last.psi;
        sc.initial = x0;
        sc.disturbance.wind_force[0] += force[0];
        sc.disturbance.wind_force[1] += force[1];
        sc
    }
}
