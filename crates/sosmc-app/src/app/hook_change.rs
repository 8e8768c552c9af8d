//! The browser hook's `set(change)` with a `"study"` part: the whole change
//! proposed, every step that can fail checked against the proposal, then
//! committed.
//!
//! A change such as `{"b": {...}, "study": {"run": true, "sweep": {"run":
//! true}, "optimise": {"apply": true}, "reproduce": {"dir": "…"}}}` has
//! steps that each may refuse, and later steps act on what earlier ones made
//! (a sweep of the new B, a load on the pair after "back"). So the steps are
//! first walked on the *proposed* pair of scenarios, with every check they
//! would make ([`Plan::check`]); only then is anything stored or started
//! ([`SosmcApp::commit_plan`]). A refused change changes nothing: not the
//! scenarios, not the studies, not the tab. (The report's refusal still
//! opens its window with the reason, and a busy folder asks there.)
//!
//! May import: the app, the lab, the studies and their hook commands.

use crate::app::SosmcApp;
use crate::model::lab::{Side, propose_in, with_design};
use crate::study::hook::Command;
use crate::study::questions::Question;
use crate::study::reproduce::Prepared;
use crate::study::{CentreTab, Robustness};
use crate::ui::action::StudyAction;
use serde_json::{Value, json};
use sosmc::Scenario;

/// A checked change: what to store and start, in order.
struct Plan {
    /// The scenario part's pair, if the change has one.
    pair: Option<[Scenario; 2]>,
    /// The study part.
    cmd: Command,
    /// The report's start, checked (natively its folder already staged).
    report: Prepared,
}

impl Plan {
    /// Walks the study part's steps on the pair they would see, in the order
    /// [`SosmcApp::commit_plan`] takes them, with each step's own checks.
    fn check(app: &SosmcApp, cmd: &Command, pair: &[Scenario; 2]) -> Result<(), String> {
        let study = &app.study;
        cmd.check(study)?;
        // The Robustness study: a run flies the nominal pair (the loaded
        // run's nominal, while one is viewed).
        let settings = cmd.settings(study.settings);
        let nominal = match &study.viewing {
            Some(v) => v.nominal.clone(),
            None => pair.clone(),
        };
        let new_spec = if cmd.run {
            Some(Robustness::spec(&settings, &nominal)?)
        } else {
            None
        };
        let mut pair = pair.clone();
        if cmd.back
            && let Some(v) = &study.viewing
        {
            pair = v.nominal.clone();
        }
        if let Some(k) = cmd.load {
            let spec = match (&new_spec, &study.ran) {
                (Some(s), _) => s,
                (None, Some(r)) => &r.spec,
                (None, None) => return Err("no study has run yet".into()),
            };
            let (side, sc, _) = Robustness::load_target(spec, k)?;
            pair = propose_in(&pair, side, sc)?;
        }
        Self::check_sweep(app, cmd, pair)
    }

    /// The Sweep tab's steps (sweep, pick, optimiser) on the pair after the
    /// Robustness study's.
    fn check_sweep(app: &SosmcApp, cmd: &Command, mut pair: [Scenario; 2]) -> Result<(), String> {
        let b = |pair: &[Scenario; 2]| pair[Side::B.index()].clone();
        if let Some(c) = &cmd.sweep
            && (c.touches() || c.run)
        {
            c.settings(&app.sweep.settings)
                .build(&b(&pair))
                .map_err(|e| format!("study.sweep: {e}"))?;
        }
        if let Some(k) = cmd.sweep_pick {
            if cmd.sweep.as_ref().is_some_and(|c| c.run) {
                return Err("study.sweep_pick: pick a cell once the sweep has run".into());
            }
            let d = app
                .sweep
                .check_pick(k)
                .map_err(|e| format!("study.sweep_pick: {e}"))?;
            pair = propose_in(&pair, Side::B, with_design(&b(&pair), d))?;
        }
        if let Some(c) = &cmd.optimise {
            if c.touches() || c.run {
                c.settings(app.optimiser.settings)
                    .problem(&b(&pair))
                    .map_err(|e| format!("study.optimise: {e}"))?;
            }
            if c.apply && c.run {
                return Err("study.optimise.apply: apply once the search has ended".into());
            }
            if c.apply {
                // With a stop, the search may end on this command.
                let d = if c.stop {
                    app.optimiser.check_apply_after_stop()
                } else {
                    app.optimiser.check_apply()
                }
                .map_err(|e| format!("study.optimise.apply: {e}"))?;
                propose_in(&pair, Side::B, with_design(&b(&pair), d))?;
            }
        }
        if let Some(c) = &cmd.question {
            let s = c.settings(app.questions.settings);
            let weights = cmd
                .optimise
                .as_ref()
                .map_or(app.optimiser.settings, |o| {
                    o.settings(app.optimiser.settings)
                })
                .weights;
            let asked = c.ask.unwrap_or(Question::AtSpeed);
            if c.touches() || c.ask.is_some() {
                s.job(asked, &b(&pair), weights.cost())
                    .map_err(|e| format!("study.question: {e}"))?;
            }
            if let Some(to) = c.apply {
                if c.ask.is_some() {
                    return Err("study.question.apply: apply once the answer is in".into());
                }
                // A stop drops an answer under way: one still running has none.
                let d = app
                    .questions
                    .check_apply()
                    .map(|o| o.design)
                    .map_err(|e| format!("study.question.apply: {e}"))?;
                let side = to.side();
                propose_in(&pair, side, with_design(&pair[side.index()], d))?;
            }
        }
        Ok(())
    }
}

impl SosmcApp {
    /// The browser hook's `set(change)`, as [`SosmcApp::hook_set`] answers it.
    pub(crate) fn hook_change(&mut self, change: &str) -> Result<Value, String> {
        let mut parsed: Option<Value> = serde_json::from_str(change).ok();
        let command = match parsed.as_mut().and_then(Value::as_object_mut) {
            Some(o) => o.remove("study"),
            None => None,
        };
        let Some(command) = command else {
            // No study part: the scenario change as it was given (its parse
            // errors are the patch module's).
            let sides = self.apply_change(change)?;
            let rerun: Vec<&str> = sides.iter().map(|s| s.key()).collect();
            return Ok(json!({"ok": true, "rerun": rerun}));
        };
        let plan = self.plan(command, parsed.unwrap_or_default())?;
        self.commit_plan(plan)
    }

    /// Proposes the change and checks all of it; nothing is stored.
    fn plan(&mut self, command: Value, rest: Value) -> Result<Plan, String> {
        let cmd = crate::study::hook::parse(&command)?;
        let pair = if rest.as_object().is_some_and(|o| o.is_empty()) {
            None
        } else {
            let [a, b] = self.lab.scenarios();
            Some(crate::model::patch::propose_on(a, b, &rest.to_string())?)
        };
        Plan::check(self, &cmd, pair.as_ref().unwrap_or(self.lab.scenarios()))?;
        // Last, as it stages a folder natively (removed again if the plan is dropped).
        let report = match &cmd.reproduce {
            Some(c) => c.prepare(&mut self.reproduce)?,
            None => Prepared::Nothing,
        };
        Ok(Plan { pair, cmd, report })
    }

    /// Stores and starts a checked plan. Its steps were checked on the pairs
    /// they see here, so none refuses (a thread that cannot start is the
    /// one failure left, and the report then says so).
    fn commit_plan(&mut self, plan: Plan) -> Result<Value, String> {
        let Plan { pair, cmd, report } = plan;
        let sides = pair.map(|p| self.lab.commit(p)).unwrap_or_default();
        let rerun: Vec<&str> = sides.iter().map(|s| s.key()).collect();
        let started = self.apply_study_command(&cmd)?;
        let cells = self.apply_sweep_command(&cmd)?;
        if let Some(c) = &cmd.reproduce {
            c.apply(&mut self.reproduce, report)?;
        }
        Ok(json!({"ok": true, "rerun": rerun, "study": {"started": started, "cells": cells}}))
    }

    /// Applies the checked Robustness part of a study command: settings,
    /// cancel, run, back, load, then the tab. Returns the number of runs
    /// started (None if none).
    fn apply_study_command(&mut self, cmd: &Command) -> Result<Option<usize>, String> {
        self.study.settings = cmd.settings(self.study.settings);
        if cmd.cancel {
            self.study.cancel();
        }
        let mut started = None;
        if cmd.run {
            started = Some(if cmd.frames {
                self.study.start_frames(&self.lab)?
            } else {
                self.study.start(&self.lab)?
            });
        }
        if cmd.back {
            self.study_action(StudyAction::Back);
        }
        if let Some(k) = cmd.load {
            self.study.load(&mut self.lab, k)?;
            self.centre_tab = CentreTab::View3d;
        }
        if let Some(t) = cmd.tab {
            self.centre_tab = t;
        }
        Ok(started)
    }

    /// Applies the checked sweep and optimiser parts of a study command: the
    /// sweep's settings, cancel, run; a pick; the optimiser's settings, stop,
    /// run, apply. Returns the number of cells started (None if none).
    fn apply_sweep_command(&mut self, cmd: &Command) -> Result<Option<usize>, String> {
        let mut cells = None;
        if let Some(c) = &cmd.sweep {
            self.sweep.settings = c.settings(&self.sweep.settings);
            if c.cancel {
                self.sweep.cancel();
            }
            if c.run {
                cells = Some(self.sweep.start_on(&self.lab, c.frames)?);
            }
        }
        if let Some(k) = cmd.sweep_pick {
            self.sweep.pick(&mut self.lab, k)?;
        }
        if let Some(c) = &cmd.optimise {
            self.optimiser.settings = c.settings(self.optimiser.settings);
            if c.stop {
                self.optimiser.stop();
            }
            if c.run {
                self.optimiser.start(&self.lab, c.frames)?;
            }
            if c.apply {
                self.optimiser.apply(&mut self.lab)?;
            }
        }
        if let Some(c) = &cmd.question {
            self.questions.settings = c.settings(self.questions.settings);
            if c.stop {
                self.questions.stop();
            }
            if let Some(q) = c.ask {
                let cost = self.optimiser.settings.weights.cost();
                self.questions.start(q, &self.lab, cost, c.frames)?;
            }
            if let Some(to) = c.apply {
                self.questions.apply(&mut self.lab, to.side())?;
            }
        }
        Ok(cells)
    }
}
