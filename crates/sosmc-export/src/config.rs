//! A scenario's controller as the firmware's [`Config`]: the controller's own
//! model, the law, its gains, each channel's placed cubic as three numbers
//! (the poles are the lab's business; a firmware only needs p2, p1, p0), the
//! mixer's limits and the control period.

use sosmc::{ControllerKind, Scenario, Schedule, Sliding};
use sosmc_fw::{Config, Cubic, Design, Gains, Law, Limits, Model, PidGains, Real};

/// Why the firmware cannot run `sc`'s law, if it cannot: it has the explicit
/// SOSMC and the PID only. [`fw_config`] would hand it the nearest law it has,
/// so every caller that flies or exports asks this first.
pub fn firmware_lacks(sc: &Scenario) -> Option<String> {
    let c = &sc.controller;
    if c.kind == ControllerKind::SuperTwisting {
        return Some(
            "controller.kind: the firmware has the SOSMC and the PID; \"super-twisting\" is the lab's"
                .to_string(),
        );
    }
    if c.kind == ControllerKind::Sosmc && c.gains.sliding == Sliding::Implicit {
        return Some(
            "controller.gains.sliding: the firmware has the explicit reaching law only; \"implicit\" is the lab's"
                .to_string(),
        );
    }
    None
}

/// The firmware configuration of `sc`'s controller, in `F` (each value the
/// nearest `F` to the scenario's f64).
pub fn fw_config<F: Real>(sc: &Scenario) -> Config<F> {
    let f = F::of;
    let c = &sc.controller;
    let m = &c.model;
    let g = &c.gains;
    let cubic = |d: &sosmc::Design| {
        let k = d.cubic();
        Cubic {
            p2: f(k.p2),
            p1: f(k.p1),
            p0: f(k.p0),
        }
    };
    let p = &c.pid;
    Config {
        law: match c.kind {
            // The super-twisting has no firmware law: [`firmware_lacks`] refuses
            // it before any caller flies or writes this configuration.
            ControllerKind::Sosmc | ControllerKind::SuperTwisting => Law::Sosmc,
            ControllerKind::Pid => Law::Pid,
        },
        model: Model {
            m: f(m.m),
            l: f(m.l),
            jx: f(m.jx),
            jy: f(m.jy),
            jz: f(m.jz),
            drag: m.drag.map(f),
            g: f(m.g),
            b: f(m.b),
            k: f(m.k),
            omega_r_jr: f(m.omega_r_jr),
        },
        sosmc: Design {
            gains: Gains {
                cz: f(g.cz),
                cpsi: f(g.cpsi),
                eps: g.eps.map(f),
                n: g.n.map(f),
                boundary_layer: f(g.boundary_layer),
            },
            x_theta: cubic(&c.placement.x_theta),
            y_phi: cubic(&c.placement.y_design()),
            drag_aware: c.placement.drag_aware,
            yaw_frame: c.placement.yaw_frame,
            schedule: match c.placement.schedule {
                Schedule::Guarded => sosmc_fw::Schedule::Guarded,
                Schedule::Hover => sosmc_fw::Schedule::Hover,
            },
        },
        pid: PidGains {
            kp_xy: f(p.kp_xy),
            ki_xy: f(p.ki_xy),
            kd_xy: f(p.kd_xy),
            kp_z: f(p.kp_z),
            ki_z: f(p.ki_z),
            kd_z: f(p.kd_z),
            kp_att: f(p.kp_att),
            kd_att: f(p.kd_att),
            kp_yaw: f(p.kp_yaw),
            kd_yaw: f(p.kd_yaw),
            max_tilt: f(p.max_tilt),
            i_limit: f(p.i_limit),
            i_band: f(p.i_band),
        },
        limits: Limits {
            saturate: sc.mixer.saturate,
            omega_sq_max: f(sc.mixer.omega_sq_max),
        },
        dt: f(sc.dt),
    }
}
