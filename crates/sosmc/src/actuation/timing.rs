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
//! - **Jitter.** With `mixer.jitter` J > 0 the sample j ≥ 1 runs at step
//!   k_j = j·N + min(⌊δ_j/dt + ½⌋, N − 1), δ_j uniform in [0, J) (J < T): a
//!   task released late by up to J, never early, never past the next
//!   period, on the step grid (a jitter below dt/2 rounds to none: take a
//!   finer dt to resolve it). The first sample is at k = 0. The law is still
//!   told the nominal period, as a fixed-rate firmware assumes.

use crate::state::Inputs;
use std::collections::VecDeque;

pub use crate::loop_config::grid::{GRID_TOL, delay_steps, whole_steps};

/// The release times of a jittered law (module doc).
#[derive(Clone, Debug)]
pub struct Jitter {
    /// J/dt, the largest lateness in steps (not rounded).
    max_steps: f64,
    period: u64,
    /// Index of the next sample, and its step.
    j: u64,
    pub next: u64,
    rng: crate::noise::Pcg32,
}

impl Jitter {
    pub fn new(max_steps: f64, period: u64, seed: u64) -> Self {
        Self {
            max_steps,
            period,
            j: 0,
            next: 0,
            rng: crate::noise::Pcg32::new(seed, 3),
        }
    }

    /// The sample at `next` ran: draw the one after it.
    pub fn advance(&mut self) {
        self.j += 1;
        // next_f64 is in (0, 1]; 1 − it is in [0, 1), so δ < J.
        let delta = (1.0 - self.rng.next_f64()) * self.max_steps;
        let late = (libm::floor(delta + 0.5) as u64).min(self.period - 1);
        self.next = self.j * self.period + late;
    }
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
