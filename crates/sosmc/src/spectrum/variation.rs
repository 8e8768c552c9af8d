//! The chattering index: the total variation of an input per second,
//!
//! ```text
//! I_i = Σ_k |u_i(k) − u_i(k−1)| / T,    T = (number of control intervals)·h
//! ```
//!
//! over the recorded controls u(0) … u(K−1) held over intervals of length h
//! (the recording interval). It is [`crate::metrics::Metrics::chattering`]
//! (u2, u3: Σ|Δu| over the run) divided by the run's length when every step is
//! recorded, and gives all four inputs. A law that flips ±a every step has
//! I = 2a/h; a smooth u of period P and amplitude a has I = 4a/P.

use crate::sim::Sample;
use crate::state::Inputs;
use serde::{Deserialize, Serialize};

/// Total variation per second of u1 … u4, commanded and applied (units of u per s).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ChatterIndex {
    pub commanded: [f64; 4],
    pub applied: [f64; 4],
}

/// The index over `controls` (samples whose u was held for `h` seconds each).
pub fn chatter_index(controls: &[Sample], h: f64) -> ChatterIndex {
    let tv = |get: fn(&Sample) -> Inputs| {
        let mut v = [0.0; 4];
        for w in controls.windows(2) {
            let (a, b) = (get(&w[0]), get(&w[1]));
            for i in 0..4 {
                v[i] += (b[i] - a[i]).abs();
            }
        }
        let span = controls.len() as f64 * h;
        if span > 0.0 { v.map(|x| x / span) } else { v }
    };
    ChatterIndex {
        commanded: tv(|s| s.u),
        applied: tv(|s| s.u_applied),
    }
}
