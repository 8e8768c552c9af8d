// sosmc export: scenario `paper`, design from the paper's scenario (the default).
// The design of a sosmc-fw controller, in f32.

use sosmc_fw::{Config, Cubic, Design, Gains, Law, Limits, Model, PidGains, Schedule};

/// The scenario the design came from.
pub const SCENARIO: &str = "paper";
/// Exported although the lab refused it.
pub const FORCED: bool = false;

pub const CONFIG: Config<f32> = Config {
    law: Law::Sosmc,
    model: Model { m: 1.1, l: 0.21, jx: 1.22, jy: 1.22, jz: 2.2, drag: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0], g: 9.81, b: 5.0, k: 2.0, omega_r_jr: 0.0 },
    sosmc: Design {
        gains: Gains { cz: 1.0, cpsi: 1.0, eps: [0.8, 0.8, 0.5, 0.5], n: [2.0, 2.0, 5.0, 5.0], boundary_layer: 0.05 },
        x_theta: Cubic { p2: 6.0, p1: 12.0, p0: 8.0 },
        y_phi: Cubic { p2: 6.0, p1: 12.0, p0: 8.0 },
        drag_aware: false,
        yaw_frame: false,
        schedule: Schedule::Guarded,
    },
    pid: PidGains { kp_xy: 1.5, ki_xy: 0.3, kd_xy: 1.6, kp_z: 4.0, ki_z: 1.0, kd_z: 3.0, kp_att: 64.0, kd_att: 14.4, kp_yaw: 4.0, kd_yaw: 4.0, max_tilt: 0.35, i_limit: 1.5, i_band: 0.05 },
    limits: Limits { saturate: false, omega_sq_max: 10.0 },
    dt: 0.001,
};
