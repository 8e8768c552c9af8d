//! Refusals for the loop's scenario fields (`mixer.control_period`,
//! `mixer.delay`, `mixer.motor`), each naming its field.

use super::{ControlUpdate, Scenario, ScenarioError, invalid, readable};
use crate::integrate::Method;
use crate::loop_config::grid::{GRID_TOL, whole_steps};
use crate::loop_config::mixer::is_active;

/// Validates the loop's fields of a scenario whose `dt` and `duration` are valid.
pub fn validate(sc: &Scenario) -> Result<(), ScenarioError> {
    let m = &sc.mixer;
    let (dt, run) = (sc.dt, sc.duration);
    if let Some(p) = m.control_period {
        let field = "mixer.control_period";
        if !(p.is_finite() && p > 0.0) {
            return Err(invalid(
                field,
                format!("must be a positive number of seconds, got {}", readable(p)),
            ));
        }
        if p < dt * (1.0 - GRID_TOL) {
            return Err(invalid(
                field,
                format!(
                    "{} s is shorter than the step dt = {} s",
                    readable(p),
                    readable(dt)
                ),
            ));
        }
        if whole_steps(p, dt).is_none() {
            return Err(invalid(
                field,
                format!(
                    "{} s is not a whole number of steps of dt = {} s ({} steps)",
                    readable(p),
                    readable(dt),
                    readable(p / dt)
                ),
            ));
        }
        if p > run {
            return Err(invalid(
                field,
                format!(
                    "{} s is longer than the run ({} s)",
                    readable(p),
                    readable(run)
                ),
            ));
        }
    }
    let d = m.delay;
    if !(d.is_finite() && d >= 0.0) {
        return Err(invalid(
            "mixer.delay",
            format!("must be a number of seconds >= 0, got {}", readable(d)),
        ));
    }
    if d > run {
        return Err(invalid(
            "mixer.delay",
            format!(
                "{} s is longer than the run ({} s)",
                readable(d),
                readable(run)
            ),
        ));
    }
    if let Some(mo) = &m.motor {
        // A per-rotor τ names the rotor: `mixer.motor.tau[i]`.
        let uniform = mo.tau.common().is_some();
        for (i, tau) in mo.tau.0.iter().enumerate() {
            if !(tau.is_finite() && *tau > 0.0) {
                let field = if uniform {
                    "mixer.motor.tau".to_string()
                } else {
                    format!("mixer.motor.tau[{i}]")
                };
                return Err(invalid(
                    &field,
                    format!(
                        "must be a time constant > 0 s, got {} (remove `motor` for instant rotors)",
                        readable(*tau)
                    ),
                ));
            }
        }
        for (name, v) in [
            ("omega_min", mo.omega_min),
            ("omega_max", mo.omega_max),
            ("slew", mo.slew),
        ] {
            if let Some(v) = v
                && !(v.is_finite() && v >= 0.0)
            {
                return Err(invalid(
                    format!("mixer.motor.{name}"),
                    format!("must be a finite number >= 0, got {}", readable(v)),
                ));
            }
        }
        if mo.slew == Some(0.0) {
            return Err(invalid(
                "mixer.motor.slew",
                "must be > 0 (a rotor that cannot change speed follows no demand)",
            ));
        }
        if let (Some(lo), Some(hi)) = (mo.omega_min, mo.omega_max)
            && lo > hi
        {
            return Err(invalid(
                "mixer.motor.omega_min",
                format!(
                    "{} rad/s is above omega_max = {} rad/s",
                    readable(lo),
                    readable(hi)
                ),
            ));
        }
        if sc.integrator == Method::Rk45 {
            return Err(invalid(
                "mixer.motor",
                "rotor dynamics are integrated with RK4 only: set integrator to \"rk4\"",
            ));
        }
    }
    let j = m.jitter;
    if j != 0.0 {
        let field = "mixer.jitter";
        if !(j.is_finite() && j > 0.0) {
            return Err(invalid(
                field,
                format!("must be a number of seconds >= 0, got {}", readable(j)),
            ));
        }
        let Some(p) = m.control_period else {
            return Err(invalid(
                field,
                "jitters the law's samples: give mixer.control_period too",
            ));
        };
        if j >= p {
            return Err(invalid(
                field,
                format!(
                    "{} s is not shorter than the control period ({} s)",
                    readable(j),
                    readable(p)
                ),
            ));
        }
    }
    if is_active(m) && sc.control_update == ControlUpdate::Stage {
        return Err(invalid(
            "control_update",
            "\"stage\" evaluates the law inside each step; with a control period, delay or motor model the law is sampled: use \"held\"",
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::loop_config::MotorConfig;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    fn refusal(f: impl FnOnce(&mut Scenario)) -> String {
        let mut sc = Scenario::default();
        f(&mut sc);
        sc.validate().expect_err("refused").to_string()
    }

    #[test]
    fn bad_loop_fields_are_refused_by_name() {
        let starts = |e: String, field: &str, what: &str| {
            assert!(
                e.starts_with(&format!("{field}: ")) && e.contains(what),
                "{e}"
            );
        };
        starts(
            refusal(|s| s.mixer.control_period = Some(1.0 / 300.0)),
            "mixer.control_period",
            "not a whole number of steps",
        );
        starts(
            refusal(|s| s.mixer.control_period = Some(5e-4)),
            "mixer.control_period",
            "shorter than the step",
        );
        starts(
            refusal(|s| s.mixer.control_period = Some(0.0)),
            "mixer.control_period",
            "positive",
        );
        starts(
            refusal(|s| s.mixer.control_period = Some(60.0)),
            "mixer.control_period",
            "longer than the run",
        );
        starts(refusal(|s| s.mixer.delay = -1e-3), "mixer.delay", ">= 0");
        starts(
            refusal(|s| s.mixer.delay = 51.0),
            "mixer.delay",
            "longer than the run",
        );
        starts(
            refusal(|s| s.mixer.motor = Some(MotorConfig::lag(0.0))),
            "mixer.motor.tau",
            "> 0",
        );
        starts(
            refusal(|s| s.mixer.motor = Some(MotorConfig::lag(-0.02))),
            "mixer.motor.tau",
            "> 0",
        );
        starts(
            refusal(|s| {
                s.mixer.motor = Some(MotorConfig {
                    omega_min: Some(3.0),
                    omega_max: Some(2.0),
                    ..MotorConfig::lag(0.02)
                })
            }),
            "mixer.motor.omega_min",
            "above omega_max",
        );
        starts(
            refusal(|s| {
                s.mixer.motor = Some(MotorConfig {
                    slew: Some(0.0),
                    ..MotorConfig::lag(0.02)
                })
            }),
            "mixer.motor.slew",
            "> 0",
        );
        starts(
            refusal(|s| {
                s.mixer.delay = 0.002;
                s.control_update = ControlUpdate::Stage;
            }),
            "control_update",
            "held",
        );
        starts(
            refusal(|s| {
                s.mixer.motor = Some(MotorConfig::lag(0.02));
                s.integrator = Method::Rk45;
            }),
            "mixer.motor",
            "RK4",
        );
    }

    #[test]
    fn a_per_rotor_tau_reads_and_its_bad_entry_is_named() {
        let sc = Scenario::from_json(r#"{"mixer": {"motor": {"tau": [0.02, 0.03, 0.02, 0.03]}}}"#)
            .expect("valid");
        assert_eq!(
            sc.mixer.motor.map(|m| m.tau),
            Some(crate::loop_config::Tau([0.02, 0.03, 0.02, 0.03]))
        );
        let e = Scenario::from_json(r#"{"mixer": {"motor": {"tau": [0.02, -0.03, 0.02, 0.03]}}}"#)
            .expect_err("negative")
            .to_string();
        assert!(
            e.starts_with("mixer.motor.tau[1]: ") && e.contains("> 0"),
            "{e}"
        );
        let e = Scenario::from_json(r#"{"mixer": {"motor": {"tau": [0.02, 0.03]}}}"#)
            .expect_err("two")
            .to_string();
        assert!(
            e.starts_with("mixer.motor.tau") && e.contains("4 time constants"),
            "{e}"
        );
        let e = Scenario::from_json(r#"{"mixer": {"motor": {"tau": 0.02, "taus": 1}}}"#)
            .expect_err("unknown field")
            .to_string();
        assert!(e.contains("taus"), "{e}");
    }

    #[test]
    fn the_fields_read_from_json_and_a_missing_tau_is_named() {
        let sc = Scenario::from_json(
            r#"{"mixer": {"control_period": 0.004, "delay": 0.002, "motor": {"tau": 0.02, "omega_max": 3}}}"#,
        )
        .expect("valid");
        assert_eq!(sc.mixer.control_period, Some(0.004));
        assert_eq!(sc.mixer.delay, 0.002);
        assert_eq!(
            sc.mixer.motor,
            Some(MotorConfig {
                omega_max: Some(3.0),
                ..MotorConfig::lag(0.02)
            })
        );
        let e = Scenario::from_json(r#"{"mixer": {"motor": {"omega_max": 3}}}"#)
            .expect_err("no tau")
            .to_string();
        assert!(e.starts_with("mixer.motor") && e.contains("tau"), "{e}");
        // The paper's file writes none of them.
        let text = Scenario::default().to_json_pretty();
        for f in ["control_period", "delay", "motor"] {
            assert!(!text.contains(f), "{f} in {text}");
        }
    }
}
