//! The position sensor: fixes of the position and the yaw at their own rate,
//! each with Gaussian noise, delivered a fixed number of steps after they
//! were taken (motion capture's processing and radio, or a GNSS receiver's).

use super::config::PositionConfig;
use crate::noise::Pcg32;
use crate::state::{State, idx};
use std::collections::VecDeque;

/// A fix: the measured (x, y, z, ψ) and the step it was taken at.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fix {
    pub pose: [f64; 4],
    pub taken: u64,
}

#[derive(Clone, Debug)]
pub struct PositionSensor {
    cfg: PositionConfig,
    /// Steps between fixes.
    pub every: u64,
    /// Steps from taking a fix to its arrival.
    pub latency: u64,
    in_flight: VecDeque<Fix>,
    rng: Pcg32,
}

impl PositionSensor {
    pub fn new(cfg: &PositionConfig, every: u64, latency: u64, seed: u64) -> Self {
        Self {
            cfg: *cfg,
            every,
            latency,
            in_flight: VecDeque::with_capacity((latency / every + 2) as usize),
            rng: Pcg32::new(seed, 2),
        }
    }

    /// Takes a fix of the true state at step `k` when one is due, and returns
    /// the fix that arrives at `k`, if any.
    pub fn step(&mut self, k: u64, x: &State) -> Option<Fix> {
        if k.is_multiple_of(self.every) {
            let (sp, sy) = (self.cfg.sigma_position, self.cfg.sigma_yaw);
            let mut pose = [x[idx::X], x[idx::Y], x[idx::Z], x[idx::PSI]];
            for p in pose.iter_mut().take(3) {
                *p += sp * self.rng.next_gaussian();
            }
            pose[3] += sy * self.rng.next_gaussian();
            self.in_flight.push_back(Fix { pose, taken: k });
        }
        match self.in_flight.front() {
            Some(f) if f.taken + self.latency <= k => self.in_flight.pop_front(),
            _ => None,
        }
    }
}
