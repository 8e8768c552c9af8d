//! The rotor mixer ([`crate::mixer::Mixer::mix`], paper eq. 7) per lane:
//! ω² = M⁻¹u in closed form, the realisability flag, and the clamped rotors'
//! u for the lanes whose runs saturate.

use super::lanes::{F4, M4};
use crate::mixer::MixerConfig;

/// Each lane's rotor constants b, k, their reciprocals and its clamp.
#[derive(Clone, Copy, Debug, Default)]
pub struct Mixer4 {
    b: F4,
    k: F4,
    ib: F4,
    ik: F4,
    saturate: M4,
    omega_sq_max: F4,
}

/// What mixing one command gives, per lane ([`crate::mixer::Mixed`]).
#[derive(Clone, Copy, Debug, Default)]
pub struct Mixed4 {
    pub omega_sq: [F4; 4],
    pub realisable: M4,
    pub u: [F4; 4],
}

impl Mixer4 {
    /// Puts one run's rotors into lane `j` (1/b and 1/k: the scalar mixer's divisions).
    pub fn set_lane(&mut self, j: usize, cfg: &MixerConfig, b: f64, k: f64) {
        self.b.0[j] = b;
        self.k.0[j] = k;
        self.ib.0[j] = 1.0 / b;
        self.ik.0[j] = 1.0 / k;
        self.saturate.set(j, cfg.saturate);
        // A lane that does not saturate never reads its bound: +∞ keeps its
        // (discarded) clamp well defined whatever the file says.
        self.omega_sq_max.0[j] = if cfg.saturate {
            cfg.omega_sq_max
        } else {
            f64::INFINITY
        };
    }

    /// A = (u1/b − u4/k)/2, B = (u1/b + u4/k)/2; ω1² = (A + u2/b)/2,
    /// ω2² = (B − u3/b)/2, ω3² = (A − u2/b)/2, ω4² = (B + u3/b)/2; and, where
    /// a lane saturates, u = M·clamp(ω², 0, ω²max).
    #[inline(always)]
    pub fn mix(&self, u: &[F4; 4]) -> Mixed4 {
        let (ib, ik) = (self.ib, self.ik);
        let [u1, u2, u3, u4] = *u;
        let a = 0.5 * (u1 * ib - u4 * ik);
        let bb = 0.5 * (u1 * ib + u4 * ik);
        let w = [
            0.5 * (a + u2 * ib),
            0.5 * (bb - u3 * ib),
            0.5 * (a - u2 * ib),
            0.5 * (bb + u3 * ib),
        ];
        let zero = F4::splat(0.0);
        let realisable = w[0]
            .ge(zero)
            .and(w[1].ge(zero))
            .and(w[2].ge(zero))
            .and(w[3].ge(zero));
        let mut applied = *u;
        if self.saturate.any() {
            let c = w.map(|v| F4::from_fn(|j| v.0[j].clamp(0.0, self.omega_sq_max.0[j])));
            let (b, k) = (self.b, self.k);
            let real = [
                b * (c[0] + c[1] + c[2] + c[3]),
                b * (c[0] - c[2]),
                b * (c[3] - c[1]),
                k * (-c[0] + c[1] - c[2] + c[3]),
            ];
            for i in 0..4 {
                applied[i] = self.saturate.select(real[i], u[i]);
            }
        }
        Mixed4 {
            omega_sq: w,
            realisable,
            u: applied,
        }
    }
}
