//! The study's part of the browser hook: `state()`'s `"study"` object and the
//! `{"study": {...}}` commands of `set()`.
//!
//! A command is read whole and checked before anything changes, so a refused
//! one (an unknown field, a number out of range, a run that is not in the
//! study) changes nothing, like a refused scenario change.

use super::{CentreTab, MAX_DRAWS, MAX_WIND, Robustness, Settings};
use crate::lab::Lab;
use serde_json::{Map, Value, json};

/// What a `{"study": {...}}` change asks for. Fields left out change nothing.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Command {
    pub tab: Option<CentreTab>,
    pub draws: Option<usize>,
    pub spread_pct: Option<f64>,
    pub seed: Option<u64>,
    pub wind: Option<f64>,
    /// Start a study with the settings (after the fields above are applied).
    pub run: bool,
    /// Run it on the frame backend even where threads or workers exist.
    pub frames: bool,
    pub cancel: bool,
    /// Load run k into the 3D view and plots.
    pub load: Option<usize>,
    /// Leave a loaded run for the nominal scenarios.
    pub back: bool,
    /// The Sweep tab's grid: settings, run, cancel.
    pub sweep: Option<super::sweep_hook::SweepCommand>,
    /// Give B the design of cell k of the sweep shown.
    pub sweep_pick: Option<usize>,
    /// The optimiser: settings, run, stop, apply to B.
    pub optimise: Option<super::sweep_hook::OptCommand>,
    /// "Reproduce the paper": start (natively into a named folder), cancel.
    pub reproduce: Option<super::reproduce::Command>,
}

const FIELDS: &str = "tab, draws, spread_pct, seed, wind, run, frames, cancel, load, back, sweep, sweep_pick, optimise, reproduce";

fn flag(o: &Map<String, Value>, k: &str) -> Result<bool, String> {
    match o.get(k) {
        None => Ok(false),
        Some(Value::Bool(b)) => Ok(*b),
        Some(v) => Err(format!("study.{k}: expected true or false, not {v}")),
    }
}

fn count(v: &Value, k: &str, lo: u64, hi: u64) -> Result<u64, String> {
    match v.as_u64() {
        Some(n) if (lo..=hi).contains(&n) => Ok(n),
        _ => Err(format!(
            "study.{k}: expected a whole number in {lo}..={hi}, not {v}"
        )),
    }
}

fn real(v: &Value, k: &str, lo: f64, hi: f64) -> Result<f64, String> {
    match v.as_f64() {
        Some(x) if x.is_finite() && (lo..=hi).contains(&x) => Ok(x),
        _ => Err(format!(
            "study.{k}: expected a number in {lo}..={hi}, not {v}"
        )),
    }
}

/// Reads a command; an unknown field or a value out of range is refused.
pub fn parse(v: &Value) -> Result<Command, String> {
    let o = v
        .as_object()
        .ok_or_else(|| format!("study: expected an object of {{{FIELDS}}}, not {v}"))?;
    if let Some(k) = o
        .keys()
        .find(|k| !FIELDS.split(", ").any(|f| f == k.as_str()))
    {
        return Err(format!("study.{k}: unknown field (known: {FIELDS})"));
    }
    let mut c = Command {
        run: flag(o, "run")?,
        frames: flag(o, "frames")?,
        cancel: flag(o, "cancel")?,
        back: flag(o, "back")?,
        ..Command::default()
    };
    if let Some(t) = o.get("tab") {
        let name = t.as_str().unwrap_or_default();
        c.tab = Some(CentreTab::from_key(name).ok_or_else(|| {
            format!("study.tab: expected \"view3d\", \"robustness\" or \"sweep\", not {t}")
        })?);
    }
    if let Some(x) = o.get("draws") {
        c.draws = Some(count(x, "draws", 1, MAX_DRAWS as u64)? as usize);
    }
    if let Some(x) = o.get("seed") {
        c.seed = Some(count(x, "seed", 0, u64::MAX)?);
    }
    if let Some(x) = o.get("spread_pct") {
        c.spread_pct = Some(real(
            x,
            "spread_pct",
            0.0,
            sosmc::montecarlo::MAX_SPREAD_PCT,
        )?);
    }
    if let Some(x) = o.get("wind") {
        c.wind = Some(real(x, "wind", 0.0, MAX_WIND)?);
    }
    if let Some(x) = o.get("load") {
        c.load = Some(count(x, "load", 0, u64::MAX)? as usize);
    }
    if let Some(x) = o.get("sweep") {
        c.sweep = Some(super::sweep_hook::parse_sweep(x)?);
    }
    if let Some(x) = o.get("sweep_pick") {
        c.sweep_pick = Some(count(x, "sweep_pick", 0, u64::MAX)? as usize);
    }
    if let Some(x) = o.get("optimise") {
        c.optimise = Some(super::sweep_hook::parse_optimise(x)?);
    }
    if let Some(x) = o.get("reproduce") {
        c.reproduce = Some(super::reproduce::parse(x)?);
    }
    Ok(c)
}

impl Command {
    /// The settings after this command.
    pub fn settings(&self, now: Settings) -> Settings {
        Settings {
            draws: self.draws.unwrap_or(now.draws),
            spread_pct: self.spread_pct.unwrap_or(now.spread_pct),
            seed: self.seed.unwrap_or(now.seed),
            wind: self.wind.unwrap_or(now.wind),
        }
    }

    /// Refuses a `load` past the end of the study it would load from (the
    /// new one when the command also runs).
    pub fn check(&self, study: &Robustness) -> Result<(), String> {
        let Some(k) = self.load else {
            return Ok(());
        };
        let len = if self.run {
            self.settings(study.settings).draws * super::GROUPS.len()
        } else {
            match &study.ran {
                Some(r) => r.spec.len(),
                None => return Err("study.load: no study has run yet".into()),
            }
        };
        if k >= len {
            return Err(format!(
                "study.load: run {k} is not in the study (it has runs 0…{})",
                len.saturating_sub(1)
            ));
        }
        Ok(())
    }
}

/// `state()`'s `"study"` object: the Robustness study's fields, the
/// Sweep tab's under `sweep` and `optimise`, and the report's under `reproduce`.
pub fn state(
    study: &Robustness,
    sweep: &super::sweep::SweepStudy,
    opt: &super::optimise::Optimiser,
    repro: &super::reproduce::Reproduce,
    tab: CentreTab,
    lab: &Lab,
) -> Value {
    let r = &study.runner;
    let settings = |s: &Settings| json!({"draws": s.draws, "spread_pct": s.spread_pct, "seed": s.seed, "wind": s.wind});
    json!({
        "tab": tab.key(),
        "running": study.running(),
        "done": r.done(),
        "total": r.total(),
        "rows": r.rows().len(),
        "cancelled": r.cancelled(),
        "backend": r.backend().key(),
        "workers": r.worker_count(),
        "elapsed_ms": r.elapsed() * 1e3,
        "note": r.note(),
        "stale": study.stale(lab),
        "summary": serde_json::to_value(&study.summary).unwrap_or(Value::Null),
        "spec": study.ran.as_ref().map(|x| settings(&x.settings)),
        "settings": settings(&study.settings),
        "viewing": study.viewing.as_ref().map(|v| json!({
            "run": v.run,
            "side": v.side.key(),
            "draw": v.draw,
            "edited": study.edited_since_load(lab),
        })),
        "sweep": super::sweep_hook::sweep_state(sweep, lab),
        "optimise": super::sweep_hook::optimise_state(opt, lab),
        "reproduce": repro.state(),
    })
}
