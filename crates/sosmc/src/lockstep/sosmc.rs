//! The SOSMC with the explicit reaching law ([`crate::control::sosmc`],
//! `Sosmc::law` with `Explicit`) on four runs at once, each with its own
//! model, gains and design.
//!
//! The law's expressions are the scalar ones on [`F4`] lanes, in the same
//! order (see that module for the equations, s1…s4 and u1…u4). Where the
//! scalar law branches on a run's settings (Φ = 0 or not, the yaw frame, the
//! thrust schedule and its guard), both sides are computed for the lanes and
//! each lane keeps the side its own run takes; the other side's result is
//! thrown away, never mixed in. The guards are the scalar functions'
//! operations on the lanes (`guard_cos`'s max and sign, `sat`'s clamp: [`F4::max`],
//! [`F4::clamp`], each lane's bits those of the scalar function), or, for the
//! sign function of Φ = 0, the scalar function applied per lane.

use super::lanes::{F4, M4, State4};
use super::trig::Trig4;
use crate::control::placement::SURFACE_C3;
use crate::control::sosmc::{COS_GUARD, Schedule, Sosmc, THRUST_GUARD, sat};
use crate::reference::RefSample;
use crate::state::idx;

/// The reference sample of each lane's run.
#[derive(Clone, Copy, Debug, Default)]
pub struct Ref4 {
    pub pos: [F4; 4],
    pub vel: [F4; 4],
    pub acc: [F4; 4],
}

impl Ref4 {
    #[inline(always)]
    pub fn set_lane(&mut self, j: usize, r: &RefSample) {
        for i in 0..4 {
            self.pos[i].0[j] = r.pos[i];
            self.vel[i].0[j] = r.vel[i];
            self.acc[i].0[j] = r.acc[i];
        }
    }
}

/// What the law returns, per lane ([`crate::control::ControlOutput`]).
#[derive(Clone, Copy, Debug, Default)]
pub struct Output4 {
    pub u: [F4; 4],
    pub s: [F4; 4],
    pub c: [F4; 8],
}

/// The reaching term R of each surface on the lanes, as the scalar
/// `control::sosmc::Reaching`: `term` is R of surface `i` (0…3 for s1…s4) at
/// `s`, `plus` is `base + R` for the fully actuated surfaces, summed as the
/// scalar law sums it.
pub trait Reach4 {
    fn term(&self, i: usize, s: F4) -> F4;
    #[inline(always)]
    fn plus(&self, base: F4, i: usize, s: F4) -> F4 {
        base + self.term(i, s)
    }
}

/// `sat(s, 0)` per lane, the sign function with sign(0) = 0: 1 where s > 0,
/// −1 where s < 0, else +0 (−0 and NaN included), the scalar function's two
/// comparisons as lane masks.
#[inline(always)]
pub(crate) fn sign4(s: F4) -> F4 {
    let zero = F4::splat(0.0);
    let neg = zero.gt(s).select(F4::splat(-1.0), zero);
    s.gt(zero).select(F4::splat(1.0), neg)
}

/// The explicit term ε·sat(s/Φ) + n·s, with the scalar `Explicit`'s sums.
struct Explicit4<'a>(&'a Sosmc4);

impl Reach4 for Explicit4<'_> {
    #[inline(always)]
    fn term(&self, i: usize, s: F4) -> F4 {
        let l = self.0;
        l.eps[i] * l.sat(s) + l.n[i] * s
    }
    /// (base + ε·sat(s/Φ)) + n·s, the explicit law's sum for u1 and u4.
    #[inline(always)]
    fn plus(&self, base: F4, i: usize, s: F4) -> F4 {
        let l = self.0;
        base + l.eps[i] * l.sat(s) + l.n[i] * s
    }
}

/// The implicit term ([`crate::control::sliding::implicit_reach`]) at each
/// lane's control period `h`: with grow = 1 + h·n and d = Φ·grow + h·ε,
/// R = (ε·v + n·s)/grow, v = clamp(s/d, −1, 1) where d > 0, else sign(s).
struct Implicit4<'a> {
    law: &'a Sosmc4,
    h: F4,
}

impl Reach4 for Implicit4<'_> {
    #[inline(always)]
    fn term(&self, i: usize, s: F4) -> F4 {
        let (l, h) = (self.law, self.h);
        let (eps, n) = (l.eps[i], l.n[i]);
        // 1 + h·n as the scalar sum (IEEE addition commutes: the same bits).
        let grow = h * n + 1.0;
        let d = l.bl * grow + h * eps;
        let v = d
            .gt(F4::splat(0.0))
            .select((s / d).clamp(-1.0, 1.0), sign4(s));
        (eps * v + n * s) / grow
    }
}

/// The SOSMC with the implicit reaching law on the lanes: what the scalar
/// loop flies for `sliding: "implicit"` (`Sosmc::compute`).
#[derive(Clone, Copy, Debug, Default)]
pub struct ImplicitSosmc4(pub Sosmc4);

impl ImplicitSosmc4 {
    /// Every lane's output at the step's start, its term at the lane's
    /// control period `dt`.
    #[inline(always)]
    pub fn compute(&self, x: &State4, t: &Trig4, r: &Ref4, dt: F4) -> Output4 {
        let law = &self.0;
        law.law(x, t, r, &Implicit4 { law, h: dt })
    }
}

/// Each lane's law: its model's coefficients, gains and design.
#[derive(Clone, Copy, Debug, Default)]
pub struct Sosmc4 {
    g: F4,
    m: F4,
    jz: F4,
    a1: F4,
    a2: F4,
    a3: F4,
    a4: F4,
    a5: F4,
    a6: F4,
    a7: F4,
    a8: F4,
    a9: F4,
    a10: F4,
    a11: F4,
    inv_m: F4,
    jx_l: F4,
    jy_l: F4,
    cz: F4,
    cpsi: F4,
    eps: [F4; 4],
    n: [F4; 4],
    /// Φ > 0 (else sat is the sign function), and 1/Φ.
    layer: M4,
    inv_bl: F4,
    /// Φ itself, for the implicit term.
    bl: F4,
    /// The guarded schedule's floor 0.1·m·g and the hover thrust m·g, made
    /// by the scalar law's operations once per run instead of every step.
    floor: F4,
    mg: F4,
    yaw: M4,
    hover: M4,
    unit_x: [F4; 4],
    unit_y: [F4; 4],
}

/// [`crate::control::sosmc::guard_cos`] per lane, in its operations: m = max(|c|, guard), then m
/// where c ≥ 0 and −m elsewhere (NaN: −guard). Lane ops rather than the
/// scalar function on each lane, so that on wasm `simd128` the max is one
/// vector choice ([`F4::max`]) and not a libm call per lane.
#[inline(always)]
fn guard_cos4(c: F4) -> F4 {
    let m = c.abs().max(F4::splat(COS_GUARD));
    c.ge(F4::splat(0.0)).select(m, -m)
}

impl Sosmc4 {
    /// Puts one run's law into lane `j`.
    pub fn set_lane(&mut self, j: usize, law: &Sosmc) {
        let d = &law.model;
        let g = &law.gains;
        let put = |v: &mut F4, x: f64| v.0[j] = x;
        put(&mut self.g, d.p.g);
        put(&mut self.m, d.p.m);
        put(&mut self.jz, d.p.jz);
        put(&mut self.a1, d.a1);
        put(&mut self.a2, d.a2);
        put(&mut self.a3, d.a3);
        put(&mut self.a4, d.a4);
        put(&mut self.a5, d.a5);
        put(&mut self.a6, d.a6);
        put(&mut self.a7, d.a7);
        put(&mut self.a8, d.a8);
        put(&mut self.a9, d.a9);
        put(&mut self.a10, d.a10);
        put(&mut self.a11, d.a11);
        put(&mut self.inv_m, d.inv_m);
        put(&mut self.jx_l, d.jx_l);
        put(&mut self.jy_l, d.jy_l);
        put(&mut self.cz, g.cz);
        put(&mut self.cpsi, g.cpsi);
        for i in 0..4 {
            put(&mut self.eps[i], g.eps[i]);
            put(&mut self.n[i], g.n[i]);
            put(&mut self.unit_x[i], law.unit_x[i]);
            put(&mut self.unit_y[i], law.unit_y[i]);
        }
        self.layer.set(j, g.boundary_layer > 0.0);
        put(&mut self.inv_bl, law.inv_bl);
        put(&mut self.bl, g.boundary_layer);
        put(&mut self.floor, THRUST_GUARD * d.p.m * d.p.g);
        put(&mut self.mg, d.p.m * d.p.g);
        self.yaw.set(j, law.placement.yaw_frame);
        self.hover.set(j, law.placement.schedule == Schedule::Hover);
    }

    /// sat(s/Φ) per lane as the scalar law's: clamp(s·(1/Φ), −1, 1) for Φ > 0,
    /// sign(s) (0 at 0) for Φ = 0. Both are branch-free per lane; the sign is
    /// made only when some lane has Φ = 0.
    #[inline(always)]
    fn sat(&self, s: F4) -> F4 {
        let layer = (s * self.inv_bl).clamp(-1.0, 1.0);
        if self.layer.all() {
            return layer;
        }
        self.layer.select(layer, s.map(|v| sat(v, 0.0)))
    }

    /// 1/gx and 1/gy per lane, as `Sosmc::inv_gains`.
    #[inline(always)]
    fn inv_gains(&self, n: F4, rcc: F4, u1: F4, t: &Trig4) -> (F4, F4) {
        let gphi = guard_cos4(t.cphi);
        let gpsi = guard_cos4(t.cpsi);
        let fx = self.yaw.select(gphi, gphi * gpsi);
        let fy = self.yaw.select(F4::splat(1.0), gpsi);
        let fast = (!self.hover).and(u1.ge(self.floor));
        let igx = 1.0 / (n * (fx * rcc));
        let igy = -1.0 / (n * (fy * rcc));
        if fast.all() {
            return (igx, igy);
        }
        let u1s = self.hover.select(self.mg, self.floor);
        let sx = 1.0 / (u1s * fx * self.inv_m);
        let sy = 1.0 / (-u1s * fy * self.inv_m);
        (fast.select(igx, sx), fast.select(igy, sy))
    }

    /// The explicit law at the step's start, per lane: `x` the measured
    /// states, `t` their sin/cos, `r` the references.
    #[inline(always)]
    pub fn compute(&self, x: &State4, t: &Trig4, r: &Ref4) -> Output4 {
        self.law(x, t, r, &Explicit4(self))
    }

    /// The law on the SOSMC's surfaces with the reaching term `reach`, per
    /// lane (`Sosmc::law`): the explicit one, or the super-twisting's.
    #[inline(always)]
    pub fn law<R: Reach4>(&self, x: &State4, t: &Trig4, r: &Ref4, reach: &R) -> Output4 {
        let (dphi, dtheta, dpsi) = (x[idx::DPHI], x[idx::DTHETA], x[idx::DPSI]);

        let ez = r.pos[2] - x[idx::Z];
        let dez = r.vel[2] - x[idx::DZ];
        let s1 = self.cz * ez + dez;
        let rcc = 1.0 / (t.cphi * t.ctheta).max(F4::splat(COS_GUARD));
        let n1 = reach.plus(
            self.g + r.acc[2] + self.cz * dez - self.a11 * x[idx::DZ],
            0,
            s1,
        );
        let u1 = n1 * (self.m * rcc);

        let epsi = r.pos[3] - x[idx::PSI];
        let depsi = r.vel[3] - dpsi;
        let s2 = self.cpsi * epsi + depsi;
        let u4 = self.jz
            * reach.plus(
                r.acc[3] + self.cpsi * depsi - self.a7 * dphi * dtheta - self.a8 * dpsi,
                1,
                s2,
            );

        let (igx, igy) = self.inv_gains(n1, rcc, u1, t);
        let [k1, k0, _, c4] = self.unit_x;
        let [k5, k4, _, c8] = self.unit_y;
        let (c3, c7) = (SURFACE_C3, SURFACE_C3);
        let c = [
            k1 * igx,
            k0 * igx,
            F4::splat(c3),
            c4,
            k5 * igy,
            k4 * igy,
            F4::splat(c7),
            c8,
        ];
        // ẍ, ÿ of the model with the unguarded u1 (`plant::horizontal_accel`).
        let u1m = u1 * self.inv_m;
        let xdd = self.a9 * x[idx::DX] + u1m * (t.cphi * t.stheta * t.cpsi + t.sphi * t.spsi);
        let ydd = self.a10 * x[idx::DY] + u1m * (t.cphi * t.stheta * t.spsi - t.sphi * t.cpsi);
        let mut ex = r.pos[0] - x[idx::X];
        let mut dex = r.vel[0] - x[idx::DX];
        let mut eax = r.acc[0] - xdd;
        let mut ey = r.pos[1] - x[idx::Y];
        let mut dey = r.vel[1] - x[idx::DY];
        let mut eay = r.acc[1] - ydd;
        let (mut dex_rate, mut dey_rate) = (dex, dey);
        if self.yaw.any() {
            // The yaw frame's errors and rates (`yaw_frame_rates`), kept in the
            // lanes whose runs ask for it.
            let rot = |a: F4, b: F4| (t.cpsi * a + t.spsi * b, -t.spsi * a + t.cpsi * b);
            let (rex, rey) = rot(ex, ey);
            let (rdex, rdey) = rot(dex, dey);
            let (reax, reay) = rot(eax, eay);
            let y = self.yaw;
            let rates = [
                rdex + dpsi * rey,
                rdey - dpsi * rex,
                reax + dpsi * rdey,
                reay - dpsi * rdex,
            ];
            (ex, ey) = (y.select(rex, ex), y.select(rey, ey));
            (dex, dey) = (y.select(rdex, dex), y.select(rdey, dey));
            dex_rate = y.select(rates[0], dex_rate);
            dey_rate = y.select(rates[1], dey_rate);
            eax = y.select(rates[2], eax);
            eay = y.select(rates[3], eay);
        }
        let s3 = igx * (k1 * dex + k0 * ex) - (c3 * dtheta + c4 * x[idx::THETA]);
        let rest3 = igx * (k1 * eax + k0 * dex_rate) / c3
            - (c4 * dtheta / c3 + self.a4 * dphi * dpsi + self.a5 * dphi + self.a6 * dtheta);
        let u3 = self.jy_l * (rest3 + reach.term(2, s3) / c3);
        let s4 = igy * (k5 * dey + k4 * ey) - (c7 * dphi + c8 * x[idx::PHI]);
        let rest4 = igy * (k5 * eay + k4 * dey_rate) / c7
            - (c8 * dphi / c7 + self.a1 * dtheta * dpsi + self.a2 * dtheta + self.a3 * dphi);
        let u2 = self.jx_l * (rest4 + reach.term(3, s4) / c7);

        Output4 {
            u: [u1, u2, u3, u4],
            s: [s1, s2, s3, s4],
            c,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// The lanes' guard is the scalar `guard_cos` bit for bit, NaN and ±0 included.
    #[test]
    fn guard_cos4_is_the_scalar_guard() {
        let vals = [
            f64::NAN,
            0.0,
            -0.0,
            COS_GUARD,
            -COS_GUARD,
            f64::from_bits(COS_GUARD.to_bits() - 1),
            -f64::from_bits(COS_GUARD.to_bits() + 1),
            0.05,
            -0.05,
            1.0,
            -1.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        for i in 0..vals.len() {
            let c = F4::from_fn(|j| vals[(i + j) % vals.len()]);
            let got = guard_cos4(c);
            for j in 0..crate::lockstep::LANES {
                let want = crate::control::sosmc::guard_cos(c.0[j]);
                assert_eq!(got.0[j].to_bits(), want.to_bits(), "guard_cos({})", c.0[j]);
            }
        }
    }
}
