//! The second-order sliding-mode law (the consistent reading of the paper's
//! eqs. 8–17, as `/work/shared/spec` and the core's `control/sosmc.rs` state it),
//! with the exponential reaching law ṡ = −ε·sat(s/Φ) − n·s on each surface:
//!
//! ```text
//! s1 = cz·e_z + ė_z
//! u1 = m (g + z̈_d + cz·ė_z − a11·ż + ε1·sat(s1/Φ) + n1·s1) / max(cφ cθ, 0.1)
//! s2 = cψ·e_ψ + ė_ψ
//! u4 = Jz (ψ̈_d + cψ·ė_ψ − a7·φ̇θ̇ − a8·ψ̇ + ε2·sat(s2/Φ) + n2·s2)
//! s3 = c1·ė_x + c2·e_x − c3·θ̇ − c4·θ
//! u3 = (Jy/l) [ (c1(ẍ_d − ẍ) + c2·ė_x − c4·θ̇ + ε3·sat(s3/Φ) + n3·s3)/c3 − a4·φ̇ψ̇ − a5·φ̇ − a6·θ̇ ]
//! s4 = c5·ė_y + c6·e_y − c7·φ̇ − c8·φ
//! u2 = (Jx/l) [ (c5(ÿ_d − ÿ) + c6·ė_y − c8·φ̇ + ε4·sat(s4/Φ) + n4·s4)/c7 − a1·θ̇ψ̇ − a2·θ̇ − a3·φ̇ ]
//! ```
//!
//! The placement arrives as numbers: each channel's monic cubic λ³ + p2 λ² + p1 λ + p0
//! (the lab turns poles into these; `sosmc export` writes them). On the surface the
//! channel's polynomial is λ³ + (c4/c3) λ² + (g·c1/c3) λ + g·c2/c3, so with c3 = 1:
//! c4 = p2, c1 = p1/g, c2 = p0/g, with g = gx = u1s·cφ·cψ/m for x–θ and
//! gy = −u1s·cψ/m for y–φ (drag-aware: c4 = p2 + a9, c1 = (p1 + a9 p2 + a9²)/gx).
//! u1s, the scheduled thrust, is u1 guarded from below at 0.1·m·g, or m·g (the
//! hover schedule); |cos| terms are guarded from below at 0.1.
//!
//! Every expression is grouped as the core groups it, so the f64 build gives the
//! core's bits (the test `tests/core_equivalence.rs` holds them to that).

use crate::model::{Derived, Trig, horizontal_accel, idx};
use crate::real::Real;

/// Lower guard on |cos| terms and on the scheduled thrust (as a fraction of m·g).
pub const COS_GUARD: f64 = 0.1;
pub const THRUST_GUARD: f64 = 0.1;

/// Reaching-law gains and the fully actuated surfaces' slopes (paper Table 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gains<F> {
    pub cz: F,
    pub cpsi: F,
    /// ε1…ε4 (z, ψ, x–θ, y–φ).
    pub eps: [F; 4],
    /// n1…n4.
    pub n: [F; 4],
    /// Φ of sat(s/Φ); 0 gives sign(s) with sign(0) = 0.
    pub boundary_layer: F,
}

/// A monic cubic λ³ + p2 λ² + p1 λ + p0: one channel's placed polynomial.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cubic<F> {
    pub p2: F,
    pub p1: F,
    pub p0: F,
}

/// Which thrust schedules c1, c2, c5, c6.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Schedule {
    /// The current u1, guarded from below at 0.1·m·g.
    Guarded,
    /// The hover thrust m·g.
    Hover,
}

/// Everything the SOSMC needs besides the model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Design<F> {
    pub gains: Gains<F>,
    pub x_theta: Cubic<F>,
    pub y_phi: Cubic<F>,
    /// Place with drag a9, a10 accounted for.
    pub drag_aware: bool,
    /// Position errors in the yaw-aligned frame (with the rotation's ψ̇ terms).
    pub yaw_frame: bool,
    pub schedule: Schedule,
}

impl<F: Real> Design<F> {
    /// The paper's run: Table 1's gains, Φ = 0.05, both channels (λ + 2)³.
    pub fn paper() -> Self {
        let f = F::of;
        let c = Cubic {
            p2: f(6.0),
            p1: f(12.0),
            p0: f(8.0),
        };
        Self {
            gains: Gains {
                cz: F::ONE,
                cpsi: F::ONE,
                eps: [f(0.8), f(0.8), f(0.5), f(0.5)],
                n: [f(2.0), f(2.0), f(5.0), f(5.0)],
                boundary_layer: f(0.05),
            },
            x_theta: c,
            y_phi: c,
            drag_aware: false,
            yaw_frame: false,
            schedule: Schedule::Guarded,
        }
    }
}

/// What one evaluation gives: u1…u4, the sliding variables and c1…c8.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SosmcOut<F> {
    pub u: [F; 4],
    pub s: [F; 4],
    pub c: [F; 8],
}

/// The reference at one instant: position, velocity, acceleration of (x, y, z, ψ).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reference<F> {
    pub pos: [F; 4],
    pub vel: [F; 4],
    pub acc: [F; 4],
}

/// sat(s/Φ) with 1/Φ precomputed (`inv_bl`, 0 when Φ = 0: the sign function).
#[inline(always)]
fn sat<F: Real>(s: F, bl: F, inv_bl: F) -> F {
    if bl > F::ZERO {
        (s * inv_bl).clamp_to(-F::ONE, F::ONE)
    } else if s > F::ZERO {
        F::ONE
    } else if s < F::ZERO {
        -F::ONE
    } else {
        F::ZERO
    }
}

/// |c| guarded from below at 0.1, keeping its sign (0 counts as +, NaN as −).
#[inline(always)]
fn guard_cos<F: Real>(c: F) -> F {
    let m = c.abs().max(F::of(COS_GUARD));
    if c >= F::ZERO { m } else { -m }
}

/// 1/gx and 1/gy from N (the bracket of u1's law) and 1/cc: when the thrust
/// is above its guard, u1s/m = N/cc, so gx = N·(fx/cc) with fx = g(cφ)·g(cψ)
/// (g(cφ) in the yaw frame) and gy = −N·(fy/cc), fy = g(cψ) (1 in the yaw frame).
#[inline(always)]
fn inv_gains<F: Real>(d: &Derived<F>, des: &Design<F>, n: F, rcc: F, u1: F, t: &Trig<F>) -> (F, F) {
    let (fx, fy) = if des.yaw_frame {
        (guard_cos(t.cphi), F::ONE)
    } else {
        let cpsi = guard_cos(t.cpsi);
        (guard_cos(t.cphi) * cpsi, cpsi)
    };
    let floor = F::of(THRUST_GUARD) * d.p.m * d.p.g;
    let u1s = match des.schedule {
        Schedule::Guarded if u1 >= floor => {
            return (F::ONE / (n * (fx * rcc)), -F::ONE / (n * (fy * rcc)));
        }
        Schedule::Guarded => floor,
        Schedule::Hover => d.p.m * d.p.g,
    };
    (
        F::ONE / (u1s * fx * d.inv_m),
        F::ONE / (-u1s * fy * d.inv_m),
    )
}

/// A channel's c1, c2 numerators and c3, c4 ([k1, k0, c3, c4]: c1 = k1/g, c2 = k0/g).
#[inline(always)]
fn numerators<F: Real>(p: &Cubic<F>, drag: F) -> [F; 4] {
    let c3 = F::ONE;
    [p.p1 + drag * p.p2 + drag * drag, p.p0, c3, p.p2 + drag]
}

/// One evaluation of the law. `inv_bl` is 1/Φ (0 when Φ = 0).
#[inline(always)]
pub fn evaluate<F: Real>(
    d: &Derived<F>,
    des: &Design<F>,
    inv_bl: F,
    x: &[F; 12],
    t: &Trig<F>,
    r: &Reference<F>,
) -> SosmcOut<F> {
    let g = &des.gains;
    let bl = g.boundary_layer;
    let (dphi, dtheta, dpsi) = (x[idx::DPHI], x[idx::DTHETA], x[idx::DPSI]);

    // z first: everything else uses u1.
    let ez = r.pos[2] - x[idx::Z];
    let dez = r.vel[2] - x[idx::DZ];
    let s1 = g.cz * ez + dez;
    let rcc = F::ONE / (t.cphi * t.ctheta).max(F::of(COS_GUARD));
    let n1 = d.p.g + r.acc[2] + g.cz * dez - d.a11 * x[idx::DZ]
        + g.eps[0] * sat(s1, bl, inv_bl)
        + g.n[0] * s1;
    let u1 = n1 * (d.p.m * rcc);

    // ψ.
    let epsi = r.pos[3] - x[idx::PSI];
    let depsi = r.vel[3] - dpsi;
    let s2 = g.cpsi * epsi + depsi;
    let u4 = d.p.jz
        * (r.acc[3] + g.cpsi * depsi - d.a7 * dphi * dtheta - d.a8 * dpsi
            + g.eps[1] * sat(s2, bl, inv_bl)
            + g.n[1] * s2);

    // x–θ and y–φ.
    let (igx, igy) = inv_gains(d, des, n1, rcc, u1, t);
    let (ax, ay) = if des.drag_aware {
        (d.a9, d.a10)
    } else {
        (F::ZERO, F::ZERO)
    };
    let [k1, k0, c3, c4] = numerators(&des.x_theta, ax);
    let [k5, k4, c7, c8] = numerators(&des.y_phi, ay);
    let c = [k1 * igx, k0 * igx, c3, c4, k5 * igy, k4 * igy, c7, c8];
    let (xdd, ydd) = horizontal_accel(d, x, t, u1);
    let mut ex = r.pos[0] - x[idx::X];
    let mut dex = r.vel[0] - x[idx::DX];
    let mut eax = r.acc[0] - xdd;
    let mut ey = r.pos[1] - x[idx::Y];
    let mut dey = r.vel[1] - x[idx::DY];
    let mut eay = r.acc[1] - ydd;
    let (mut dex_rate, mut dey_rate) = (dex, dey);
    if des.yaw_frame {
        // e_b = Rᵀe with R = R(ψ); d(e_b)/dt = v_b + ψ̇·(e_yb, −e_xb),
        // d(v_b)/dt = a_b + ψ̇·(v_yb, −v_xb) (d(Rᵀ)/dt = ψ̇·J·Rᵀ, J = [0 1; −1 0]).
        let rot = |a: F, b: F| (t.cpsi * a + t.spsi * b, -t.spsi * a + t.cpsi * b);
        (ex, ey) = rot(ex, ey);
        (dex, dey) = rot(dex, dey);
        (eax, eay) = rot(eax, eay);
        dex_rate = dex + dpsi * ey;
        dey_rate = dey - dpsi * ex;
        let (ax_b, ay_b) = (eax, eay);
        eax = ax_b + dpsi * dey;
        eay = ay_b - dpsi * dex;
    }
    let s3 = igx * (k1 * dex + k0 * ex) - (c3 * dtheta + c4 * x[idx::THETA]);
    let rest3 = igx * (k1 * eax + k0 * dex_rate) / c3
        - (c4 * dtheta / c3 + d.a4 * dphi * dpsi + d.a5 * dphi + d.a6 * dtheta);
    let u3 = d.jy_l * (rest3 + (g.eps[2] * sat(s3, bl, inv_bl) + g.n[2] * s3) / c3);
    let s4 = igy * (k5 * dey + k4 * ey) - (c7 * dphi + c8 * x[idx::PHI]);
    let rest4 = igy * (k5 * eay + k4 * dey_rate) / c7
        - (c8 * dphi / c7 + d.a1 * dtheta * dpsi + d.a2 * dtheta + d.a3 * dphi);
    let u2 = d.jx_l * (rest4 + (g.eps[3] * sat(s4, bl, inv_bl) + g.n[3] * s4) / c7);

    SosmcOut {
        u: [u1, u2, u3, u4],
        s: [s1, s2, s3, s4],
        c,
    }
}
