//! The nonlinear Newton–Euler quadrotor model (paper eq. 6).

use crate::params::Derived;
use crate::state::{Inputs, N_STATES, State, Trig, idx};

/// External force (world frame, N) and torque (body axes, N·m) acting on the airframe.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Wrench {
    pub force: [f64; 3],
    pub torque: [f64; 3],
}

/// The second-order part of eq. 6: angular accelerations (φ̈, θ̈, ψ̈) and
/// linear accelerations (ẍ, ÿ, z̈) from the rates, the velocities and the angles:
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
/// Positions never enter, which lets RK4 skip them in its stages; the terms
/// that depend only on the held u and disturbance come precomputed in `drive`.
/// `rate` = (φ̇, θ̇, ψ̇), `vel` = (ẋ, ẏ, ż); `t` holds sin/cos of the angles.
///
/// The sums are grouped for the RK4 step's critical path, where the held
/// input (`drive`, from the controller) is the last operand to arrive at the
/// first stage: it is added last, and the thrust term u1/m·(…) after the drag
/// and force terms. [`accelerations_staged`] is the grouping for the later
/// stages, where the rates arrive last.
#[inline(always)]
pub fn accelerations(
    d: &Derived,
    drive: &Drive,
    rate: &[f64; 3],
    vel: &[f64; 3],
    t: &Trig,
) -> ([f64; 3], [f64; 3]) {
    let [dphi, dtheta, dpsi] = *rate;
    let b = &drive.ang;
    let ang = [
        d.a1 * dtheta * dpsi + d.a2 * dtheta + d.a3 * dphi + b[0],
        d.a4 * dphi * dpsi + d.a5 * dphi + d.a6 * dtheta + b[1],
        d.a7 * dphi * dtheta + d.a8 * dpsi + b[2],
    ];
    (ang, linear(d, drive, vel, t))
}

/// [`accelerations`] with the rates' terms grouped so that the rates, the
/// last operands to arrive at the RK4 stages 2–4, are two operations deep
/// (a product and a sum) instead of four: a1·θ̇ψ̇ + ((a2·θ̇ + a3·φ̇) + b).
#[inline(always)]
pub fn accelerations_staged(
    d: &Derived,
    drive: &Drive,
    rate: &[f64; 3],
    vel: &[f64; 3],
    t: &Trig,
) -> ([f64; 3], [f64; 3]) {
    let [dphi, dtheta, dpsi] = *rate;
    let b = &drive.ang;
    let ang = [
        d.a1 * dtheta * dpsi + (d.a2 * dtheta + d.a3 * dphi + b[0]),
        d.a4 * dphi * dpsi + (d.a5 * dphi + d.a6 * dtheta + b[1]),
        d.a7 * dphi * dtheta + (d.a8 * dpsi + b[2]),
    ];
    (ang, linear(d, drive, vel, t))
}

/// (ẍ, ÿ, z̈) of eq. 6, the thrust term (waiting for u1 or the angles) added last.
#[inline(always)]
fn linear(d: &Derived, drive: &Drive, vel: &[f64; 3], t: &Trig) -> [f64; 3] {
    let u1m = drive.u1m;
    let f = &drive.lin;
    [
        d.a9 * vel[0] + f[0] + u1m * (t.cphi * t.stheta * t.cpsi + t.sphi * t.spsi),
        d.a10 * vel[1] + f[1] + u1m * (t.cphi * t.stheta * t.spsi - t.sphi * t.cpsi),
        d.a11 * vel[2] + f[2] + u1m * t.cphi * t.ctheta,
    ]
}

/// The parts of eq. 6 fixed by the held inputs over one step:
/// (l/Jx)u2 + τx/Jx, (l/Jy)u3 + τy/Jy, u4/Jz + τz/Jz; u1/m; and F/m − (0, 0, g).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Drive {
    pub ang: [f64; 3],
    pub u1m: f64,
    pub lin: [f64; 3],
}

impl Drive {
    #[inline]
    pub fn new(d: &Derived, u: &Inputs, w: &Wrench) -> Self {
        Self {
            ang: [
                d.l_jx * u[1] + w.torque[0] * d.inv_jx,
                d.l_jy * u[2] + w.torque[1] * d.inv_jy,
                d.inv_jz * u[3] + w.torque[2] * d.inv_jz,
            ],
            u1m: u[0] * d.inv_m,
            lin: [
                w.force[0] * d.inv_m,
                w.force[1] * d.inv_m,
                w.force[2] * d.inv_m - d.p.g,
            ],
        }
    }
}

/// Time derivative of the whole state, eq. 6 (see [`accelerations`]);
/// `trig` must hold sin/cos of `x`'s angles.
#[inline]
pub fn derivative(d: &Derived, x: &State, trig: &Trig, u: &Inputs, w: &Wrench) -> State {
    let rate = [x[idx::DPHI], x[idx::DTHETA], x[idx::DPSI]];
    let vel = [x[idx::DX], x[idx::DY], x[idx::DZ]];
    let (ang, lin) = accelerations(d, &Drive::new(d, u, w), &rate, &vel, trig);
    let mut dx = [0.0; N_STATES];
    for i in 0..3 {
        dx[2 * i] = rate[i];
        dx[2 * i + 1] = ang[i];
        dx[6 + 2 * i] = vel[i];
        dx[6 + 2 * i + 1] = lin[i];
    }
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
