//! `sosmc montecarlo`: presets or controllers flown on the same plants drawn
//! within ± a spread of nominal; per-run rows (CSV/JSON) and each metric's
//! distribution (a table, or JSON).

use crate::args::MonteCarloArgs;
use crate::exit::BadInput;
use crate::overrides;
use crate::study::{self, Outputs};
use sosmc::batch::{Spec, Variant};
use sosmc::montecarlo::MonteCarlo;
use sosmc::{ControllerKind, Scenario};

/// The variants flown: each `--preset` (the SOSMC with those poles), then each
/// `--controller` (that law with the scenario's own design); without either,
/// the scenario as it is.
pub fn variants(a: &MonteCarloArgs, base: &Scenario) -> Result<Vec<Variant>, BadInput> {
    let mut v: Vec<Variant> = a
        .presets
        .iter()
        .map(|p| {
            let mut sc = base.clone().with_preset(*p);
            sc.controller.kind = ControllerKind::Sosmc;
            Variant {
                name: p.name().to_string(),
                scenario: sc,
            }
        })
        .chain(a.controllers.iter().map(|k| {
            let mut sc = base.clone();
            sc.controller.kind = *k;
            Variant {
                name: k.name().to_string(),
                scenario: sc,
            }
        }))
        .collect();
    if v.is_empty() {
        v.push(Variant {
            name: base.name.clone(),
            scenario: base.clone(),
        });
    }
    for (i, x) in v.iter().enumerate() {
        if v[..i].iter().any(|y| y.name == x.name) {
            return Err(BadInput::new(format!("`{}` is given twice", x.name)));
        }
    }
    for x in &mut v {
        x.scenario = overrides::checked(x.scenario.clone())?;
    }
    Ok(v)
}

pub fn montecarlo(a: &MonteCarloArgs) -> Result<u8, BadInput> {
    let base = overrides::apply_common(overrides::load(&a.scenario)?, &a.scenario)?;
    let mut mc = MonteCarlo::new(a.runs, a.spread, a.seed, variants(a, &base)?);
    mc.wind = a.wind;
    mc.vary_noise = a.vary_noise;
    mc.motor_tau_pct = a.motor_tau_spread;
    mc.delay_spread = a.delay_spread;
    mc.sensor_noise_pct = a.sensor_noise_spread;
    mc.control_period_pct = a.control_rate_spread;
    mc.validate()
        .map_err(|(flag, msg)| BadInput::new(format!("--{flag}: {msg}")))?;
    let out = Outputs::from(&a.out);
    out.check()?;
    let names: Vec<&str> = mc.variants.iter().map(|v| v.name.as_str()).collect();
    let title = format!(
        "Monte Carlo: {} plants within ±{} % (mass, inertias, drag){}{}{}, seed {}, flown by {}",
        mc.draws,
        sosmc::scenario::readable(mc.spread_pct),
        if mc.wind > 0.0 {
            format!(", wind up to {} N", sosmc::scenario::readable(mc.wind))
        } else {
            String::new()
        },
        if mc.vary_noise {
            ", noise seed per plant"
        } else {
            ""
        },
        if mc.motor_tau_pct > 0.0 {
            format!(
                ", motor τ within ±{} % per rotor",
                sosmc::scenario::readable(mc.motor_tau_pct)
            )
        } else {
            String::new()
        } + &if mc.delay_spread > 0.0 {
            format!(
                ", delay + up to {} s",
                sosmc::scenario::readable(mc.delay_spread)
            )
        } else {
            String::new()
        } + &if mc.sensor_noise_pct > 0.0 {
            format!(
                ", sensor noise within ±{} %",
                sosmc::scenario::readable(mc.sensor_noise_pct)
            )
        } else {
            String::new()
        } + &if mc.control_period_pct > 0.0 {
            format!(
                ", control period within ±{} % (whole steps)",
                sosmc::scenario::readable(mc.control_period_pct)
            )
        } else {
            String::new()
        },
        mc.seed,
        names.join(", ")
    );
    let spec = Spec::MonteCarlo(mc);
    let ran = study::run(&spec, &out);
    study::finish(&ran, &out, &title)
}
