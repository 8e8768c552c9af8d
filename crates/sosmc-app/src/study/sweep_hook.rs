//! The Sweep tab's part of the browser hook: `state().study.sweep` and
//! `state().study.optimise`, and the `{"study": {"sweep": {…}, "sweep_pick":
//! k, "optimise": {…}}}` commands of `set()`.
//!
//! As the rest of the study's commands, each is read whole and checked
//! (with the core's own checks: [`sosmc::sweep::Sweep::validate`],
//! [`sosmc::cost::Cost::with_weights`], [`sosmc::optimize::Problem::validate`])
//! before anything changes, so a refused one changes nothing.

use super::optimise::{OptSettings, Optimiser};
use super::sweep::{Measure, SweepSettings, SweepStudy, Weights};
use crate::lab::{Lab, Side};
use serde_json::{Map, Value, json};
use sosmc::sweep::{Axis, Param};

/// `{"sweep": {...}}`: the sweep's settings (each optional), run, cancel.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SweepCommand {
    pub x: Option<Axis>,
    pub y: Option<Axis>,
    /// Some(None): hold nothing more; Some(Some((p, None))): hold p at B's value.
    pub hold: Option<Option<(Param, Option<f64>)>>,
    pub metric: Option<Measure>,
    pub weights: Vec<(String, f64)>,
    pub run: bool,
    pub frames: bool,
    pub cancel: bool,
}

/// `{"optimise": {...}}`: the optimiser's settings (each optional), run, stop, apply.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct OptCommand {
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

const SWEEP_FIELDS: &str = "x, y, hold, metric, weights, run, frames, cancel";
const OPT_FIELDS: &str =
    "weights, max_evals, robust, spread_pct, seed, min_zeta, min_decay, run, frames, stop, apply";

fn object<'a>(v: &'a Value, what: &str, fields: &str) -> Result<&'a Map<String, Value>, String> {
    let o = v
        .as_object()
        .ok_or_else(|| format!("study.{what}: expected an object of {{{fields}}}, not {v}"))?;
    if let Some(k) = o
        .keys()
        .find(|k| !fields.split(", ").any(|f| f == k.as_str()))
    {
        return Err(format!("study.{what}.{k}: unknown field (known: {fields})"));
    }
    Ok(o)
}

fn flag(o: &Map<String, Value>, what: &str, k: &str) -> Result<bool, String> {
    match o.get(k) {
        None => Ok(false),
        Some(Value::Bool(b)) => Ok(*b),
        Some(v) => Err(format!("study.{what}.{k}: expected true or false, not {v}")),
    }
}

fn whole(o: &Map<String, Value>, what: &str, k: &str) -> Result<Option<u64>, String> {
    match o.get(k) {
        None => Ok(None),
        Some(v) => v
            .as_u64()
            .map(Some)
            .ok_or_else(|| format!("study.{what}.{k}: expected a whole number ≥ 0, not {v}")),
    }
}

fn weights(o: &Map<String, Value>, what: &str) -> Result<Vec<(String, f64)>, String> {
    let Some(v) = o.get("weights") else {
        return Ok(Vec::new());
    };
    let names: Vec<&str> = Weights::NAMES.iter().map(|(n, _)| *n).collect();
    let w = v.as_object().ok_or_else(|| {
        format!(
            "study.{what}.weights: expected an object of {{{}}} numbers, not {v}",
            names.join(", ")
        )
    })?;
    w.iter()
        .map(|(k, x)| {
            if !names.contains(&k.as_str()) {
                return Err(format!(
                    "study.{what}.weights.{k}: unknown weight (known: {})",
                    names.join(", ")
                ));
            }
            x.as_f64()
                .map(|x| (k.clone(), x))
                .ok_or_else(|| format!("study.{what}.weights.{k}: expected a number, not {x}"))
        })
        .collect()
}

/// `im` (B's value) or `im=2.2`.
fn hold(v: &Value) -> Result<Option<(Param, Option<f64>)>, String> {
    let s = match v {
        Value::Null => return Ok(None),
        Value::String(s) => s.trim(),
        _ => {
            return Err(format!(
                "study.sweep.hold: expected \"NAME\", \"NAME=VALUE\" or null, not {v}"
            ));
        }
    };
    let (name, value) = match s.split_once('=') {
        Some((n, x)) => (n.trim(), Some(x.trim())),
        None => (s, None),
    };
    let p = Param::from_name(name).map_err(|e| format!("study.sweep.hold: {e}"))?;
    let value = match value {
        None => None,
        Some(x) => Some(
            x.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| format!("study.sweep.hold: `{x}` is not a finite number"))?,
        ),
    };
    Ok(Some((p, value)))
}

pub fn parse_sweep(v: &Value) -> Result<SweepCommand, String> {
    let o = object(v, "sweep", SWEEP_FIELDS)?;
    let axis = |k: &str| -> Result<Option<Axis>, String> {
        match o.get(k) {
            None => Ok(None),
            Some(Value::String(s)) => Axis::parse(s)
                .map(Some)
                .map_err(|e| format!("study.sweep.{k}: {e}")),
            Some(v) => Err(format!(
                "study.sweep.{k}: expected \"NAME=FROM:TO:COUNT\", not {v}"
            )),
        }
    };
    Ok(SweepCommand {
        x: axis("x")?,
        y: axis("y")?,
        hold: o.get("hold").map(hold).transpose()?,
        metric: match o.get("metric") {
            None => None,
            Some(Value::String(s)) => {
                Some(Measure::parse(s).map_err(|e| format!("study.sweep.metric: {e}"))?)
            }
            Some(v) => return Err(format!("study.sweep.metric: expected a name, not {v}")),
        },
        weights: weights(o, "sweep")?,
        run: flag(o, "sweep", "run")?,
        frames: flag(o, "sweep", "frames")?,
        cancel: flag(o, "sweep", "cancel")?,
    })
}

pub fn parse_optimise(v: &Value) -> Result<OptCommand, String> {
    let o = object(v, "optimise", OPT_FIELDS)?;
    let number = |k: &str| -> Result<Option<f64>, String> {
        match o.get(k) {
            None => Ok(None),
            Some(x) => x
                .as_f64()
                .map(Some)
                .ok_or_else(|| format!("study.optimise.{k}: expected a number, not {x}")),
        }
    };
    let spread_pct = number("spread_pct")?;
    Ok(OptCommand {
        weights: weights(o, "optimise")?,
        max_evals: whole(o, "optimise", "max_evals")?.map(|n| n as usize),
        robust: whole(o, "optimise", "robust")?.map(|n| n as usize),
        spread_pct,
        seed: whole(o, "optimise", "seed")?,
        min_zeta: number("min_zeta")?,
        min_decay: number("min_decay")?,
        run: flag(o, "optimise", "run")?,
        frames: flag(o, "optimise", "frames")?,
        stop: flag(o, "optimise", "stop")?,
        apply: flag(o, "optimise", "apply")?,
    })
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
