//! The cascaded PID baseline ([`crate::control::pid`]) on four runs at once,
//! each with its own model, gains and integrals.
//!
//! The law's expressions are the scalar ones on [`F4`] lanes, in the same
//! order (see that module for the equations): the position loop's desired
//! tilt clamped to ±max_tilt, the attitude PD, the altitude law over
//! max(cφ·cθ, 0.1), the yaw PD, then each integral advanced by
//! clamp(∫e + ė·dt, ±i_limit) with the anti-windup's choices (still axis, no
//! clamped tilt) made per lane as the scalar law makes them. The constant
//! quotients Jx/l and Jy/l are the scalar law's divisions of the same
//! operands, made once per run instead of every step (the same bits).

use super::lanes::{F4, M4, State4};
use super::sosmc::{Output4, Ref4};
use super::trig::Trig4;
use crate::control::pid::Pid;
use crate::control::sosmc::COS_GUARD;
use crate::state::idx;

/// Each lane's PID: its model, gains and integrals ∫e_x, ∫e_y, ∫e_z.
#[derive(Clone, Copy, Debug, Default)]
pub struct Pid4 {
    m: F4,
    g: F4,
    jz: F4,
    jx_l: F4,
    jy_l: F4,
    kp_xy: F4,
    ki_xy: F4,
    kd_xy: F4,
    kp_z: F4,
    ki_z: F4,
    kd_z: F4,
    kp_att: F4,
    kd_att: F4,
    kp_yaw: F4,
    kd_yaw: F4,
    max_tilt: F4,
    i_limit: F4,
    i_band: F4,
    integral: [F4; 3],
}

/// clamp(v, lo, hi) per lane, the scalar `f64::clamp`.
#[inline(always)]
fn clamp(v: F4, lo: F4, hi: F4) -> F4 {
    F4::from_fn(|j| v.0[j].clamp(lo.0[j], hi.0[j]))
}

impl Pid4 {
    /// Puts one run's PID into lane `j`, its integrals at zero (the scalar
    /// run's `reset`).
    pub fn set_lane(&mut self, j: usize, law: &Pid) {
        let (p, g) = (law.model(), law.gains());
        let put = |v: &mut F4, x: f64| v.0[j] = x;
        put(&mut self.m, p.m);
        put(&mut self.g, p.g);
        put(&mut self.jz, p.jz);
        put(&mut self.jx_l, p.jx / p.l);
        put(&mut self.jy_l, p.jy / p.l);
        put(&mut self.kp_xy, g.kp_xy);
        put(&mut self.ki_xy, g.ki_xy);
        put(&mut self.kd_xy, g.kd_xy);
        put(&mut self.kp_z, g.kp_z);
        put(&mut self.ki_z, g.ki_z);
        put(&mut self.kd_z, g.kd_z);
        put(&mut self.kp_att, g.kp_att);
        put(&mut self.kd_att, g.kd_att);
        put(&mut self.kp_yaw, g.kp_yaw);
        put(&mut self.kd_yaw, g.kd_yaw);
        put(&mut self.max_tilt, g.max_tilt);
        put(&mut self.i_limit, g.i_limit);
        put(&mut self.i_band, g.i_band);
        for i in &mut self.integral {
            i.0[j] = 0.0;
        }
    }

    /// The command of every lane at its state `x` (sin/cos `t`), reference
    /// `r` and control period `dt`, and the integrals of the lanes in
    /// `commit` advanced (the lanes whose law samples at this step): the
    /// scalar `Pid::compute`.
    #[inline(always)]
    pub fn compute(&mut self, x: &State4, t: &Trig4, r: &Ref4, dt: F4, commit: M4) -> Output4 {
        let i = self.integral;
        let e = [
            r.pos[0] - x[idx::X],
            r.pos[1] - x[idx::Y],
            r.pos[2] - x[idx::Z],
        ];
        let ax =
            r.acc[0] + self.kp_xy * e[0] + self.kd_xy * (r.vel[0] - x[idx::DX]) + self.ki_xy * i[0];
        let ay =
            r.acc[1] + self.kp_xy * e[1] + self.kd_xy * (r.vel[1] - x[idx::DY]) + self.ki_xy * i[1];
        let theta_raw = (ax * t.cpsi + ay * t.spsi) / self.g;
        let phi_raw = (ax * t.spsi - ay * t.cpsi) / self.g;
        let lo = -self.max_tilt;
        let theta_d = clamp(theta_raw, lo, self.max_tilt);
        let phi_d = clamp(phi_raw, lo, self.max_tilt);
        let clamped = M4::from_fn(|j| theta_d.0[j] != theta_raw.0[j] || phi_d.0[j] != phi_raw.0[j]);

        let u2 = self.jx_l * (self.kp_att * (phi_d - x[idx::PHI]) - self.kd_att * x[idx::DPHI]);
        let u3 =
            self.jy_l * (self.kp_att * (theta_d - x[idx::THETA]) - self.kd_att * x[idx::DTHETA]);
        let cc = (t.cphi * t.ctheta).max(F4::splat(COS_GUARD));
        let u1 = self.m
            * (self.g
                + r.acc[2]
                + self.kp_z * e[2]
                + self.kd_z * (r.vel[2] - x[idx::DZ])
                + self.ki_z * i[2])
            / cc;
        let u4 = self.jz
            * (r.acc[3]
                + self.kp_yaw * (r.pos[3] - x[idx::PSI])
                + self.kd_yaw * (r.vel[3] - x[idx::DPSI]));
        let de = [
            r.vel[0] - x[idx::DX],
            r.vel[1] - x[idx::DY],
            r.vel[2] - x[idx::DZ],
        ];
        let zero = F4::splat(0.0);
        let still = |a: usize| de[a].abs().le(self.i_band).select(e[a], zero);
        let hold = |a: usize| clamped.select(zero, still(a));
        let rate = [hold(0), hold(1), still(2)];
        let lim = self.i_limit;
        let all = commit.all();
        for (v, rt) in self.integral.iter_mut().zip(rate) {
            let next = clamp(*v + rt * dt, -lim, lim);
            *v = if all { next } else { commit.select(next, *v) };
        }
        Output4 {
            u: [u1, u2, u3, u4],
            ..Default::default()
        }
    }
}
