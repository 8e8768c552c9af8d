//! sin/cos of each lane's angles, kept exactly as the scalar loop keeps them.
//!
//! The scalar loop never calls sin/cos on most steps: it rotates the last
//! values on by the small increment δ,
//!
//! ```text
//! sin(a+δ) = sin a·cos δ + cos a·sin δ,   cos(a+δ) = cos a·cos δ − sin a·sin δ
//! ```
//!
//! with sin δ, cos δ from a two-term series when every |δ| ≤ 1e-4
//! ([`crate::state::TINY_ANGLE`]), a three-term one up to 2e-3
//! ([`crate::state::SMALL_ANGLE`]), and a fresh `libm::sincos` beyond, or
//! every 16th step ([`crate::sim`]'s refresh). Which of the three a lane takes
//! is its own scalar run's choice: the rotation is pure arithmetic, computed
//! for all lanes at once (the three-term form only when some lane needs it)
//! and chosen per lane; a lane that needs fresh values gets the scalar
//! [`Trig::of_angles`] call itself, so its bits are libm's.

use super::lanes::{F4, LANES, M4};
use crate::state::{SMALL_ANGLE, TINY_ANGLE, Trig, sincos_small, sincos_tiny};

/// sin/cos of φ, θ, ψ, one run per lane.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Trig4 {
    pub sphi: F4,
    pub cphi: F4,
    pub stheta: F4,
    pub ctheta: F4,
    pub spsi: F4,
    pub cpsi: F4,
}

impl Trig4 {
    /// Lane `j` as the scalar loop's [`Trig`].
    #[inline(always)]
    pub fn lane(&self, j: usize) -> Trig {
        Trig {
            sphi: self.sphi.0[j],
            cphi: self.cphi.0[j],
            stheta: self.stheta.0[j],
            ctheta: self.ctheta.0[j],
            spsi: self.spsi.0[j],
            cpsi: self.cpsi.0[j],
        }
    }

    /// Writes a scalar [`Trig`] into lane `j`.
    #[inline(always)]
    pub fn set_lane(&mut self, j: usize, t: &Trig) {
        self.sphi.0[j] = t.sphi;
        self.cphi.0[j] = t.cphi;
        self.stheta.0[j] = t.stheta;
        self.ctheta.0[j] = t.ctheta;
        self.spsi.0[j] = t.spsi;
        self.cpsi.0[j] = t.cpsi;
    }

    /// Every lane rotated by `inc` with sin δ, cos δ from `series`:
    /// (s0·cos δ + c0·sin δ, c0·cos δ − s0·sin δ), the scalar rotation's operations.
    #[inline(always)]
    fn rotated(&self, inc: &[F4; 3], series: impl Fn(f64) -> (f64, f64)) -> Self {
        let sc = |d: F4| {
            let v: [(f64, f64); LANES] = d.0.map(&series);
            (F4::from_fn(|j| v[j].0), F4::from_fn(|j| v[j].1))
        };
        let rot = |s0: F4, c0: F4, (sd, cd): (F4, F4)| (s0 * cd + c0 * sd, c0 * cd - s0 * sd);
        let (sphi, cphi) = rot(self.sphi, self.cphi, sc(inc[0]));
        let (stheta, ctheta) = rot(self.stheta, self.ctheta, sc(inc[1]));
        let (spsi, cpsi) = rot(self.spsi, self.cpsi, sc(inc[2]));
        Self {
            sphi,
            cphi,
            stheta,
            ctheta,
            spsi,
            cpsi,
        }
    }

    /// Per lane, [`Trig::shifted_from`]: these values rotated by the
    /// increments `inc` (φ, θ, ψ), or fresh sin/cos of `angles()` where an
    /// increment is not small. Lanes set in `skip` (their result is replaced
    /// by the caller, or they are idle) never take the fresh call.
    #[inline(always)]
    pub fn shifted_from(&self, inc: &[F4; 3], skip: M4, angles: impl FnOnce() -> [F4; 3]) -> Self {
        let [dp, dt, ds] = *inc;
        let small = F4::splat(SMALL_ANGLE);
        let tiny = F4::splat(TINY_ANGLE);
        let big = dp
            .abs()
            .gt(small)
            .or(dt.abs().gt(small))
            .or(ds.abs().gt(small));
        let is_tiny = dp
            .abs()
            .le(tiny)
            .and(dt.abs().le(tiny))
            .and(ds.abs().le(tiny));
        let mut out = self.rotated(inc, sincos_tiny);
        if !is_tiny.all() {
            let s = self.rotated(inc, sincos_small);
            let m = is_tiny;
            out = Self {
                sphi: m.select(out.sphi, s.sphi),
                cphi: m.select(out.cphi, s.cphi),
                stheta: m.select(out.stheta, s.stheta),
                ctheta: m.select(out.ctheta, s.ctheta),
                spsi: m.select(out.spsi, s.spsi),
                cpsi: m.select(out.cpsi, s.cpsi),
            };
        }
        let fresh = big.and(!skip);
        if fresh.any() {
            let a = angles();
            for j in (0..LANES).filter(|&j| fresh.get(j)) {
                out.set_lane(j, &fresh_trig(&[a[0].0[j], a[1].0[j], a[2].0[j]]));
            }
        }
        out
    }
}

/// A lane's fresh sin/cos, out of the hot loop's way as in the scalar loop.
#[cold]
#[inline(never)]
pub fn fresh_trig(a: &[f64; 3]) -> Trig {
    Trig::of_angles(a)
}
