//! Builds the scenario of a command: the `--scenario` file (or the paper's
//! default), then the command-line flags on top of it, then validation.
//!
//! Flags override the file because they are applied after it; each flag sets
//! exactly one scenario field, so anything a flag does a file can do too:
//!
//! | flag        | scenario field                                    |
//! |-------------|---------------------------------------------------|
//! | `--controller` | `controller.kind`                              |
//! | `--preset`  | `controller.placement.x_theta`, `y_phi = null`    |
//! | `--poles`   | `controller.placement.x_theta`, `y_phi = null`    |
//! | `--poles-y` | `controller.placement.y_phi`                      |
//! | `--shape`   | `controller.placement.x_theta` (that shape at the design's ω0 or `--omega0`), `y_phi = null` |
//! | `--omega0`  | `controller.placement.x_theta` and `y_phi`, re-timed |
//! | `--phi`     | `controller.gains.boundary_layer`                 |
//! | `--sliding` | `controller.gains.sliding`                        |
//! | `--dt`      | `dt`                                              |
//! | `--every`   | `record_every`                                    |
//! | `--control-rate` | `mixer.control_period` = 1/HZ                |
//! | `--delay`   | `mixer.delay`                                     |
//! | `--jitter`  | `mixer.jitter`                                    |
//! | `--motor-tau` | `mixer.motor.tau`, the same for all four rotors (a lag without limits if the file has no motor) |
//! | `--motor-omega-min`, `--motor-omega-max`, `--motor-slew` | `mixer.motor.omega_min`, `.omega_max`, `.slew` |
//! | `--estimator` | `sensors` (`ideal`: none; `kalman`: the file's, or the defaults) |

use crate::args::{DesignArgs, Estimator, LoopArgs, ScenarioArgs};
use crate::exit::BadInput;
use sosmc::{Design, Scenario};

/// The file's scenario, or [`Scenario::default`] (the paper's run) without `--scenario`.
/// The scenario file (or the paper's), with `--reference CSV` applied.
pub fn load(args: &ScenarioArgs) -> Result<Scenario, BadInput> {
    apply_reference(load_file(args)?, args)
}

fn load_file(args: &ScenarioArgs) -> Result<Scenario, BadInput> {
    let Some(path) = &args.scenario else {
        return Ok(Scenario::default());
    };
    let text = std::fs::read_to_string(path).map_err(|e| {
        BadInput::new(format!(
            "cannot read scenario file `{}`: {e}",
            path.display()
        ))
    })?;
    Scenario::from_json(&text)
        .map_err(|e| BadInput::new(format!("scenario file `{}`: {e}", path.display())))
}

/// Reads `--reference CSV` into `reference.path` (after the scenario file).
fn apply_reference(mut sc: Scenario, args: &ScenarioArgs) -> Result<Scenario, BadInput> {
    if let Some(path) = &args.reference {
        let text = std::fs::read_to_string(path)
            .map_err(|e| BadInput::new(format!("reference file `{}`: {e}", path.display())))?;
        let samples = sosmc::path::parse_csv(&text)
            .map_err(|e| BadInput::new(format!("reference file `{}`: {e}", path.display())))?;
        sc.reference.path = Some(sosmc::path::Path::Samples(samples));
    }
    Ok(sc)
}

/// Applies `--phi`, `--sliding`, `--dt` and the loop's flags ([`apply_loop`]).
pub fn apply_common(mut sc: Scenario, args: &ScenarioArgs) -> Result<Scenario, BadInput> {
    if let Some(phi) = args.phi {
        sc.controller.gains.boundary_layer = phi;
    }
    if let Some(form) = args.sliding {
        sc.controller.gains.sliding = form;
    }
    if let Some(dt) = args.dt {
        sc.dt = dt;
    }
    apply_loop(sc, &args.actuation)
}

/// Applies `--control-rate`, `--delay`, `--motor-tau` and the motor's limits
/// (after `--dt`, which the rate must divide).
pub fn apply_loop(mut sc: Scenario, a: &LoopArgs) -> Result<Scenario, BadInput> {
    use sosmc::actuation::{MotorConfig, timing::whole_steps};
    if let Some(hz) = a.control_rate {
        let period = 1.0 / hz;
        if whole_steps(period, sc.dt).is_none() {
            return Err(BadInput::new(format!(
                "--control-rate {hz}: its period {period} s is not a whole number (≥ 1) of steps of dt = {} s (the rate must divide 1/dt = {} Hz)",
                sc.dt,
                1.0 / sc.dt
            )));
        }
        sc.mixer.control_period = Some(period);
    }
    if let Some(d) = a.delay {
        sc.mixer.delay = d;
    }
    if let Some(j) = a.jitter {
        sc.mixer.jitter = j;
    }
    if let Some(tau) = a.motor_tau {
        sc.mixer.motor = Some(match sc.mixer.motor {
            Some(m) => MotorConfig {
                tau: tau.into(),
                ..m
            },
            None => MotorConfig::lag(tau),
        });
    }
    let limits = [
        ("--motor-omega-min", a.motor_omega_min),
        ("--motor-omega-max", a.motor_omega_max),
        ("--motor-slew", a.motor_slew),
    ];
    if let Some((flag, _)) = limits.iter().find(|(_, v)| v.is_some()) {
        let Some(m) = sc.mixer.motor.as_mut() else {
            return Err(BadInput::new(format!(
                "{flag} limits the motors, and there are none: give --motor-tau S (or mixer.motor in the scenario)"
            )));
        };
        if let Some(v) = a.motor_omega_min {
            m.omega_min = Some(v);
        }
        if let Some(v) = a.motor_omega_max {
            m.omega_max = Some(v);
        }
        if let Some(v) = a.motor_slew {
            m.slew = Some(v);
        }
    }
    match a.estimator {
        Some(Estimator::Ideal) => sc.sensors = None,
        Some(Estimator::Kalman) => {
            sc.sensors.get_or_insert_with(Default::default);
        }
        None => {}
    }
    Ok(sc)
}

/// Sets both channels to one design, y–φ linked to x–θ (as `--preset` and `--poles` do).
pub fn with_design(mut sc: Scenario, d: Design) -> Scenario {
    sc.controller.placement.x_theta = d;
    sc.controller.placement.y_phi = None;
    sc
}

/// Applies `--controller`, `--preset`, then `--poles`, then `--poles-y`, then
/// `--shape` and `--omega0` (which can be refused: a design that is not
/// Hurwitz has no speed to keep or change).
pub fn apply_design(sc: Scenario, args: &DesignArgs) -> Result<Scenario, BadInput> {
    use sosmc::control::shape::{omega0, retime};
    let mut sc = apply_poles(sc, args);
    let pl = &mut sc.controller.placement;
    if let Some(shape) = args.shape {
        let w = match args.omega0 {
            Some(w) => w,
            None => omega0(&pl.x_theta.cubic()),
        };
        pl.x_theta = shape
            .at(w)
            .map_err(|e| BadInput::new(format!("--shape {}: {e}", shape.name())))?;
        pl.y_phi = None;
    } else if let Some(w) = args.omega0 {
        let bad = |e: String| BadInput::new(format!("--omega0 {w}: {e}"));
        pl.x_theta = retime(&pl.x_theta, w).map_err(bad)?;
        if let Some(y) = pl.y_phi {
            pl.y_phi = Some(retime(&y, w).map_err(bad)?);
        }
    }
    Ok(sc)
}

fn apply_poles(mut sc: Scenario, args: &DesignArgs) -> Scenario {
    // `firmware` keeps the scenario's law (the firmware runs it).
    if let Some(crate::firmware::ControllerChoice::Lab(k)) = args.controller {
        sc.controller.kind = k;
    }
    if let Some(p) = args.preset {
        sc = sc.with_preset(p);
    }
    if let Some(p) = &args.poles {
        sc = with_design(sc, p.design);
    }
    if let Some(p) = &args.poles_y {
        sc.controller.placement.y_phi = Some(p.design);
    }
    sc
}

/// Says on stderr that a linearised analysis (`poles`, `margins`) is of the
/// ideal loop: the control period, delay and motors are not in it.
pub fn warn_linearised(sc: &Scenario) {
    if sosmc::actuation::is_active(&sc.mixer) {
        crate::exit::warn(
            "warning: the linearised loop is the ideal one: mixer.control_period, mixer.delay and mixer.motor are not in it",
        );
    }
}

/// Re-validates after the flags: a flag can make a valid file invalid
/// (e.g. `--dt 1e-9` asks for more steps than the core allows).
pub fn checked(sc: Scenario) -> Result<Scenario, BadInput> {
    sc.validate()
        .map_err(|e| BadInput::new(format!("scenario after command-line flags: {e}")))?;
    Ok(sc)
}

/// The whole chain for a command with one design.
pub fn scenario(
    args: &ScenarioArgs,
    design: &DesignArgs,
    every: Option<u32>,
) -> Result<Scenario, BadInput> {
    let mut sc = apply_design(apply_common(load(args)?, args)?, design)?;
    if let Some(n) = every {
        sc.record_every = n;
    }
    checked(sc)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::args::PoleSet;
    use sosmc::Preset;

    fn no_files() -> ScenarioArgs {
        ScenarioArgs {
            scenario: None,
            phi: None,
            sliding: None,
            dt: None,
            reference: None,
            actuation: LoopArgs::default(),
        }
    }

    #[test]
    fn without_flags_the_default_is_the_shipped_paper_file() {
        let file =
            Scenario::from_json(sosmc::PAPER_SCENARIO_JSON).expect("the shipped file is valid");
        let design = DesignArgs {
            controller: None,
            preset: None,
            poles: None,
            poles_y: None,
            shape: None,
            omega0: None,
        };
        assert_eq!(scenario(&no_files(), &design, None).ok(), Some(file));
    }

    #[test]
    fn each_flag_sets_its_field() {
        let args = ScenarioArgs {
            phi: Some(0.0),
            sliding: Some(sosmc::Sliding::Implicit),
            dt: Some(0.002),
            ..no_files()
        };
        let design = DesignArgs {
            controller: None,
            preset: Some(Preset::S33),
            poles: None,
            poles_y: Some(PoleSet {
                text: "-1,-2,-3".into(),
                design: Design::RealPoles([-1.0, -2.0, -3.0]),
            }),
            shape: None,
            omega0: None,
        };
        let sc = scenario(&args, &design, Some(7)).expect("valid flags");
        assert_eq!(sc.controller.gains.boundary_layer, 0.0);
        assert_eq!(sc.controller.gains.sliding, sosmc::Sliding::Implicit);
        assert_eq!(sc.dt, 0.002);
        assert_eq!(sc.record_every, 7);
        assert_eq!(sc.controller.placement.x_theta, Preset::S33.design());
        assert_eq!(
            sc.controller.placement.y_phi,
            Some(Design::RealPoles([-1.0, -2.0, -3.0]))
        );
    }

    #[test]
    fn shape_and_speed_flags() {
        use sosmc::control::shape::{ShapeName, omega0};
        let mut design = DesignArgs {
            controller: None,
            preset: Some(Preset::S33),
            poles: None,
            poles_y: None,
            shape: None,
            omega0: Some(omega0(&Preset::S33.design().cubic())),
        };
        // Re-timed to its own speed: the very same design.
        let sc = scenario(&no_files(), &design, None).expect("valid");
        assert_eq!(sc.controller.placement.x_theta, Preset::S33.design());
        design.omega0 = Some(2.0);
        let c = scenario(&no_files(), &design, None)
            .expect("valid")
            .controller
            .placement
            .x_theta
            .cubic();
        assert!((omega0(&c) - 2.0).abs() < 1e-12);
        design.preset = None;
        design.shape = Some(ShapeName::Itae);
        let c = scenario(&no_files(), &design, None)
            .expect("valid")
            .controller
            .placement
            .x_theta
            .cubic();
        assert_eq!((c.p2, c.p1, c.p0), (3.5, 8.6, 8.0));
        // A design that is not Hurwitz has no speed.
        design.shape = None;
        design.poles = Some(PoleSet {
            text: "1,-2,-3".into(),
            design: Design::RealPoles([1.0, -2.0, -3.0]),
        });
        let e = scenario(&no_files(), &design, None).expect_err("no speed");
        assert!(
            e.0.contains("--omega0") && e.0.contains("not Hurwitz"),
            "{}",
            e.0
        );
    }

    #[test]
    fn poles_link_the_y_channel() {
        let mut sc = Scenario::default();
        sc.controller.placement.y_phi = Some(Preset::Eq19.design());
        let d = Design::RealPoles([-3.0, -3.0, -3.0]);
        let sc = with_design(sc, d);
        assert_eq!(sc.controller.placement.y_design(), d);
    }

    #[test]
    fn loop_flags_set_their_fields_and_refuse_what_cannot_run() {
        let with = |a: LoopArgs| {
            apply_common(
                Scenario::default(),
                &ScenarioArgs {
                    actuation: a,
                    ..no_files()
                },
            )
        };
        let sc = with(LoopArgs {
            control_rate: Some(250.0),
            delay: Some(0.002),
            motor_tau: Some(0.02),
            motor_slew: Some(400.0),
            ..Default::default()
        })
        .expect("valid flags");
        assert_eq!(sc.mixer.control_period, Some(0.004));
        assert_eq!(sc.mixer.delay, 0.002);
        let m = sc.mixer.motor.expect("a motor");
        assert_eq!(
            (m.tau, m.slew, m.omega_max),
            (0.02.into(), Some(400.0), None)
        );
        let e = with(LoopArgs {
            control_rate: Some(300.0),
            ..Default::default()
        })
        .expect_err("not whole steps");
        assert!(
            e.0.starts_with("--control-rate 300:") && e.0.contains("whole number"),
            "{}",
            e.0
        );
        let e = with(LoopArgs {
            motor_omega_max: Some(3.0),
            ..Default::default()
        })
        .expect_err("no motor");
        assert!(
            e.0.contains("--motor-omega-max") && e.0.contains("--motor-tau"),
            "{}",
            e.0
        );
        // min > max passes the flags and is refused by the scenario, by field.
        let sc = with(LoopArgs {
            motor_tau: Some(0.02),
            motor_omega_min: Some(5.0),
            motor_omega_max: Some(3.0),
            ..Default::default()
        })
        .expect("flags apply");
        let e = checked(sc).expect_err("min > max");
        assert!(e.0.contains("mixer.motor.omega_min"), "{}", e.0);
    }

    #[test]
    fn a_flag_that_breaks_the_scenario_is_refused() {
        let args = ScenarioArgs {
            dt: Some(1e-9),
            ..no_files()
        };
        let design = DesignArgs {
            controller: None,
            preset: None,
            poles: None,
            poles_y: None,
            shape: None,
            omega0: None,
        };
        let err = scenario(&args, &design, None).expect_err("too many steps");
        assert!(err.0.contains("dt"), "{}", err.0);
    }
}
