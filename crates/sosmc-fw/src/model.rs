//! The controller's model of the quadrotor (the paper's Table 3 quantities) and
//! the coefficients a1…a11 of eq. 6 derived from it once, at init.
//!
//! ```text
//! a1 = (Jy−Jz)/Jx   a2 = Ωr·Jr/Jx    a3 = −K1·l/Jx
//! a4 = (Jz−Jx)/Jy   a5 = −Ωr·Jr/Jy   a6 = −K2·l/Jy
//! a7 = (Jx−Jy)/Jz   a8 = −K3·l/Jz
//! a9 = −K4/m        a10 = −K5/m      a11 = −K6/m
//! ```
//! Each is written with the same operations in the same order as the core's
//! `params.rs`, so the f64 build derives the same bits.

use crate::real::Real;

/// State indices, in the paper's order `[φ, φ̇, θ, θ̇, ψ, ψ̇, x, ẋ, y, ẏ, z, ż]`.
pub mod idx {
    pub const PHI: usize = 0;
    pub const DPHI: usize = 1;
    pub const THETA: usize = 2;
    pub const DTHETA: usize = 3;
    pub const PSI: usize = 4;
    pub const DPSI: usize = 5;
    pub const X: usize = 6;
    pub const DX: usize = 7;
    pub const Y: usize = 8;
    pub const DY: usize = 9;
    pub const Z: usize = 10;
    pub const DZ: usize = 11;
}

/// Physical parameters the controller believes (kg, m, kg·m², N·s/m, m/s²,
/// N·s²/rad², N·m·s²/rad², N·m·s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Model<F> {
    pub m: F,
    pub l: F,
    pub jx: F,
    pub jy: F,
    pub jz: F,
    /// K1…K6: rotational (a3, a6, a8) then translational (a9…a11) drag.
    pub drag: [F; 6],
    pub g: F,
    /// Rotor thrust coefficient b (u1 = b·Σω²).
    pub b: F,
    /// Rotor drag (yaw moment) coefficient k.
    pub k: F,
    /// Gyroscopic term Ωr·Jr.
    pub omega_r_jr: F,
}

impl<F: Real> Model<F> {
    /// The paper's Table 3 (the core's `QuadParams::default()`).
    pub fn paper() -> Self {
        let f = F::of;
        Self {
            m: f(1.1),
            l: f(0.21),
            jx: f(1.22),
            jy: f(1.22),
            jz: f(2.2),
            drag: [F::ONE; 6],
            g: f(9.81),
            b: f(5.0),
            k: f(2.0),
            omega_r_jr: F::ZERO,
        }
    }
}

/// The coefficients of eq. 6 and the factors the laws multiply by.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Derived<F> {
    pub a1: F,
    pub a2: F,
    pub a3: F,
    pub a4: F,
    pub a5: F,
    pub a6: F,
    pub a7: F,
    pub a8: F,
    pub a9: F,
    pub a10: F,
    pub a11: F,
    pub inv_m: F,
    /// Jx/l and Jy/l: the SOSMC's factors on u2 and u3.
    pub jx_l: F,
    pub jy_l: F,
    pub p: Model<F>,
}

impl<F: Real> Model<F> {
    /// a1…a11 and the factors, once (divisions are the costly operations on an MCU).
    pub fn derived(&self) -> Derived<F> {
        let p = *self;
        let [k1, k2, k3, k4, k5, k6] = p.drag;
        Derived {
            a1: (p.jy - p.jz) / p.jx,
            a2: p.omega_r_jr / p.jx,
            a3: -k1 * p.l / p.jx,
            a4: (p.jz - p.jx) / p.jy,
            a5: -p.omega_r_jr / p.jy,
            a6: -k2 * p.l / p.jy,
            a7: (p.jx - p.jy) / p.jz,
            a8: -k3 * p.l / p.jz,
            a9: -k4 / p.m,
            a10: -k5 / p.m,
            a11: -k6 / p.m,
            inv_m: F::ONE / p.m,
            jx_l: p.jx / p.l,
            jy_l: p.jy / p.l,
            p,
        }
    }
}

/// sin and cos of the three Euler angles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trig<F> {
    pub sphi: F,
    pub cphi: F,
    pub stheta: F,
    pub ctheta: F,
    pub spsi: F,
    pub cpsi: F,
}

impl<F: Real> Trig<F> {
    pub fn of(x: &[F; 12]) -> Self {
        let (sphi, cphi) = x[idx::PHI].sin_cos();
        let (stheta, ctheta) = x[idx::THETA].sin_cos();
        let (spsi, cpsi) = x[idx::PSI].sin_cos();
        Self {
            sphi,
            cphi,
            stheta,
            ctheta,
            spsi,
            cpsi,
        }
    }
}

/// ẍ and ÿ of eq. 6 at the state and a thrust u1 (the core's `plant::horizontal_accel`):
/// ẍ = a9·ẋ + (u1/m)(cφ sθ cψ + sφ sψ), ÿ = a10·ẏ + (u1/m)(cφ sθ sψ − sφ cψ).
#[inline(always)]
pub fn horizontal_accel<F: Real>(d: &Derived<F>, x: &[F; 12], t: &Trig<F>, u1: F) -> (F, F) {
    let u1m = u1 * d.inv_m;
    (
        d.a9 * x[idx::DX] + u1m * (t.cphi * t.stheta * t.cpsi + t.sphi * t.spsi),
        d.a10 * x[idx::DY] + u1m * (t.cphi * t.stheta * t.spsi - t.sphi * t.cpsi),
    )
}
