//! The firmware's one object: a configured law, its integrals, and the last
//! safe output it holds when an input or a result is not finite.
//!
//! `step` never panics and never allocates: on a non-finite input (a NaN from a
//! failed estimator, an infinity) it returns [`status::INPUT_NOT_FINITE`] with the
//! last safe output, and the PID's integrals do not move; when finite inputs give
//! a non-finite command (an overflow at absurd but finite values) it returns
//! [`status::OUTPUT_NOT_FINITE`], likewise held. Before the first good step the
//! held output is all zeros (motors off). Rotor commands are always clamped to
//! [0, ω²max], whatever the law asks.

use core::ffi::CStr;

use crate::mixer::{Limits, inputs_from_omega_sq, omega_sq};
use crate::model::{Derived, Model, Trig};
use crate::pid::{self, PidGains};
use crate::real::Real;
use crate::sosmc::{self, COS_GUARD, Cubic, Design, Reference};

/// Bits of the status word `step` returns (0: a fresh command, nothing to note).
pub mod status {
    /// A state or reference value was NaN or infinite: the last safe output is held.
    pub const INPUT_NOT_FINITE: u32 = 1;
    /// The law gave a non-finite command from finite inputs: the last safe output is held.
    pub const OUTPUT_NOT_FINITE: u32 = 2;
    /// Some ω² demand is negative: real rotors cannot produce the command u.
    pub const UNREALISABLE: u32 = 4;
    /// Some rotor command was clamped at 0 or at ω²max.
    pub const SATURATED: u32 = 8;
    /// cos φ·cos θ is below 0.1: the law runs on its tilt guard.
    pub const TILT_GUARD: u32 = 16;
    /// The controller has no valid configuration (C ABI: never initialised, or
    /// initialised with a refused one): the output is zeros.
    pub const NOT_READY: u32 = 32;
    /// Either bit that means the output is the held one.
    pub const HELD: u32 = INPUT_NOT_FINITE | OUTPUT_NOT_FINITE;
}

/// Which law flies.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Law {
    Sosmc,
    Pid,
}

/// Everything a firmware needs: what `sosmc export` writes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Config<F> {
    pub law: Law,
    /// The controller's model of the quadrotor.
    pub model: Model<F>,
    pub sosmc: Design<F>,
    pub pid: PidGains<F>,
    pub limits: Limits<F>,
    /// The control period, s (what the PID's integrals advance by per step).
    pub dt: F,
}

impl<F: Real> Config<F> {
    /// The paper's run (the core's `Scenario::default()`): SOSMC, (λ + 2)³, 1 kHz.
    pub fn paper() -> Self {
        Self {
            law: Law::Sosmc,
            model: Model::paper(),
            sosmc: Design::paper(),
            pid: PidGains::lab_default(),
            limits: Limits {
                saturate: false,
                omega_sq_max: F::of(10.0),
            },
            dt: F::of(0.001),
        }
    }
}

/// A refused configuration: which field, and what it must be.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ConfigError {
    /// The field, as the C header and the export name it (`model.m`); a C
    /// string, so the C ABI hands it out as it is.
    pub field: &'static CStr,
    pub problem: &'static str,
    /// A number for the C ABI (its position in [`Config::validate`]'s checks, from 1).
    pub code: u32,
}

impl<F: Real> Config<F> {
    /// Refuses what the law cannot run with: model quantities must be finite and
    /// positive (drag, Ωr·Jr finite), gains finite, Φ ≥ 0, PID gains ≥ 0 and
    /// max_tilt in (0, 1.4) rad, ω²max > 0, dt > 0. Unstable poles are not
    /// refused here (`sosmc export` refuses them unless forced).
    pub fn validate(&self) -> Result<(), ConfigError> {
        let mut code = 0u32;
        let mut check = |ok: bool, field: &'static CStr, problem: &'static str| {
            code += 1;
            if ok {
                Ok(())
            } else {
                Err(ConfigError {
                    field,
                    problem,
                    code,
                })
            }
        };
        let pos = |v: F| v.is_finite() && v > F::ZERO;
        let fin = |v: F| v.is_finite();
        let nonneg = |v: F| v.is_finite() && v >= F::ZERO;
        const POS: &str = "must be finite and > 0";
        const FIN: &str = "must be finite";
        const NONNEG: &str = "must be finite and >= 0";
        let m = &self.model;
        check(pos(m.m), c"model.m", POS)?;
        check(pos(m.l), c"model.l", POS)?;
        check(pos(m.jx), c"model.jx", POS)?;
        check(pos(m.jy), c"model.jy", POS)?;
        check(pos(m.jz), c"model.jz", POS)?;
        check(m.drag.iter().all(|v| fin(*v)), c"model.drag", FIN)?;
        check(pos(m.g), c"model.g", POS)?;
        check(pos(m.b), c"model.b", POS)?;
        check(pos(m.k), c"model.k", POS)?;
        check(fin(m.omega_r_jr), c"model.omega_r_jr", FIN)?;
        let g = &self.sosmc.gains;
        check(fin(g.cz), c"sosmc.cz", FIN)?;
        check(fin(g.cpsi), c"sosmc.cpsi", FIN)?;
        check(g.eps.iter().all(|v| fin(*v)), c"sosmc.eps", FIN)?;
        check(g.n.iter().all(|v| fin(*v)), c"sosmc.n", FIN)?;
        check(nonneg(g.boundary_layer), c"sosmc.boundary_layer", NONNEG)?;
        let cubic = |c: &Cubic<F>| fin(c.p2) && fin(c.p1) && fin(c.p0);
        check(cubic(&self.sosmc.x_theta), c"sosmc.x_theta", FIN)?;
        check(cubic(&self.sosmc.y_phi), c"sosmc.y_phi", FIN)?;
        let p = &self.pid;
        let all = [
            p.kp_xy, p.ki_xy, p.kd_xy, p.kp_z, p.ki_z, p.kd_z, p.kp_att, p.kd_att, p.kp_yaw,
            p.kd_yaw, p.i_limit, p.i_band,
        ];
        check(all.iter().all(|v| nonneg(*v)), c"pid", NONNEG)?;
        check(
            p.max_tilt > F::ZERO && p.max_tilt < F::of(1.4),
            c"pid.max_tilt",
            "must be in (0, 1.4) rad",
        )?;
        check(
            self.limits.omega_sq_max > F::ZERO,
            c"limits.omega_sq_max",
            "must be > 0",
        )?;
        check(pos(self.dt), c"dt", POS)?;
        Ok(())
    }
}

/// One step's inputs: the measured state `[φ, φ̇, θ, θ̇, ψ, ψ̇, x, ẋ, y, ẏ, z, ż]`
/// and the setpoint with its derivatives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Input<F> {
    pub x: [F; 12],
    pub r: Reference<F>,
}

/// One step's outputs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Output<F> {
    /// The commanded u1…u4 (thrust N, then the three moment inputs).
    pub u: [F; 4],
    /// The ω² demand M⁻¹u of the four rotors, before any clamp.
    pub omega_sq: [F; 4],
    /// What to send to the rotors: ω² clamped to [0, ω²max].
    pub rotor: [F; 4],
    /// The u the plant receives: `u`, or M·`rotor` when the limits saturate.
    pub u_applied: [F; 4],
    /// Sliding variables s1…s4 (zeros for the PID).
    pub s: [F; 4],
    /// [`status`] bits.
    pub status: u32,
}

impl<F: Real> Output<F> {
    fn zero(status: u32) -> Self {
        let z = [F::ZERO; 4];
        Self {
            u: z,
            omega_sq: z,
            rotor: z,
            u_applied: z,
            s: z,
            status,
        }
    }
}

/// A configured controller.
#[derive(Clone, Copy, Debug)]
pub struct Controller<F> {
    cfg: Config<F>,
    derived: Derived<F>,
    /// 1/Φ, or 0 for Φ = 0 (sign).
    inv_bl: F,
    /// ∫e_x, ∫e_y, ∫e_z of the PID.
    integral: [F; 3],
    last: Output<F>,
}

impl<F: Real> Controller<F> {
    pub fn new(cfg: Config<F>) -> Result<Self, ConfigError> {
        cfg.validate()?;
        let bl = cfg.sosmc.gains.boundary_layer;
        Ok(Self {
            cfg,
            derived: cfg.model.derived(),
            inv_bl: if bl > F::ZERO { F::ONE / bl } else { F::ZERO },
            integral: [F::ZERO; 3],
            last: Output::zero(0),
        })
    }

    pub fn config(&self) -> &Config<F> {
        &self.cfg
    }

    /// Back to the state after `new`: integrals at zero, held output zeros.
    pub fn reset(&mut self) {
        self.integral = [F::ZERO; 3];
        self.last = Output::zero(0);
    }

    /// The command for one control period (advances the PID's integrals by dt).
    pub fn step(&mut self, inp: &Input<F>) -> Output<F> {
        let finite = inp.x.iter().all(|v| v.is_finite())
            && inp.r.pos.iter().all(|v| v.is_finite())
            && inp.r.vel.iter().all(|v| v.is_finite())
            && inp.r.acc.iter().all(|v| v.is_finite());
        if !finite {
            return self.held(status::INPUT_NOT_FINITE);
        }
        let t = Trig::of(&inp.x);
        let (u, s, rate) = match self.cfg.law {
            Law::Sosmc => {
                let o = sosmc::evaluate(
                    &self.derived,
                    &self.cfg.sosmc,
                    self.inv_bl,
                    &inp.x,
                    &t,
                    &inp.r,
                );
                (o.u, o.s, None)
            }
            Law::Pid => {
                let e = pid::evaluate(
                    &self.cfg.model,
                    &self.cfg.pid,
                    &self.integral,
                    &inp.x,
                    &t,
                    &inp.r,
                );
                (e.u, [F::ZERO; 4], Some(e.rate))
            }
        };
        let Some(mut out) = self.mix(u, s) else {
            return self.held(status::OUTPUT_NOT_FINITE);
        };
        if t.cphi * t.ctheta < F::of(COS_GUARD) {
            out.status |= status::TILT_GUARD;
        }
        if let Some(rate) = rate {
            let lim = self.cfg.pid.i_limit;
            for (i, r) in self.integral.iter_mut().zip(rate) {
                *i = (*i + r * self.cfg.dt).clamp_to(-lim, lim);
            }
        }
        self.last = out;
        out
    }

    /// The mixer and the limits; None when anything is not finite.
    fn mix(&self, u: [F; 4], s: [F; 4]) -> Option<Output<F>> {
        let m = &self.cfg.model;
        let w = omega_sq(m.b, m.k, &u);
        let max = self.cfg.limits.omega_sq_max;
        let rotor = w.map(|v| v.clamp_to(F::ZERO, max));
        let u_applied = if self.cfg.limits.saturate {
            inputs_from_omega_sq(m.b, m.k, &rotor)
        } else {
            u
        };
        let ok = u
            .iter()
            .chain(&w)
            .chain(&u_applied)
            .chain(&s)
            .all(|v| v.is_finite());
        if !ok {
            return None;
        }
        let mut status = 0;
        if w.iter().any(|v| *v < F::ZERO) {
            status |= status::UNREALISABLE;
        }
        if w.iter().zip(&rotor).any(|(a, b)| a != b) {
            status |= status::SATURATED;
        }
        Some(Output {
            u,
            omega_sq: w,
            rotor,
            u_applied,
            s,
            status,
        })
    }

    fn held(&self, why: u32) -> Output<F> {
        Output {
            status: why,
            ..self.last
        }
    }
}
