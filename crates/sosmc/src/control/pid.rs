//! A cascaded PID baseline: what a sliding-mode design is usually compared with.
//!
//! ```text
//! position (x, y):  a = ẍ_d + kp_xy·e + kd_xy·(ẋ_d − ẋ) + ki_xy·∫e        (per axis)
//! desired tilt:     θ_d = (a_x·cψ + a_y·sψ)/g,   φ_d = (a_x·sψ − a_y·cψ)/g,  |·| ≤ max_tilt
//! attitude (PD):    u2 = (Jx/l)·(kp_att·(φ_d − φ) − kd_att·φ̇)
//!                   u3 = (Jy/l)·(kp_att·(θ_d − θ) − kd_att·θ̇)
//! altitude:         u1 = m·(g + z̈_d + kp_z·e_z + kd_z·(ż_d − ż) + ki_z·∫e_z) / max(cφ·cθ, 0.1)
//! yaw (PD):         u4 = Jz·(ψ̈_d + kp_yaw·e_ψ + kd_yaw·(ψ̇_d − ψ̇))
//! ```
//!
//! The desired tilt inverts eq. 6's translational rows for small angles with
//! u1/m ≈ g: ẍ ≈ g·(θ·cψ + φ·sψ), ÿ ≈ g·(θ·sψ − φ·cψ), whose solution is the
//! pair above (it decouples x and y at any yaw). The derivative terms act on
//! the measurement (−ẋ, −φ̇) with the reference's own derivative fed forward,
//! so a setpoint step gives no derivative kick. Anti-windup: an integral grows
//! only while its axis is nearly still (|ė| ≤ `i_band`) and its command is not
//! clamped (tilt at `max_tilt`), and is bounded by ±`i_limit`. g, m, Jx, Jy, Jz and l are the controller's model
//! (`controller.model`), so a model error is felt as it is by the SOSMC.

use super::sosmc::COS_GUARD;
use super::{ControlInput, ControlOutput, Controller};
use crate::params::QuadParams;
use crate::state::idx;
use serde::{Deserialize, Serialize};

/// Gains of the cascaded PID. The defaults fly the paper's scenario with no
/// overshoot above 10 % (test `pid_tracks_a_step_without_overshoot`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PidGains {
    /// Position loop (x and y): 1/s², 1/s, 1/s³.
    pub kp_xy: f64,
    pub ki_xy: f64,
    pub kd_xy: f64,
    /// Altitude loop: 1/s², 1/s³, 1/s.
    pub kp_z: f64,
    pub ki_z: f64,
    pub kd_z: f64,
    /// Attitude loop (roll and pitch): 1/s², 1/s.
    pub kp_att: f64,
    pub kd_att: f64,
    /// Yaw loop: 1/s², 1/s.
    pub kp_yaw: f64,
    pub kd_yaw: f64,
    /// Largest commanded roll or pitch, rad.
    pub max_tilt: f64,
    /// Bound on each integral of error, m·s.
    pub i_limit: f64,
    /// An integral grows only while its axis is nearly still, |ė| ≤ `i_band`
    /// m/s: a setpoint step (fast motion) does not wind it up, a steady offset
    /// (wind, a wrong mass) is still integrated away.
    pub i_band: f64,
}

impl Default for PidGains {
    /// Chosen on the linearised loop: attitude ωn = 8 rad/s, ζ = 0.9
    /// (kp = ωn², kd = 2ζωn); position ωn ≈ 1.2 rad/s with drag's −a9 = 0.91 1/s
    /// adding to kd, ζ ≈ 1; altitude ωn = 2 rad/s, ζ ≈ 1; yaw ωn = 2 rad/s, ζ = 1.
    /// The integral gains were then set on the paper's run (measured there:
    /// overshoot 6.0 % in x and y, 1.0 % in z, RMSE x 0.109 m; with ki = 0 the
    /// steady-state error is 100× smaller, but a 10 % model mass error then
    /// leaves z 0.245 m low for good: test `pid_integral_removes_a_model_mass_error`).
    fn default() -> Self {
        Self {
            kp_xy: 1.5,
            ki_xy: 0.3,
            kd_xy: 1.6,
            kp_z: 4.0,
            ki_z: 1.0,
            kd_z: 3.0,
            kp_att: 64.0,
            kd_att: 14.4,
            kp_yaw: 4.0,
            kd_yaw: 4.0,
            max_tilt: 0.35,
            i_limit: 1.5,
            i_band: 0.05,
        }
    }
}

impl PidGains {
    /// Each gain with its scenario field name, for validation and the UI.
    pub fn named(&self) -> [(&'static str, f64); 13] {
        [
            ("kp_xy", self.kp_xy),
            ("ki_xy", self.ki_xy),
            ("kd_xy", self.kd_xy),
            ("kp_z", self.kp_z),
            ("ki_z", self.ki_z),
            ("kd_z", self.kd_z),
            ("kp_att", self.kp_att),
            ("kd_att", self.kd_att),
            ("kp_yaw", self.kp_yaw),
            ("kd_yaw", self.kd_yaw),
            ("max_tilt", self.max_tilt),
            ("i_limit", self.i_limit),
            ("i_band", self.i_band),
        ]
    }
}

/// The cascaded PID with its model of the quadrotor and its integrals.
#[derive(Clone, Debug)]
pub struct Pid {
    model: QuadParams,
    gains: PidGains,
    /// ∫e_x, ∫e_y, ∫e_z dt.
    integral: [f64; 3],
}

/// The command of one evaluation and what the integrals would integrate.
struct Evaluation {
    out: ControlOutput,
    /// d/dt of the integrals: the errors, or 0 where the command is clamped.
    rate: [f64; 3],
}

impl Pid {
    pub fn new(model: &QuadParams, gains: PidGains) -> Self {
        Self {
            model: *model,
            gains,
            integral: [0.0; 3],
        }
    }

    /// The controller's model of the quadrotor.
    pub fn model(&self) -> &QuadParams {
        &self.model
    }

    /// Its gains.
    pub fn gains(&self) -> &PidGains {
        &self.gains
    }

    fn evaluate(&self, inp: &ControlInput) -> Evaluation {
        let (x, t, r) = (inp.x, inp.trig, inp.r);
        let (g, p, i) = (&self.gains, &self.model, &self.integral);
        let e = [
            r.pos[0] - x[idx::X],
            r.pos[1] - x[idx::Y],
            r.pos[2] - x[idx::Z],
        ];
        let ax = r.acc[0] + g.kp_xy * e[0] + g.kd_xy * (r.vel[0] - x[idx::DX]) + g.ki_xy * i[0];
        let ay = r.acc[1] + g.kp_xy * e[1] + g.kd_xy * (r.vel[1] - x[idx::DY]) + g.ki_xy * i[1];
        let theta_raw = (ax * t.cpsi + ay * t.spsi) / p.g;
        let phi_raw = (ax * t.spsi - ay * t.cpsi) / p.g;
        let theta_d = theta_raw.clamp(-g.max_tilt, g.max_tilt);
        let phi_d = phi_raw.clamp(-g.max_tilt, g.max_tilt);
        let clamped = theta_d != theta_raw || phi_d != phi_raw;

        let u2 = p.jx / p.l * (g.kp_att * (phi_d - x[idx::PHI]) - g.kd_att * x[idx::DPHI]);
        let u3 = p.jy / p.l * (g.kp_att * (theta_d - x[idx::THETA]) - g.kd_att * x[idx::DTHETA]);
        let cc = (t.cphi * t.ctheta).max(COS_GUARD);
        let u1 = p.m
            * (p.g + r.acc[2] + g.kp_z * e[2] + g.kd_z * (r.vel[2] - x[idx::DZ]) + g.ki_z * i[2])
            / cc;
        let u4 = p.jz
            * (r.acc[3]
                + g.kp_yaw * (r.pos[3] - x[idx::PSI])
                + g.kd_yaw * (r.vel[3] - x[idx::DPSI]));
        let de = [
            r.vel[0] - x[idx::DX],
            r.vel[1] - x[idx::DY],
            r.vel[2] - x[idx::DZ],
        ];
        let still = |a: usize| if de[a].abs() <= g.i_band { e[a] } else { 0.0 };
        let hold = |a: usize| if clamped { 0.0 } else { still(a) };
        Evaluation {
            out: [u1, u2, u3, u4].into(),
            rate: [hold(0), hold(1), still(2)],
        }
    }
}

impl Controller for Pid {
    fn compute(&mut self, inp: &ControlInput) -> ControlOutput {
        let ev = self.evaluate(inp);
        let lim = self.gains.i_limit;
        for (i, r) in self.integral.iter_mut().zip(ev.rate) {
            *i = (*i + r * inp.dt).clamp(-lim, lim);
        }
        ev.out
    }

    fn peek(&mut self, inp: &ControlInput) -> ControlOutput {
        self.evaluate(inp).out
    }

    fn reset(&mut self) {
        self.integral = [0.0; 3];
    }

    fn internal(&self) -> Vec<f64> {
        self.integral.to_vec()
    }

    fn set_internal(&mut self, z: &[f64]) {
        for (i, v) in self.integral.iter_mut().zip(z) {
            *i = *v;
        }
    }

    fn internal_rate(&self, inp: &ControlInput) -> Vec<f64> {
        self.evaluate(inp).rate.to_vec()
    }
}
