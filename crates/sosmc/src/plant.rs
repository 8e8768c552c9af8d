//! The nonlinear Newton–Euler quadrotor model (paper eq. 6).

use crate::params::Derived;
use crate::state::{Inputs, N_STATES, State, Trig, idx};

/// External force (world frame, N) and torque (body axes, N·m) acting on the airframe.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Wrench {
    pub force: [f64; 3],
    pub torque: [f64; 3],
}

/// Time derivative of the state, eq. 6:
///
/// ```text
/// φ̈ = a1 θ̇ψ̇ + a2 θ̇ + a3 φ̇ + (l/Jx) u2 + τx/Jx
/// θ̈ = a4 φ̇ψ̇ + a5 φ̇ + a6 θ̇ + (l/Jy) u3 + τy/Jy
/// ψ̈ = a7 φ̇θ̇ + a8 ψ̇ + (1/Jz) u4 + τz/Jz
/// ẍ = a9 ẋ + (u1/m)(cφ sθ cψ + sφ sψ) + Fx/m
/// ÿ = a10 ẏ + (u1/m)(cφ sθ sψ − sφ cψ) + Fy/m
/// z̈ = a11 ż + (u1/m) cφ cθ − g + Fz/m
/// ```
///
/// `trig` must hold sin/cos of `x`'s angles; the caller computes it so it can
/// be shared with the controller.
#[inline]
pub fn derivative(d: &Derived, x: &State, trig: &Trig, u: &Inputs, w: &Wrench) -> State {
    let [u1, u2, u3, u4] = *u;
    let (dphi, dtheta, dpsi) = (x[idx::DPHI], x[idx::DTHETA], x[idx::DPSI]);
    let t = trig;
    let u1m = u1 * d.inv_m;
    let mut dx = [0.0; N_STATES];
    dx[idx::PHI] = dphi;
    dx[idx::DPHI] = d.a1 * dtheta * dpsi
        + d.a2 * dtheta
        + d.a3 * dphi
        + d.l_jx * u2
        + w.torque[0] * d.inv_jx;
    dx[idx::THETA] = dtheta;
    dx[idx::DTHETA] =
        d.a4 * dphi * dpsi + d.a5 * dphi + d.a6 * dtheta + d.l_jy * u3 + w.torque[1] * d.inv_jy;
    dx[idx::PSI] = dpsi;
    dx[idx::DPSI] = d.a7 * dphi * dtheta + d.a8 * dpsi + d.inv_jz * u4 + w.torque[2] * d.inv_jz;
    dx[idx::X] = x[idx::DX];
    dx[idx::DX] = d.a9 * x[idx::DX]
        + u1m * (t.cphi * t.stheta * t.cpsi + t.sphi * t.spsi)
        + w.force[0] * d.inv_m;
    dx[idx::Y] = x[idx::DY];
    dx[idx::DY] = d.a10 * x[idx::DY]
        + u1m * (t.cphi * t.stheta * t.spsi - t.sphi * t.cpsi)
        + w.force[1] * d.inv_m;
    dx[idx::Z] = x[idx::DZ];
    dx[idx::DZ] =
        d.a11 * x[idx::DZ] + u1m * t.cphi * t.ctheta - d.p.g + w.force[2] * d.inv_m;
    dx
}

/// The translational accelerations (ẍ, ÿ) of eq. 6 with no disturbance: the
/// controller's model of them, used inside u3 and u2.
#[inline]
pub fn horizontal_accel(d: &Derived, x: &State, t: &Trig, u1: f64) -> (f64, f64) {
    let u1m = u1 * d.inv_m;
    (
        d.a9 * x[idx::DX] + u1m * (t.cphi * t.stheta * t.cpsi + t.sphi * t.spsi),
        d.a10 * x[idx::DY] + u1m * (t.cphi * t.stheta * t.spsi - t.sphi * t.cpsi),
    )
}
