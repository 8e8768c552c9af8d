//! The loop's timing on the step grid t_k = k·dt: the law's sampling period
//! and the computation delay, both in whole steps, and the line of outputs
//! computed but not yet applied.
//!
//! - **Sampling.** The control period T must be a whole number N of steps
//!   (|T/dt − N| ≤ 1e-9·N). The law runs at k = 0, N, 2N, …; its output is
//!   held in between (zero-order hold).
//! - **Delay.** The output of the sample at step k takes effect at step
//!   k + D_s, D_s = ⌈D/dt⌉ (D/dt within 1e-9 of a whole number counts as
//!   it, so 2 ms at dt = 1 ms is two steps): a delay that is not a whole
//!   number of steps acts late by less than one step. Until the first output
//!   arrives the plant gets that first output, as if the vehicle had rested
//!   at its initial state under the same law before t = 0.

use crate::state::Inputs;
use std::collections::VecDeque;

/// Relative tolerance when a time is read as a whole number of steps.
pub const GRID_TOL: f64 = 1e-9;

/// Steps in `t` seconds, if `t` is a whole number (≥ 1) of steps of `dt`.
pub fn whole_steps(t: f64, dt: f64) -> Option<u64> {
    let r = t / dt;
    let n = libm::round(r);
    (n >= 1.0 && (r - n).abs() <= GRID_TOL * n).then_some(n as u64)
}

/// The delay in steps, rounded up (module doc).
pub fn delay_steps(delay: f64, dt: f64) -> u64 {
    let r = delay / dt;
    libm::ceil(r - GRID_TOL * r.max(1.0)).max(0.0) as u64
}

/// Outputs on their way to the actuators: each sample's u with the step at
/// which it takes effect.
#[derive(Clone, Debug, Default)]
pub struct DelayLine {
    delay: u64,
    line: VecDeque<(u64, Inputs)>,
    applied: Option<Inputs>,
}

impl DelayLine {
    pub fn new(delay_steps: u64) -> Self {
        Self {
            delay: delay_steps,
            ..Default::default()
        }
    }

    /// Puts the output of the sample at step `k` on the line.
    pub fn push(&mut self, k: u64, u: Inputs) {
        self.line.push_back((k + self.delay, u));
    }

    /// The u the actuators get at step `k` (steps asked for in increasing
    /// order, after the step's sample, if any, was pushed).
    pub fn at(&mut self, k: u64) -> Inputs {
        while let Some(&(due, u)) = self.line.front() {
            if due > k {
                break;
            }
            self.applied = Some(u);
            self.line.pop_front();
        }
        match (self.applied, self.line.front()) {
            (Some(u), _) => u,
            // Before the first output arrives: that first output (module doc).
            (None, Some(&(_, u))) => u,
            (None, None) => [0.0; 4],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn periods_and_delays_in_steps() {
        assert_eq!(whole_steps(1.0 / 250.0, 1e-3), Some(4));
        assert_eq!(whole_steps(1e-3, 1e-3), Some(1));
        assert_eq!(whole_steps(1.0 / 300.0, 1e-3), None);
        assert_eq!(whole_steps(4e-4, 1e-3), None);
        assert_eq!(delay_steps(0.0, 1e-3), 0);
        assert_eq!(delay_steps(0.002, 1e-3), 2);
        assert_eq!(delay_steps(0.0021, 1e-3), 3);
        assert_eq!(delay_steps(0.0005, 1e-3), 1);
    }

    #[test]
    fn the_line_delays_by_whole_steps_and_starts_with_the_first_output() {
        let mut l = DelayLine::new(3);
        let mut got = Vec::new();
        for k in 0..12u64 {
            if k % 2 == 0 {
                l.push(k, [k as f64; 4]);
            }
            got.push(l.at(k)[0]);
        }
        // Sample k (even) is applied from k + 3 on; the first output before that.
        let want = [0.0, 0.0, 0.0, 0.0, 0.0, 2.0, 2.0, 4.0, 4.0, 6.0, 6.0, 8.0];
        assert_eq!(got, want);
    }
}
