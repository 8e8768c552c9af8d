//! The cascaded PID baseline (the core's `control/pid.rs`, the same grouping):
//!
//! ```text
//! position (x, y):  a = ẍ_d + kp_xy·e + kd_xy·(ẋ_d − ẋ) + ki_xy·∫e        (per axis)
//! desired tilt:     θ_d = (a_x·cψ + a_y·sψ)/g,   φ_d = (a_x·sψ − a_y·cψ)/g,  |·| ≤ max_tilt
//! attitude (PD):    u2 = (Jx/l)·(kp_att·(φ_d − φ) − kd_att·φ̇)
//!                   u3 = (Jy/l)·(kp_att·(θ_d − θ) − kd_att·θ̇)
//! altitude:         u1 = m·(g + z̈_d + kp_z·e_z + kd_z·(ż_d − ż) + ki_z·∫e_z) / max(cφ·cθ, 0.1)
//! yaw (PD):         u4 = Jz·(ψ̈_d + kp_yaw·e_ψ + kd_yaw·(ψ̇_d − ψ̇))
//! ```
//! An integral grows only while its axis is nearly still (|ė| ≤ i_band), x and y
//! only while the tilt is not clamped, and stays within ±i_limit.

use crate::model::{Model, Trig, idx};
use crate::real::Real;
use crate::sosmc::{COS_GUARD, Reference};

/// The 13 gains of the cascaded PID.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PidGains<F> {
    pub kp_xy: F,
    pub ki_xy: F,
    pub kd_xy: F,
    pub kp_z: F,
    pub ki_z: F,
    pub kd_z: F,
    pub kp_att: F,
    pub kd_att: F,
    pub kp_yaw: F,
    pub kd_yaw: F,
    pub max_tilt: F,
    pub i_limit: F,
    pub i_band: F,
}

impl<F: Real> PidGains<F> {
    /// The core's `PidGains::default()`.
    pub fn lab_default() -> Self {
        let f = F::of;
        Self {
            kp_xy: f(1.5),
            ki_xy: f(0.3),
            kd_xy: f(1.6),
            kp_z: f(4.0),
            ki_z: f(1.0),
            kd_z: f(3.0),
            kp_att: f(64.0),
            kd_att: f(14.4),
            kp_yaw: f(4.0),
            kd_yaw: f(4.0),
            max_tilt: f(0.35),
            i_limit: f(1.5),
            i_band: f(0.05),
        }
    }
}

/// The command and the integrals' rates of one evaluation.
pub struct PidEval<F> {
    pub u: [F; 4],
    pub rate: [F; 3],
}

/// One evaluation at the integrals `i` (∫e_x, ∫e_y, ∫e_z).
#[inline(always)]
pub fn evaluate<F: Real>(
    p: &Model<F>,
    g: &PidGains<F>,
    i: &[F; 3],
    x: &[F; 12],
    t: &Trig<F>,
    r: &Reference<F>,
) -> PidEval<F> {
    let e = [
        r.pos[0] - x[idx::X],
        r.pos[1] - x[idx::Y],
        r.pos[2] - x[idx::Z],
    ];
    let ax = r.acc[0] + g.kp_xy * e[0] + g.kd_xy * (r.vel[0] - x[idx::DX]) + g.ki_xy * i[0];
    let ay = r.acc[1] + g.kp_xy * e[1] + g.kd_xy * (r.vel[1] - x[idx::DY]) + g.ki_xy * i[1];
    let theta_raw = (ax * t.cpsi + ay * t.spsi) / p.g;
    let phi_raw = (ax * t.spsi - ay * t.cpsi) / p.g;
    let theta_d = theta_raw.clamp_to(-g.max_tilt, g.max_tilt);
    let phi_d = phi_raw.clamp_to(-g.max_tilt, g.max_tilt);
    #[allow(clippy::float_cmp)]
    let clamped = theta_d != theta_raw || phi_d != phi_raw;

    let u2 = p.jx / p.l * (g.kp_att * (phi_d - x[idx::PHI]) - g.kd_att * x[idx::DPHI]);
    let u3 = p.jy / p.l * (g.kp_att * (theta_d - x[idx::THETA]) - g.kd_att * x[idx::DTHETA]);
    let cc = (t.cphi * t.ctheta).max(F::of(COS_GUARD));
    let u1 = p.m
        * (p.g + r.acc[2] + g.kp_z * e[2] + g.kd_z * (r.vel[2] - x[idx::DZ]) + g.ki_z * i[2])
        / cc;
    let u4 = p.jz
        * (r.acc[3] + g.kp_yaw * (r.pos[3] - x[idx::PSI]) + g.kd_yaw * (r.vel[3] - x[idx::DPSI]));
    let de = [
        r.vel[0] - x[idx::DX],
        r.vel[1] - x[idx::DY],
        r.vel[2] - x[idx::DZ],
    ];
    let still = |a: usize| {
        if de[a].abs() <= g.i_band {
            e[a]
        } else {
            F::ZERO
        }
    };
    let hold = |a: usize| if clamped { F::ZERO } else { still(a) };
    PidEval {
        u: [u1, u2, u3, u4],
        rate: [hold(0), hold(1), still(2)],
    }
}
