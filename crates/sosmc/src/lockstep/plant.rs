//! The plant's RK4 step (paper eq. 6, [`crate::integrate::rk4_step`]) on
//! four runs at once, each with its own airframe, input and disturbance.
//!
//! The expressions are the scalar step's, character for character, on
//! [`F4`] lanes: the same stage sums, the same grouping of the accelerations
//! (the first stage's and the later stages', see [`crate::plant`]), the same
//! final combination y + h/6·(k1 + 2k2 + 2k3) + h/6·k4. The stages' sin/cos
//! rotate on from the step start's by s·rate ([`Trig4::shifted_from`]), a lane
//! whose increment is not small taking fresh libm values as its scalar run does.

use super::lanes::{F4, M4, State4};
use super::trig::Trig4;
use crate::params::Derived;
use crate::plant::Wrench;
use crate::state::{N_STATES, idx};

/// The plant's coefficients of eq. 6, one airframe per lane.
#[derive(Clone, Copy, Debug, Default)]
pub struct Derived4 {
    pub a1: F4,
    pub a2: F4,
    pub a3: F4,
    pub a4: F4,
    pub a5: F4,
    pub a6: F4,
    pub a7: F4,
    pub a8: F4,
    pub a9: F4,
    pub a10: F4,
    pub a11: F4,
    pub l_jx: F4,
    pub l_jy: F4,
    pub inv_jx: F4,
    pub inv_jy: F4,
    pub inv_jz: F4,
    pub inv_m: F4,
    pub g: F4,
}

impl Derived4 {
    /// Puts one run's coefficients into lane `j`.
    pub fn set_lane(&mut self, j: usize, d: &Derived) {
        self.a1.0[j] = d.a1;
        self.a2.0[j] = d.a2;
        self.a3.0[j] = d.a3;
        self.a4.0[j] = d.a4;
        self.a5.0[j] = d.a5;
        self.a6.0[j] = d.a6;
        self.a7.0[j] = d.a7;
        self.a8.0[j] = d.a8;
        self.a9.0[j] = d.a9;
        self.a10.0[j] = d.a10;
        self.a11.0[j] = d.a11;
        self.l_jx.0[j] = d.l_jx;
        self.l_jy.0[j] = d.l_jy;
        self.inv_jx.0[j] = d.inv_jx;
        self.inv_jy.0[j] = d.inv_jy;
        self.inv_jz.0[j] = d.inv_jz;
        self.inv_m.0[j] = d.inv_m;
        self.g.0[j] = d.p.g;
    }
}

/// External force and torque, one per lane (zero where a run has none, as
/// the scalar loop's `Wrench::default()`).
#[derive(Clone, Copy, Debug, Default)]
pub struct Wrench4 {
    pub force: [F4; 3],
    pub torque: [F4; 3],
}

impl Wrench4 {
    #[inline(always)]
    pub fn set_lane(&mut self, j: usize, w: &Wrench) {
        for i in 0..3 {
            self.force[i].0[j] = w.force[i];
            self.torque[i].0[j] = w.torque[i];
        }
    }
}

/// [`crate::plant::Drive`] per lane: (l/Jx)u2 + τx/Jx, (l/Jy)u3 + τy/Jy,
/// u4/Jz + τz/Jz; u1/m; F/m − (0, 0, g).
struct Drive4 {
    ang: [F4; 3],
    u1m: F4,
    lin: [F4; 3],
}

impl Drive4 {
    #[inline(always)]
    fn new(d: &Derived4, u: &[F4; 4], w: &Wrench4) -> Self {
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
                w.force[2] * d.inv_m - d.g,
            ],
        }
    }
}

/// [`crate::plant::accelerations`]: the first stage's grouping.
#[inline(always)]
fn accelerations(
    d: &Derived4,
    drive: &Drive4,
    rate: &[F4; 3],
    vel: &[F4; 3],
    t: &Trig4,
) -> ([F4; 3], [F4; 3]) {
    let [dphi, dtheta, dpsi] = *rate;
    let b = &drive.ang;
    let ang = [
        d.a1 * dtheta * dpsi + d.a2 * dtheta + d.a3 * dphi + b[0],
        d.a4 * dphi * dpsi + d.a5 * dphi + d.a6 * dtheta + b[1],
        d.a7 * dphi * dtheta + d.a8 * dpsi + b[2],
    ];
    (ang, linear(d, drive, vel, t))
}

/// [`crate::plant::accelerations_staged`]: the later stages' grouping.
#[inline(always)]
fn accelerations_staged(
    d: &Derived4,
    drive: &Drive4,
    rate: &[F4; 3],
    vel: &[F4; 3],
    t: &Trig4,
) -> ([F4; 3], [F4; 3]) {
    let [dphi, dtheta, dpsi] = *rate;
    let b = &drive.ang;
    let ang = [
        d.a1 * dtheta * dpsi + (d.a2 * dtheta + d.a3 * dphi + b[0]),
        d.a4 * dphi * dpsi + (d.a5 * dphi + d.a6 * dtheta + b[1]),
        d.a7 * dphi * dtheta + (d.a8 * dpsi + b[2]),
    ];
    (ang, linear(d, drive, vel, t))
}

/// (ẍ, ÿ, z̈) of eq. 6, as [`crate::plant`]'s `linear`.
#[inline(always)]
fn linear(d: &Derived4, drive: &Drive4, vel: &[F4; 3], t: &Trig4) -> [F4; 3] {
    let u1m = drive.u1m;
    let f = &drive.lin;
    [
        d.a9 * vel[0] + f[0] + u1m * (t.cphi * t.stheta * t.cpsi + t.sphi * t.spsi),
        d.a10 * vel[1] + f[1] + u1m * (t.cphi * t.stheta * t.spsi - t.sphi * t.cpsi),
        d.a11 * vel[2] + f[2] + u1m * t.cphi * t.ctheta,
    ]
}

/// A stage's sin/cos: the step start's rotated by the increment s·rate (the
/// angles ang0 + s·rate made only for a lane that needs fresh values). Its own
/// always-inlined function, called directly: through a closure it was
/// called out of line, and without the caller's AVX2.
#[inline(always)]
fn stage_trig(trig: &Trig4, ang0: &[F4; 3], s: F4, rate: &[F4; 3], idle: M4) -> Trig4 {
    let inc = [s * rate[0], s * rate[1], s * rate[2]];
    trig.shifted_from(&inc, idle, || {
        [ang0[0] + inc[0], ang0[1] + inc[1], ang0[2] + inc[2]]
    })
}

/// One RK4 step of eq. 6 per lane with held `u` and `w`, as
/// [`crate::integrate::rk4_step`]: x⁺ = x + h/6 (k1 + 2k2 + 2k3 + k4), `trig`
/// the step start's sin/cos. `idle` lanes compute but never take libm's
/// fresh sin/cos (their result is thrown away).
#[inline(always)]
pub fn rk4_step(
    d: &Derived4,
    x: &State4,
    trig: &Trig4,
    u: &[F4; 4],
    w: &Wrench4,
    h: F4,
    idle: M4,
) -> State4 {
    let ang0 = [x[idx::PHI], x[idx::THETA], x[idx::PSI]];
    let rate0 = [x[idx::DPHI], x[idx::DTHETA], x[idx::DPSI]];
    let pos0 = [x[idx::X], x[idx::Y], x[idx::Z]];
    let vel0 = [x[idx::DX], x[idx::DY], x[idx::DZ]];
    let add = |a: &[F4; 3], s: F4, k: &[F4; 3]| [a[0] + s * k[0], a[1] + s * k[1], a[2] + s * k[2]];

    let dr = Drive4::new(d, u, w);
    let (aa1, la1) = accelerations(d, &dr, &rate0, &vel0, trig);
    let hh = 0.5 * h;
    let trig2 = stage_trig(trig, &ang0, hh, &rate0, idle);
    let rate2 = add(&rate0, hh, &aa1);
    let vel2 = add(&vel0, hh, &la1);
    let (aa2, la2) = accelerations_staged(d, &dr, &rate2, &vel2, &trig2);
    let trig3 = stage_trig(trig, &ang0, hh, &rate2, idle);
    let rate3 = add(&rate0, hh, &aa2);
    let vel3 = add(&vel0, hh, &la2);
    let (aa3, la3) = accelerations_staged(d, &dr, &rate3, &vel3, &trig3);
    let trig4 = stage_trig(trig, &ang0, h, &rate3, idle);
    let rate4 = add(&rate0, h, &aa3);
    let vel4 = add(&vel0, h, &la3);
    let (aa4, la4) = accelerations_staged(d, &dr, &rate4, &vel4, &trig4);

    let h6 = h / 6.0;
    let comb =
        |y: F4, k1: F4, k2: F4, k3: F4, k4: F4| y + h6 * (k1 + 2.0 * k2 + 2.0 * k3) + h6 * k4;
    let mut y = [F4::default(); N_STATES];
    for i in 0..3 {
        y[2 * i] = comb(ang0[i], rate0[i], rate2[i], rate3[i], rate4[i]);
        y[2 * i + 1] = comb(rate0[i], aa1[i], aa2[i], aa3[i], aa4[i]);
        y[6 + 2 * i] = comb(pos0[i], vel0[i], vel2[i], vel3[i], vel4[i]);
        y[6 + 2 * i + 1] = comb(vel0[i], la1[i], la2[i], la3[i], la4[i]);
    }
    y
}
