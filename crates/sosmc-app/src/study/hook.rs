//! The study's part of the browser hook: `state()`'s `"study"` object and the
//! `{"study": {...}}` commands of `set()`.
//!
//! A command is read whole and checked before anything changes, so a refused
//! one (an unknown field, a number out of range, a run that is not in the
//! study) changes nothing, like a refused scenario change. Commands are serde
//! types that refuse unknown fields (`deny_unknown_fields`), read as the core
//! reads a scenario; [`super::command::read`] names the field of a refusal
//! (`serde_path_to_error`), e.g. `study.sweep.x: unknown axis `speed``.

use super::command::read;
use super::{CentreTab, MAX_DRAWS, MAX_WIND, Robustness, Settings, Study};
use crate::model::lab::Lab;
use serde::Deserialize;
use serde_json::{Value, json};

/// What a `{"study": {...}}` change asks for. Fields left out change nothing.
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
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
    /// The two questions of "optimum": settings, ask, stop, apply to a side.
    pub question: Option<super::questions::QuestionCommand>,
    /// "Reproduce the paper": start (natively into a named folder), cancel.
    pub reproduce: Option<super::reproduce::Command>,
}

/// A whole number within `lo..=hi`, or the field's refusal.
fn within_count(n: Option<usize>, k: &str, lo: usize, hi: usize) -> Result<(), String> {
    match n {
        Some(n) if !(lo..=hi).contains(&n) => Err(format!(
            "study.{k}: expected a whole number in {lo}..={hi}, not {n}"
        )),
        _ => Ok(()),
    }
}

/// A finite number within `lo..=hi`, or the field's refusal.
fn within(x: Option<f64>, k: &str, lo: f64, hi: f64) -> Result<(), String> {
    match x {
        Some(x) if !(x.is_finite() && (lo..=hi).contains(&x)) => Err(format!(
            "study.{k}: expected a number in {lo}..={hi}, not {x}"
        )),
        _ => Ok(()),
    }
}

/// Reads a command; an unknown field, a wrong type or a value out of range
/// is refused.
pub fn parse(v: &Value) -> Result<Command, String> {
    let c: Command = read(v, "study")?;
    within_count(c.draws, "draws", 1, MAX_DRAWS)?;
    within(
        c.spread_pct,
        "spread_pct",
        0.0,
        sosmc::montecarlo::MAX_SPREAD_PCT,
    )?;
    within(c.wind, "wind", 0.0, MAX_WIND)?;
    if let Some(r) = &c.reproduce {
        r.check_here()?;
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
    questions: &super::questions::Questions,
    repro: &super::reproduce::Reproduce,
    tab: CentreTab,
    lab: &Lab,
) -> Value {
    let mut v = study.hook_state(lab);
    v["tab"] = json!(tab.key());
    v["sweep"] = sweep.hook_state(lab);
    v["optimise"] = opt.hook_state(lab);
    v["question"] = questions.hook_state(lab);
    v["reproduce"] = repro.hook_state(lab);
    v
}

/// The Robustness study's part of `state().study`.
pub fn robustness_state(study: &Robustness, lab: &Lab) -> Value {
    let r = &study.runner;
    let settings = |s: &Settings| json!({"draws": s.draws, "spread_pct": s.spread_pct, "seed": s.seed, "wind": s.wind});
    json!({
        "running": Robustness::running(study),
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
    })
}
