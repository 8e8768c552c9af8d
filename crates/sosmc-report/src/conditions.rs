//! Where the claims stop holding: the paper's scenario flown by every preset
//! through a realistic loop (a slower control rate, a computation delay,
//! motors with a lag, the reaching law discretised implicitly, the law on an
//! estimate of simulated sensors) and each
//! nominal claim judged again under each condition by the same rule.
//!
//! The ideal loop (the paper's: the control at the 1 kHz integration rate,
//! no delay, rotors that deliver any ω² at once) is where a sliding mode
//! looks best; these conditions are where a vehicle flies. The claims judged
//! here are those read from the flight's metrics (step response,
//! steady-state error, oscillation, tracking); the margins and the
//! pure-sign comparison are of the ideal loop.

use crate::study::{Summary, with_design};
use sosmc::actuation::MotorConfig;
use sosmc::batch::{Row, Spec, Variant};
use sosmc::sensing::SensorsConfig;
use sosmc::{Preset, Scenario, Sliding};

/// A condition: its name, and what it sets on a scenario.
pub struct Condition {
    pub name: &'static str,
    pub what: &'static str,
    pub apply: fn(&mut Scenario),
}

fn rate(sc: &mut Scenario, hz: f64) {
    sc.mixer.control_period = Some(1.0 / hz);
}

/// The conditions, from the paper's loop outwards.
pub fn conditions() -> Vec<Condition> {
    [
        sampled_and_late(),
        implicit_and_together(),
        estimated(),
        pure_sign(),
    ]
    .into_iter()
    .flatten()
    .collect()
}

/// The ideal loop, then one departure at a time: the law sampled slower,
/// the rotors lagging, the output late.
fn sampled_and_late() -> Vec<Condition> {
    vec![
        Condition {
            name: "ideal (the paper's)",
            what: "control at 1 kHz, no delay, instant rotors, explicit reaching law",
            apply: |_| {},
        },
        Condition {
            name: "500 Hz",
            what: "mixer.control_period = 2 ms (output held in between)",
            apply: |sc| rate(sc, 500.0),
        },
        Condition {
            name: "250 Hz",
            what: "mixer.control_period = 4 ms",
            apply: |sc| rate(sc, 250.0),
        },
        Condition {
            name: "100 Hz",
            what: "mixer.control_period = 10 ms",
            apply: |sc| rate(sc, 100.0),
        },
        Condition {
            name: "motors τ = 20 ms",
            what: "mixer.motor.tau = 0.02 (first-order lag on rotor speed)",
            apply: |sc| sc.mixer.motor = Some(MotorConfig::lag(0.02)),
        },
        Condition {
            name: "motors τ = 50 ms",
            what: "mixer.motor.tau = 0.05",
            apply: |sc| sc.mixer.motor = Some(MotorConfig::lag(0.05)),
        },
        Condition {
            name: "250 Hz, delay 1 period",
            what: "control_period 4 ms, mixer.delay = 4 ms",
            apply: |sc| {
                rate(sc, 250.0);
                sc.mixer.delay = 0.004;
            },
        },
        Condition {
            name: "250 Hz, delay 2 periods",
            what: "control_period 4 ms, mixer.delay = 8 ms",
            apply: |sc| {
                rate(sc, 250.0);
                sc.mixer.delay = 0.008;
            },
        },
    ]
}

/// The implicit reaching law, and the departures together.
fn implicit_and_together() -> Vec<Condition> {
    vec![
        Condition {
            name: "implicit reaching law",
            what: "controller.gains.sliding = implicit (the set-valued sign solved per sample)",
            apply: |sc| sc.controller.gains.sliding = Sliding::Implicit,
        },
        Condition {
            name: "250 Hz, τ = 20 ms, delay 1 period",
            what: "all three",
            apply: |sc| {
                rate(sc, 250.0);
                sc.mixer.delay = 0.004;
                sc.mixer.motor = Some(MotorConfig::lag(0.02));
            },
        },
        Condition {
            name: "250 Hz, τ = 20 ms, delay 1 period, implicit",
            what: "all three, implicit reaching law",
            apply: |sc| {
                rate(sc, 250.0);
                sc.mixer.delay = 0.004;
                sc.mixer.motor = Some(MotorConfig::lag(0.02));
                sc.controller.gains.sliding = Sliding::Implicit;
            },
        },
    ]
}

/// The law on the estimate instead of the true state.
fn estimated() -> Vec<Condition> {
    vec![
        Condition {
            name: "sensors and estimator",
            what: "sensors = defaults: the law on the Mahony + Kalman estimate of a 1 kHz IMU and 100 Hz fixes 10 ms late",
            apply: |sc| sc.sensors = Some(SensorsConfig::default()),
        },
        Condition {
            name: "sensors, 250 Hz, τ = 20 ms, delay 1 period",
            what: "the estimate through the realistic loop",
            apply: |sc| {
                sc.sensors = Some(SensorsConfig::default());
                rate(sc, 250.0);
                sc.mixer.delay = 0.004;
                sc.mixer.motor = Some(MotorConfig::lag(0.02));
            },
        },
    ]
}

/// The pure sign (Φ = 0) where it chatters: sampled, then through the
/// realistic loop.
fn pure_sign() -> Vec<Condition> {
    vec![
        Condition {
            name: "pure sign, 250 Hz",
            what: "boundary layer Φ = 0, control_period 4 ms",
            apply: |sc| {
                sc.controller.gains.boundary_layer = 0.0;
                rate(sc, 250.0);
            },
        },
        Condition {
            name: "pure sign, 250 Hz, implicit",
            what: "Φ = 0, 4 ms, implicit reaching law",
            apply: |sc| {
                sc.controller.gains.boundary_layer = 0.0;
                rate(sc, 250.0);
                sc.controller.gains.sliding = Sliding::Implicit;
            },
        },
        Condition {
            name: "pure sign, 250 Hz, τ = 20 ms, delay 1 period",
            what: "Φ = 0 through the realistic loop",
            apply: |sc| {
                sc.controller.gains.boundary_layer = 0.0;
                rate(sc, 250.0);
                sc.mixer.delay = 0.004;
                sc.mixer.motor = Some(MotorConfig::lag(0.02));
            },
        },
        Condition {
            name: "pure sign, 250 Hz, τ = 20 ms, delay 1 period, implicit",
            what: "Φ = 0 through the realistic loop, implicit reaching law",
            apply: |sc| {
                sc.controller.gains.boundary_layer = 0.0;
                rate(sc, 250.0);
                sc.mixer.delay = 0.004;
                sc.mixer.motor = Some(MotorConfig::lag(0.02));
                sc.controller.gains.sliding = Sliding::Implicit;
            },
        },
    ]
}

/// One condition's runs, every preset in [`Preset::ALL`]'s order.
#[derive(Clone, Debug)]
pub struct ConditionRuns {
    pub name: &'static str,
    pub what: &'static str,
    pub runs: Vec<Summary>,
}

/// Flies every condition on `base` through `runner`.
pub fn gather(
    base: &Scenario,
    runner: &dyn Fn(&Spec) -> Vec<Row>,
) -> Result<Vec<ConditionRuns>, String> {
    let all = conditions();
    let mut variants = Vec::new();
    for c in &all {
        for p in Preset::ALL {
            let mut sc = with_design(base, p.design());
            (c.apply)(&mut sc);
            sc.record_every = u32::MAX;
            sc.validate()
                .map_err(|e| format!("condition {}: {e}", c.name))?;
            variants.push(Variant {
                name: format!("{}/{}", c.name, p.name()),
                scenario: sc,
            });
        }
    }
    let spec = Spec::List(variants);
    let rows = runner(&spec);
    if rows.len() != spec.len() {
        return Err(format!(
            "the conditions' batch returned {} of {} runs",
            rows.len(),
            spec.len()
        ));
    }
    let n = Preset::ALL.len();
    Ok(all
        .iter()
        .enumerate()
        .map(|(i, c)| ConditionRuns {
            name: c.name,
            what: c.what,
            runs: rows[i * n..(i + 1) * n]
                .iter()
                .zip(Preset::ALL)
                .map(|(r, p)| Summary {
                    name: p.name().into(),
                    ..Summary::of(r)
                })
                .collect(),
        })
        .collect())
}
