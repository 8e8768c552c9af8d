//! The second-order sliding-mode controller (SOSMC) with the exponential
//! reaching law ṡ = −ε·sat(s/Φ) − n·s on each of its four surfaces.
//!
//! This is the consistent reading of the paper's eqs. 8–17 (see docs/model.md
//! for the errata): errors are desired minus actual, e = x_d − x.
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
//! ẍ, ÿ are the model's eq. 6 at the current state and the unguarded u1.

use super::placement::{Cubic, Design, SURFACE_C3, channel_coefficients, channel_coefficients_inv};
use super::sliding::{Sliding, implicit_reach};
use super::{ControlInput, ControlOutput, Controller};
use crate::params::{Derived, QuadParams};
use crate::plant::horizontal_accel;
use crate::state::{Trig, idx};
use serde::{Deserialize, Serialize};

/// Lower guard on |cos| terms and on the scheduled thrust (as a fraction of m·g).
pub const COS_GUARD: f64 = 0.1;
pub const THRUST_GUARD: f64 = 0.1;

/// Gains of the reaching laws and the fully-actuated surfaces (paper Table 1).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Gains {
    pub cz: f64,
    pub cpsi: f64,
    /// ε1…ε4 of the reaching laws (z, ψ, x–θ, y–φ).
    pub eps: [f64; 4],
    /// n1…n4 of the reaching laws.
    pub n: [f64; 4],
    /// Boundary layer Φ of sat(s/Φ); 0 gives the pure sign function.
    pub boundary_layer: f64,
    /// How the reaching law is discretised at the control period (`explicit`,
    /// the paper's, or `implicit`: see [`super::sliding`]).
    pub sliding: Sliding,
}

impl Default for Gains {
    fn default() -> Self {
        Self {
            cz: 1.0,
            cpsi: 1.0,
            eps: [0.8, 0.8, 0.5, 0.5],
            n: [2.0, 2.0, 5.0, 5.0],
            boundary_layer: 0.05,
            sliding: Sliding::Explicit,
        }
    }
}

/// Which thrust the c1, c2, c5, c6 schedule uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Schedule {
    /// The current u1 (the paper's Table 1), guarded from below at 0.1·m·g
    /// (a guard the paper does not have).
    #[default]
    Guarded,
    /// The hover thrust m·g: no chattering of the coefficients with u1.
    Hover,
}

/// Pole placement per channel, and the three optional fixes to the paper's design.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Placement {
    /// The x–θ channel's poles.
    pub x_theta: Design,
    /// The y–φ channel's poles; `None` links it to x–θ.
    pub y_phi: Option<Design>,
    /// Account for drag a9, a10 when placing (c4 = p2 + a9, c1 = (p1 + a9 p2 + a9²)/gx).
    pub drag_aware: bool,
    /// Write the position errors in the yaw-aligned frame, which decouples x and y at ψ ≠ 0
    /// (with the ψ̇ terms of the rotation in the law: see [`yaw_frame_rates`]).
    pub yaw_frame: bool,
    pub schedule: Schedule,
}

impl Default for Placement {
    fn default() -> Self {
        Self {
            x_theta: Design::default(),
            y_phi: None,
            drag_aware: false,
            yaw_frame: false,
            schedule: Schedule::Guarded,
        }
    }
}

impl Placement {
    pub fn y_design(&self) -> Design {
        self.y_phi.unwrap_or(self.x_theta)
    }
}

/// sat(s/Φ): clamps to [−1, 1]; Φ = 0 is sign(s) with sign(0) = 0.
#[inline]
pub fn sat(s: f64, phi: f64) -> f64 {
    if phi > 0.0 {
        (s / phi).clamp(-1.0, 1.0)
    } else if s > 0.0 {
        1.0
    } else if s < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// |c| guarded from below at [`COS_GUARD`], keeping its sign (0 counts as +,
/// NaN as −: −COS_GUARD). Written as max(|c|, guard) with the sign chosen after,
/// which the compiler turns into a select instead of a branch.
#[inline]
pub(crate) fn guard_cos(c: f64) -> f64 {
    let m = c.abs().max(COS_GUARD);
    if c >= 0.0 { m } else { -m }
}

/// The yaw-frame surfaces' error rates, with the ψ̇ terms of the rotation.
///
/// In the yaw frame the surfaces use e_b = Rᵀe, v_b = Rᵀė (and a_b = Rᵀë), with
/// R = R(ψ) = [cψ −sψ; sψ cψ] and ψ the measured yaw. Differentiating Rᵀ:
///
/// ```text
/// d(Rᵀ)/dt = ψ̇·[−sψ cψ; −cψ −sψ] = ψ̇·J·Rᵀ,   J = [0 1; −1 0]
/// d(e_b)/dt = Rᵀė + ψ̇·J·Rᵀe = v_b + ψ̇·(e_yb, −e_xb)
/// d(v_b)/dt = Rᵀë + ψ̇·J·Rᵀė = a_b + ψ̇·(v_yb, −v_xb)
/// ```
///
/// so, with s3 = c1·v_xb + c2·e_xb − c3·θ̇ − c4·θ (and s4 the same with the y
/// components and c5…c8),
///
/// ```text
/// ṡ3 = c1·(a_xb + ψ̇·v_yb) + c2·(v_xb + ψ̇·e_yb) − c3·θ̈ − c4·θ̇
/// ṡ4 = c5·(a_yb − ψ̇·v_xb) + c6·(v_yb − ψ̇·e_xb) − c7·φ̈ − c8·φ̇
/// ```
///
/// Setting ṡ to the reaching law and solving for θ̈ (φ̈) gives u3 (u2) exactly as
/// in the world frame, with a_b and v_b in the derivative part replaced by the
/// bracketed rates. Returns `[d(e_xb)/dt, d(e_yb)/dt, d(v_xb)/dt, d(v_yb)/dt]`.
/// At ψ̇ = 0 they are v_b and a_b; the world-frame path (the default) does not call this.
#[inline(always)]
pub fn yaw_frame_rates(dpsi: f64, e_b: [f64; 2], v_b: [f64; 2], a_b: [f64; 2]) -> [f64; 4] {
    [
        v_b[0] + dpsi * e_b[1],
        v_b[1] - dpsi * e_b[0],
        a_b[0] + dpsi * v_b[1],
        a_b[1] - dpsi * v_b[0],
    ]
}

/// The SOSMC with its own model of the quadrotor.
#[derive(Clone, Debug)]
pub struct Sosmc {
    pub(crate) model: Derived,
    pub(crate) gains: Gains,
    pub(crate) placement: Placement,
    cubic_x: Cubic,
    cubic_y: Cubic,
    /// 1/Φ (0 when Φ = 0): sat(s/Φ) is evaluated as clamp(s·(1/Φ)), a
    /// multiplication instead of a division on each step's critical path.
    pub(crate) inv_bl: f64,
    /// Each channel's coefficients at 1/g = 1, [k1, k0, c3, c4] (x–θ) and
    /// [k5, k4, c7, c8] (y–φ): fixed for a run, so made once here rather than
    /// at every step (the same operations, so the same bits). c3 and c7 are
    /// read from [`SURFACE_C3`], the constant, so that dividing by them folds away.
    pub(crate) unit_x: [f64; 4],
    pub(crate) unit_y: [f64; 4],
}

impl Sosmc {
    pub fn new(model: &QuadParams, gains: Gains, placement: Placement) -> Self {
        let bl = gains.boundary_layer;
        let model = model.derived();
        let (ax, ay) = if placement.drag_aware {
            (model.a9, model.a10)
        } else {
            (0.0, 0.0)
        };
        let cubic_x = placement.x_theta.cubic();
        let cubic_y = placement.y_design().cubic();
        Self {
            model,
            gains,
            placement,
            cubic_x,
            cubic_y,
            inv_bl: if bl > 0.0 { 1.0 / bl } else { 0.0 },
            unit_x: channel_coefficients_inv(&cubic_x, 1.0, ax),
            unit_y: channel_coefficients_inv(&cubic_y, 1.0, ay),
        }
    }

    /// [`sat`]`(s, Φ)` with the precomputed 1/Φ: s·(1/Φ) is within one rounding
    /// of s/Φ (relative 2⁻⁵², far below what the law resolves).
    #[inline(always)]
    fn sat(&self, s: f64) -> f64 {
        if self.gains.boundary_layer > 0.0 {
            (s * self.inv_bl).clamp(-1.0, 1.0)
        } else {
            sat(s, 0.0)
        }
    }

    /// 1/gx and 1/gy of [`Self::coefficients`] (the surface coefficients
    /// c1 = k1/gx, c2 = p0/gx and c5, c6 likewise with gy) with u1 = m·N/cc,
    /// N the bracket of u1's law and cc = max(cφcθ, 0.1), `rcc` = 1/cc.
    ///
    /// gx = u1s·fx/m and gy = −u1s·fy/m with fx = g(cφ)·g(cψ), fy = g(cψ) (g the
    /// cosine guard; fx = g(cφ), fy = 1 in the yaw frame). When the thrust is not
    /// guarded (u1 ≥ 0.1·m·g under the guarded schedule), u1s/m = N/cc, so
    /// gx = N·(fx/cc): one division after N instead of the chain N → u1 (÷cc) →
    /// gx → 1/gx of two serial divisions. The result differs from 1/gx computed
    /// through u1 by a few roundings (relative ~1e-16).
    #[inline(always)]
    fn inv_gains(&self, n: f64, rcc: f64, u1: f64, t: &Trig) -> (f64, f64) {
        let d = &self.model;
        let (fx, fy) = if self.placement.yaw_frame {
            (guard_cos(t.cphi), 1.0)
        } else {
            let cpsi = guard_cos(t.cpsi);
            (guard_cos(t.cphi) * cpsi, cpsi)
        };
        let floor = THRUST_GUARD * d.p.m * d.p.g;
        let u1s = match self.placement.schedule {
            Schedule::Guarded if u1 >= floor => {
                return (1.0 / (n * (fx * rcc)), -1.0 / (n * (fy * rcc)));
            }
            Schedule::Guarded => floor,
            Schedule::Hover => d.p.m * d.p.g,
        };
        (1.0 / (u1s * fx * d.inv_m), 1.0 / (-u1s * fy * d.inv_m))
    }

    /// Surface coefficients c1…c8 for a thrust u1 and the given angles.
    #[inline(always)]
    pub fn coefficients(&self, u1: f64, t: &Trig) -> [f64; 8] {
        let d = &self.model;
        let m = d.p.m;
        let u1s = match self.placement.schedule {
            Schedule::Guarded => u1.max(THRUST_GUARD * m * d.p.g),
            Schedule::Hover => m * d.p.g,
        };
        let (gx, gy) = if self.placement.yaw_frame {
            (u1s * guard_cos(t.cphi) * d.inv_m, -u1s * d.inv_m)
        } else {
            let cpsi = guard_cos(t.cpsi);
            (
                u1s * guard_cos(t.cphi) * cpsi * d.inv_m,
                -u1s * cpsi * d.inv_m,
            )
        };
        let (ax, ay) = if self.placement.drag_aware {
            (d.a9, d.a10)
        } else {
            (0.0, 0.0)
        };
        let [c1, c2, c3, c4] = channel_coefficients(&self.cubic_x, gx, ax);
        let [c5, c6, c7, c8] = channel_coefficients(&self.cubic_y, gy, ay);
        [c1, c2, c3, c4, c5, c6, c7, c8]
    }
}

impl Controller for Sosmc {
    #[inline(always)]
    fn compute(&mut self, inp: &ControlInput) -> ControlOutput {
        match self.gains.sliding {
            Sliding::Explicit => self.law(inp, &Explicit(self)),
            Sliding::Implicit => self.law(
                inp,
                &Implicit {
                    gains: &self.gains,
                    h: inp.dt,
                },
            ),
        }
    }
}

/// The SOSMC with the explicit reaching law whatever its gains say: what the
/// simulation flies for `sliding: "explicit"`, so that its loop holds one law
/// and no per-step choice of form (measured: the choice inside
/// [`Sosmc::compute`] costs the paper run ~10 instructions a step).
#[derive(Clone, Debug)]
pub struct ExplicitSosmc(pub Sosmc);

impl Controller for ExplicitSosmc {
    #[inline(always)]
    fn compute(&mut self, inp: &ControlInput) -> ControlOutput {
        self.0.law(inp, &Explicit(&self.0))
    }
}

/// The reaching term R of each surface: every law built on the SOSMC's
/// surfaces is `u = (terms that cancel the model) + R` (u1 carrying
/// m·R/(cφcθ), u4 Jz·R, u3 (Jy/l)·R/c3, u2 (Jx/l)·R/c7), its ṡ = −R.
pub trait Reaching {
    /// R of surface `i` (0…3 for s1…s4) at `s`.
    fn term(&self, i: usize, s: f64) -> f64;
    /// `base + R` for the fully actuated surfaces (u1, u4).
    #[inline(always)]
    fn plus(&self, base: f64, i: usize, s: f64) -> f64 {
        base + self.term(i, s)
    }
}

/// The paper's explicit term ε·sat(s/Φ) + n·s at the sample.
struct Explicit<'a>(&'a Sosmc);

impl Reaching for Explicit<'_> {
    #[inline(always)]
    fn term(&self, i: usize, s: f64) -> f64 {
        let g = &self.0.gains;
        g.eps[i] * self.0.sat(s) + g.n[i] * s
    }
    /// Summed as the explicit law always was, (base + ε·sat(s/Φ)) + n·s, so
    /// that its bits stay.
    #[inline(always)]
    fn plus(&self, base: f64, i: usize, s: f64) -> f64 {
        let g = &self.0.gains;
        base + g.eps[i] * self.0.sat(s) + g.n[i] * s
    }
}

/// The implicit term ([`implicit_reach`]) at the control period `h`.
struct Implicit<'a> {
    gains: &'a Gains,
    h: f64,
}

impl Reaching for Implicit<'_> {
    #[inline(always)]
    fn term(&self, i: usize, s: f64) -> f64 {
        let g = self.gains;
        implicit_reach(g.eps[i], g.n[i], g.boundary_layer, self.h, s)
    }
}

impl Sosmc {
    /// The law on the SOSMC's surfaces with the reaching term `reach`: the
    /// paper's (explicit or implicit), or another law's on the same surfaces
    /// (the super-twisting's).
    #[inline(always)]
    pub fn law<R: Reaching>(&self, inp: &ControlInput, reach: &R) -> ControlOutput {
        let (x, t, r) = (inp.x, inp.trig, inp.r);
        let d = &self.model;
        let g = &self.gains;
        let (dphi, dtheta, dpsi) = (x[idx::DPHI], x[idx::DTHETA], x[idx::DPSI]);

        // z: u1 first, everything else uses it.
        let ez = r.pos[2] - x[idx::Z];
        let dez = r.vel[2] - x[idx::DZ];
        let s1 = g.cz * ez + dez;
        // 1/cc is ready early (from the angles alone), in parallel with the
        // bracket N, so u1 = (m·N)·(1/cc) waits for one multiplication after N.
        let rcc = 1.0 / (t.cphi * t.ctheta).max(COS_GUARD);
        let n1 = reach.plus(d.p.g + r.acc[2] + g.cz * dez - d.a11 * x[idx::DZ], 0, s1);
        let u1 = n1 * (d.p.m * rcc);

        // ψ.
        let epsi = r.pos[3] - x[idx::PSI];
        let depsi = r.vel[3] - dpsi;
        let s2 = g.cpsi * epsi + depsi;
        let u4 = d.p.jz
            * reach.plus(
                r.acc[3] + g.cpsi * depsi - d.a7 * dphi * dtheta - d.a8 * dpsi,
                1,
                s2,
            );

        // x–θ and y–φ.
        // c1…c8 as [`Self::coefficients`] gives them (c3 = c7 = 1 and c4, c8
        // fixed by the design), with 1/gx, 1/gy from [`Self::inv_gains`].
        let (igx, igy) = self.inv_gains(n1, rcc, u1, t);
        // Each channel's c1, c2 are numerators times 1/g: [k1, k0, c3, c4] is
        // the channel's coefficients at 1/g = 1, so c1 = k1·(1/gx), c2 = k0·(1/gx).
        let [k1, k0, _, c4] = self.unit_x;
        let [k5, k4, _, c8] = self.unit_y;
        let (c3, c7) = (SURFACE_C3, SURFACE_C3);
        let c = [k1 * igx, k0 * igx, c3, c4, k5 * igy, k4 * igy, c7, c8];
        let (xdd, ydd) = horizontal_accel(d, x, t, u1);
        let mut ex = r.pos[0] - x[idx::X];
        let mut dex = r.vel[0] - x[idx::DX];
        let mut eax = r.acc[0] - xdd;
        let mut ey = r.pos[1] - x[idx::Y];
        let mut dey = r.vel[1] - x[idx::DY];
        let mut eay = r.acc[1] - ydd;
        // The time derivatives of the surfaces' error terms: ė_x, ė_y in the world frame;
        // in the yaw frame the rotation adds the ψ̇ terms of [`yaw_frame_rates`].
        let (mut dex_rate, mut dey_rate) = (dex, dey);
        if self.placement.yaw_frame {
            let rot = |a: f64, b: f64| (t.cpsi * a + t.spsi * b, -t.spsi * a + t.cpsi * b);
            (ex, ey) = rot(ex, ey);
            (dex, dey) = rot(dex, dey);
            (eax, eay) = rot(eax, eay);
            [dex_rate, dey_rate, eax, eay] =
                yaw_frame_rates(dpsi, [ex, ey], [dex, dey], [eax, eay]);
        }
        // s3 = c1 ė_x + c2 e_x − c3 θ̇ − c4 θ and u3 = (Jy/l)·[(c1 ë_x + c2 ė_x − c4 θ̇
        // + ε3 sat(s3) + n3 s3)/c3 − a4 φ̇ψ̇ − a5 φ̇ − a6 θ̇], grouped for the step's
        // critical path: 1/gx comes last (behind a division), so s3 is one
        // multiplication and one subtraction after it, and u3 adds the terms that
        // wait for s3 to a sum of the others made meanwhile. The same algebra
        // with y–φ: s4, u2. (Measured on the paper run: 5.27 → 4.98 ms against the
        // left-to-right sums; the whole run's states within 1e-14 of theirs.)
        let s3 = igx * (k1 * dex + k0 * ex) - (c3 * dtheta + c4 * x[idx::THETA]);
        let rest3 = igx * (k1 * eax + k0 * dex_rate) / c3
            - (c4 * dtheta / c3 + d.a4 * dphi * dpsi + d.a5 * dphi + d.a6 * dtheta);
        let u3 = d.jy_l * (rest3 + reach.term(2, s3) / c3);
        let s4 = igy * (k5 * dey + k4 * ey) - (c7 * dphi + c8 * x[idx::PHI]);
        let rest4 = igy * (k5 * eay + k4 * dey_rate) / c7
            - (c8 * dphi / c7 + d.a1 * dtheta * dpsi + d.a2 * dtheta + d.a3 * dphi);
        let u2 = d.jx_l * (rest4 + reach.term(3, s4) / c7);

        ControlOutput {
            u: [u1, u2, u3, u4],
            s: [s1, s2, s3, s4],
            c,
        }
    }
}
