//! The Sweep tab's part of the browser hook: `state().study.sweep` and
//! `state().study.optimise`, and the `{"study": {"sweep": {…}, "sweep_pick":
//! k, "optimise": {…}}}` commands of `set()`.
//!
//! As the rest of the study's commands, each is a serde type that refuses
//! unknown fields, read whole and checked (with the core's own checks:
//! [`sosmc::sweep::Sweep::validate`], [`sosmc::cost::Cost::with_weights`],
//! [`sosmc::optimize::Problem::validate`]) before anything changes, so a
//! refused one changes nothing.

use super::optimise::{OptSettings, Optimiser};
use super::sweep::{Measure, SweepSettings, SweepStudy, Weights};
use crate::model::lab::{Lab, Side};
use serde::Deserialize;
use serde::de::{Deserializer, Error as _};
use serde_json::{Map, Value, json};
use sosmc::sweep::{Axis, Param};

/// A sweep's hold: none, or a parameter at a value (None: at B's own).
pub type Hold = Option<(Param, Option<f64>)>;

/// `{"sweep": {...}}`: the sweep's settings (each optional), run, cancel.
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SweepCommand {
    /// `"NAME=FROM:TO:COUNT"`.
    #[serde(deserialize_with = "axis")]
    pub x: Option<Axis>,
    #[serde(deserialize_with = "axis")]
    pub y: Option<Axis>,
    /// `"NAME=VALUE"`, `"NAME"` (B's own value) or null. Some(None): hold
    /// nothing more; Some(Some((p, None))): hold p at B's value.
    #[serde(deserialize_with = "hold")]
    pub hold: Option<Hold>,
    /// A metric key or `"cost"`.
    #[serde(deserialize_with = "measure")]
    pub metric: Option<Measure>,
    #[serde(deserialize_with = "weights")]
    pub weights: Vec<(String, f64)>,
    pub run: bool,
    pub frames: bool,
    pub cancel: bool,
}

/// `{"optimise": {...}}`: the optimiser's settings (each optional), run, stop, apply.
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct OptCommand {
    #[serde(deserialize_with = "weights")]
    pub weights: Vec<(String, f64)>,
    pub max_evals: Option<usize>,
    pub robust: Option<usize>,
    pub spread_pct: Option<f64>,
    pub seed: Option<u64>,
    pub min_zeta: Option<f64>,
    pub min_decay: Option<f64>,
    pub run: bool,
    pub frames: bool,
    pub stop: bool,
    pub apply: bool,
}

/// A text field read by the core's own parser (its refusal is the message).
fn text_of<'de, D: Deserializer<'de>, T>(
    d: D,
    parse: impl Fn(&str) -> Result<T, String>,
) -> Result<Option<T>, D::Error> {
    let s = String::deserialize(d)?;
    parse(&s).map(Some).map_err(D::Error::custom)
}

fn axis<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Axis>, D::Error> {
    text_of(d, Axis::parse)
}

fn measure<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Measure>, D::Error> {
    text_of(d, Measure::parse)
}

/// `{"rmse.x": 1, "chattering": 0.01, …}`: the weights named in [`Weights::NAMES`].
fn weights<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<(String, f64)>, D::Error> {
    let given = std::collections::BTreeMap::<String, f64>::deserialize(d)?;
    let names: Vec<&str> = Weights::NAMES.iter().map(|(n, _)| *n).collect();
    if let Some(k) = given.keys().find(|k| !names.contains(&k.as_str())) {
        return Err(D::Error::custom(format!(
            "unknown weight `{k}` (known: {})",
            names.join(", ")
        )));
    }
    Ok(given.into_iter().collect())
}

/// null, `"im"` (B's value) or `"im=2.2"`.
fn hold<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Hold>, D::Error> {
    let Some(s) = Option::<String>::deserialize(d)? else {
        return Ok(Some(None));
    };
    let s = s.trim();
    let (name, value) = match s.split_once('=') {
        Some((n, x)) => (n.trim(), Some(x.trim())),
        None => (s, None),
    };
    let p = Param::from_name(name).map_err(D::Error::custom)?;
    let value = match value {
        None => None,
        Some(x) => Some(
            x.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| D::Error::custom(format!("`{x}` is not a finite number")))?,
        ),
    };
    Ok(Some(Some((p, value))))
}

fn with_weights(mut w: Weights, given: &[(String, f64)]) -> Weights {
    for (k, v) in given {
        if let Some(x) = w.get_mut(k) {
            *x = *v;
        }
    }
    w
}

impl SweepCommand {
    /// Whether the command changes a setting.
    pub fn touches(&self) -> bool {
        self.x.is_some()
            || self.y.is_some()
            || self.hold.is_some()
            || self.metric.is_some()
            || !self.weights.is_empty()
    }

    /// The settings after this command.
    pub fn settings(&self, now: &SweepSettings) -> SweepSettings {
        SweepSettings {
            x: self.x.unwrap_or(now.x),
            y: self.y.unwrap_or(now.y),
            hold: self.hold.unwrap_or(now.hold),
            measure: self.metric.clone().unwrap_or_else(|| now.measure.clone()),
            weights: with_weights(now.weights, &self.weights),
        }
    }
}

impl OptCommand {
    /// Whether the command changes a setting.
    pub fn touches(&self) -> bool {
        !self.weights.is_empty()
            || self.max_evals.is_some()
            || self.robust.is_some()
            || self.spread_pct.is_some()
            || self.seed.is_some()
            || self.min_zeta.is_some()
            || self.min_decay.is_some()
    }

    pub fn settings(&self, now: OptSettings) -> OptSettings {
        OptSettings {
            weights: with_weights(now.weights, &self.weights),
            max_evals: self.max_evals.unwrap_or(now.max_evals),
            robust: self.robust.unwrap_or(now.robust),
            spread_pct: self.spread_pct.unwrap_or(now.spread_pct),
            seed: self.seed.unwrap_or(now.seed),
            min_zeta: self.min_zeta.unwrap_or(now.min_zeta),
            min_decay: self.min_decay.unwrap_or(now.min_decay),
        }
    }
}

fn axis_text(a: &Axis) -> String {
    format!("{}={}:{}:{}", a.param, a.from, a.to, a.count)
}

fn finite(v: f64) -> Value {
    if v.is_finite() { json!(v) } else { Value::Null }
}

/// Cells listed one by one in `state()` up to this many (beyond, the counts only).
const CELLS_LISTED: usize = 10_000;

/// `state().study.sweep`.
pub fn sweep_state(s: &SweepStudy, lab: &Lab) -> Value {
    let r = &s.runner;
    let settings = &s.settings;
    let sm = &s.summary;
    let ran = s.ran.as_ref();
    let best = ran.zip(sm.best).map(|(ran, (k, v))| {
        let c = ran.sweep.cell(k);
        json!({"cell": k, "ix": c.ix, "iy": c.iy, "value": v, "coords": c.coords, "design": c.design})
    });
    let listed = s.cells.len() <= CELLS_LISTED;
    json!({
        "running": s.running(),
        "stale": s.stale(lab),
        "done": r.done(),
        "total": r.total(),
        "rows": r.rows().len(),
        "cancelled": r.cancelled(),
        "backend": r.backend().key(),
        "workers": r.worker_count(),
        "elapsed_ms": r.elapsed() * 1e3,
        "note": r.note(),
        "settings": {
            "x": axis_text(&settings.x),
            "y": axis_text(&settings.y),
            "hold": settings.hold_value(lab.scenario(Side::B)).map(|(p, v)| format!("{p}={v}")),
            "metric": settings.measure.key(),
            "weights": settings.weights.text(),
        },
        "refused": settings.build(lab.scenario(Side::B)).err(),
        "spec": ran.map(|ran| json!({
            "x": axis_text(&ran.sweep.x),
            "y": axis_text(&ran.sweep.y),
            "hold": ran.sweep.hold.iter().map(|(p, v)| format!("{p}={v}")).collect::<Vec<_>>(),
            "from_base": ran.sweep.from_base().iter().map(|(p, v)| format!("{p}={v}")).collect::<Vec<_>>(),
            "metric": ran.measure.key(),
            "cost": ran.cost.as_ref().map(|c| c.to_string()),
        })),
        "counts": {"ok": sm.ok, "unstable": sm.unstable, "diverged": sm.diverged, "no_pair": sm.no_pair, "pending": sm.pending},
        "best": best,
        "picked": s.picked,
        "cells": listed.then(|| s.cells.iter().map(|c| c.key()).collect::<Vec<_>>()),
        "values": listed.then(|| s.cells.iter().map(|c| match c {
            super::sweep::CellState::Value(v) => finite(*v),
            _ => Value::Null,
        }).collect::<Vec<_>>()),
    })
}

/// `state().study.optimise`.
pub fn optimise_state(o: &Optimiser, lab: &Lab) -> Value {
    let presets: Map<String, Value> = o
        .preset_costs()
        .iter()
        .map(|(p, c)| {
            let inside = o.problem.as_ref().map(|pr| pr.admits(&p.design()));
            (
                p.name().to_string(),
                json!({"cost": finite(*c), "inside_region": inside}),
            )
        })
        .collect();
    let best = o.best();
    let limits = o.problem.as_ref().zip(best).map(|(p, b)| {
        p.limits_at(&b.design)
            .iter()
            .map(|l| l.key())
            .collect::<Vec<_>>()
    });
    json!({
        "running": o.running(),
        "stale": o.stale(lab),
        "backend": o.backend().key(),
        "evals": o.path.len(),
        "max_evals": o.problem.as_ref().map(|p| p.max_evals),
        "cost": o.problem.as_ref().map(|p| p.cost.to_string()),
        "robust": o.problem.as_ref().and_then(|p| p.robust),
        "best_cost": best.map(|b| finite(b.cost)),
        "best_design": best.map(|b| json!(b.design)),
        "best_limits": limits,
        "region": o.problem.as_ref().map(|p| json!({"max_pole": p.max_pole, "min_zeta": p.min_zeta, "min_decay": p.min_decay})),
        "presets": presets,
        "done": o.found.is_some(),
        "stopped": o.found.as_ref().map(|f| f.stopped),
        "runs": o.found.as_ref().map(|f| f.runs),
        "applied": o.is_applied(lab),
        "elapsed_ms": o.elapsed() * 1e3,
        "note": o.note,
        "refused": o.settings.problem(lab.scenario(Side::B)).err(),
    })
}
