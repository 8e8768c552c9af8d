//! Studies: many runs of A and B at once, beside the single run of the 3D view.
//!
//! The centre of the lab has tabs ([`CentreTab`]): the 3D view with its plots,
//! the Robustness view, a Monte Carlo study of A and B flown on the same
//! plants drawn around nominal ([`Robustness`]), and the Sweep view, a
//! pole-grid sweep of B's design with the optimiser ([`sweep::SweepStudy`],
//! [`optimise::Optimiser`]). The study's runs are computed
//! off the frame by a [`runner::Runner`]; any run can be loaded back into the
//! 3D view and plots (as a temporary "viewing run k" state that the user leaves
//! with "back to nominal"), because a run is a function of the study's spec and
//! its index alone.
//!
//! Beside the tabs, the menu bar's "Reproduce the paper" builds the whole
//! report of `sosmc reproduce` ([`reproduce::Reproduce`]).

pub mod command;
pub mod hook;
pub mod optimise;
pub mod questions;
pub mod reproduce;
pub mod runner;
pub mod stats;
pub mod sweep;
pub mod sweep_hook;

use crate::model::lab::{Lab, Side};
use runner::Runner;
use serde_json::Value;
use sosmc::batch::{GroupSummary, Spec, Variant, metric_keys, summarise};
use sosmc::{MonteCarlo, Scenario};
use stats::{BoxStats, KEY_METRICS, box_stats};
use std::sync::Arc;
use std::time::Duration;
use web_time::Instant;

/// What the centre of the lab shows. New studies (a sweep) join as variants.
/// In the browser hook's JSON it is its [`CentreTab::key`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CentreTab {
    /// The 3D view and the time plots of A and B.
    #[default]
    View3d,
    /// The Monte Carlo study of A and B.
    Robustness,
    /// The pole-grid sweep of B's design and the optimiser.
    Sweep,
}

impl CentreTab {
    pub const ALL: [CentreTab; 3] = [CentreTab::View3d, CentreTab::Robustness, CentreTab::Sweep];

    /// The tab's title.
    pub fn label(self) -> &'static str {
        match self {
            CentreTab::View3d => "3D view",
            CentreTab::Robustness => "Robustness",
            CentreTab::Sweep => "Sweep & optimise",
        }
    }

    /// Its name in the browser hook's JSON.
    pub fn key(self) -> &'static str {
        match self {
            CentreTab::View3d => "view3d",
            CentreTab::Robustness => "robustness",
            CentreTab::Sweep => "sweep",
        }
    }

    pub fn from_key(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|t| t.key() == s)
    }
}

/// What the app's logic step asks of each study (the Robustness study, the
/// sweep, the optimiser, the report): all four run in the background
/// whatever tab is shown, and are ticked once per frame before the layout.
pub trait Study {
    /// Takes what the background work did since the last frame. Returns
    /// whether the study still runs.
    fn tick(&mut self) -> bool;
    fn running(&self) -> bool;
    /// Stops it (what finished stays).
    fn cancel(&mut self);
    /// How soon the next frame is wanted while it runs: None for at once
    /// (its runs happen in frames), else just often enough for the progress.
    fn repaint_after(&self) -> Option<Duration>;
    /// Its part of the browser hook's `state().study`.
    fn hook_state(&self, lab: &Lab) -> Value;
}

impl Study for Robustness {
    fn tick(&mut self) -> bool {
        Robustness::tick(self)
    }
    fn running(&self) -> bool {
        Robustness::running(self)
    }
    fn cancel(&mut self) {
        Robustness::cancel(self)
    }
    /// Threads or workers only need the progress drawn.
    fn repaint_after(&self) -> Option<Duration> {
        self.runner.backend().repaint_after(50)
    }
    fn hook_state(&self, lab: &Lab) -> Value {
        hook::robustness_state(self, lab)
    }
}

impl Study for sweep::SweepStudy {
    fn tick(&mut self) -> bool {
        sweep::SweepStudy::tick(self)
    }
    fn running(&self) -> bool {
        sweep::SweepStudy::running(self)
    }
    fn cancel(&mut self) {
        sweep::SweepStudy::cancel(self)
    }
    /// Only the progress and the filling grid to draw: two frames a second
    /// leave the cores to the runs (a software renderer in the browser takes
    /// a core of its own for every frame).
    fn repaint_after(&self) -> Option<Duration> {
        self.runner.backend().repaint_after(500)
    }
    fn hook_state(&self, lab: &Lab) -> Value {
        sweep_hook::sweep_state(self, lab)
    }
}

impl Study for optimise::Optimiser {
    fn tick(&mut self) -> bool {
        optimise::Optimiser::tick(self)
    }
    fn running(&self) -> bool {
        optimise::Optimiser::running(self)
    }
    /// The best so far is kept.
    fn cancel(&mut self) {
        self.stop()
    }
    fn repaint_after(&self) -> Option<Duration> {
        self.backend().repaint_after(30)
    }
    fn hook_state(&self, lab: &Lab) -> Value {
        sweep_hook::optimise_state(self, lab)
    }
}

impl Study for questions::Questions {
    fn tick(&mut self) -> bool {
        questions::Questions::tick(self)
    }
    fn running(&self) -> bool {
        questions::Questions::running(self)
    }
    /// The answer under way is dropped.
    fn cancel(&mut self) {
        self.stop()
    }
    fn repaint_after(&self) -> Option<Duration> {
        self.backend().repaint_after(50)
    }
    fn hook_state(&self, lab: &Lab) -> Value {
        questions::Questions::hook_state(self, lab)
    }
}

impl Study for reproduce::Reproduce {
    fn tick(&mut self) -> bool {
        reproduce::Reproduce::tick(self)
    }
    fn running(&self) -> bool {
        reproduce::Reproduce::running(self)
    }
    fn cancel(&mut self) {
        reproduce::Reproduce::cancel(self)
    }
    fn repaint_after(&self) -> Option<Duration> {
        reproduce::Reproduce::repaint_after(self)
    }
    fn hook_state(&self, _lab: &Lab) -> Value {
        self.state()
    }
}

/// Most draws the view offers (each is one run of A and one of B).
pub const MAX_DRAWS: usize = 5000;

/// Largest wind force the view offers, N (the quadrotor weighs ~10.8 N).
pub const MAX_WIND: f64 = 20.0;

/// How often a running study's summary and boxes are recomputed, s: the
/// summary sorts every metric's values, which is too much for every frame of
/// a study of thousands of runs.
const SUMMARY_EVERY_S: f64 = 0.25;

/// The study's settings, as the controls hold them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// ± % of nominal for mass, inertias and drag.
    pub spread_pct: f64,
    /// Plants drawn.
    pub draws: usize,
    /// Master seed of the draws.
    pub seed: u64,
    /// Largest horizontal wind force drawn, N.
    pub wind: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            spread_pct: 20.0,
            draws: 100,
            seed: 1,
            wind: 0.0,
        }
    }
}

/// The study that ran (or runs): its settings and the scenarios of A and B then.
#[derive(Clone, Debug)]
pub struct Ran {
    pub settings: Settings,
    pub scenarios: [Scenario; 2],
    pub spec: Arc<Spec>,
}

/// A study's run shown in the 3D view instead of the nominal scenarios.
#[derive(Clone, Debug)]
pub struct Viewing {
    /// The run's index in the study.
    pub run: usize,
    /// The side it flew.
    pub side: Side,
    /// The draw (the plant): the other side is shown on the same one.
    pub draw: usize,
    /// The scenarios before the run was loaded, restored by "back to nominal".
    pub nominal: [Scenario; 2],
    /// The scenarios as loaded (an edit since shows as a difference).
    pub loaded: [Scenario; 2],
    /// The run's parameter values (`montecarlo::PARAM_COLUMNS`), kept for the
    /// banner: a new study may have started since.
    pub params: Vec<f64>,
    /// The study it came from ([`Robustness::viewing_run`] is None once another started).
    generation: u64,
}

/// The Robustness view's state.
pub struct Robustness {
    pub settings: Settings,
    pub runner: Runner,
    pub ran: Option<Ran>,
    /// The core's summary of the rows so far (per side).
    pub summary: Vec<GroupSummary>,
    /// Boxes of [`KEY_METRICS`], per metric: [A, B].
    pub boxes: Vec<[Option<BoxStats>; 2]>,
    summarised_rows: usize,
    summarised_at: Option<Instant>,
    /// The metric of the per-run view (a key of `metric_keys`).
    pub metric: String,
    /// The per-run view's x axis: a column of `montecarlo::PARAM_COLUMNS`.
    pub param: usize,
    pub viewing: Option<Viewing>,
    /// The page of the per-run list shown.
    pub list_page: usize,
    /// Bumped when a study starts (caches of its rows key on it).
    generation: u64,
    /// The per-run list's order: (generation, metric column, rows) it was sorted for.
    order_cache: Option<((u64, usize, usize), Vec<usize>)>,
}

impl Default for Robustness {
    fn default() -> Self {
        Self {
            settings: Settings::default(),
            runner: Runner::default(),
            ran: None,
            summary: Vec::new(),
            boxes: Vec::new(),
            summarised_rows: 0,
            summarised_at: None,
            metric: "rmse.x".into(),
            // Column 1 of the Monte Carlo parameters: the mass.
            param: 1,
            viewing: None,
            list_page: 0,
            generation: 0,
            order_cache: None,
        }
    }
}

/// The group names of A and B in a study's rows.
pub const GROUPS: [&str; 2] = ["A", "B"];

impl Robustness {
    /// The scenarios of A and B the lab would have without a loaded run.
    pub fn nominal(&self, lab: &Lab) -> [Scenario; 2] {
        match &self.viewing {
            Some(v) => v.nominal.clone(),
            None => [lab.scenario(Side::A).clone(), lab.scenario(Side::B).clone()],
        }
    }

    /// The batch these settings make of A and B, or why it cannot run.
    pub fn spec(settings: &Settings, pair: &[Scenario; 2]) -> Result<Spec, String> {
        let variants = GROUPS
            .iter()
            .zip(pair)
            .map(|(name, sc)| Variant {
                name: (*name).to_string(),
                scenario: sc.clone(),
            })
            .collect();
        let mut mc = MonteCarlo::new(settings.draws, settings.spread_pct, settings.seed, variants);
        mc.wind = settings.wind;
        mc.validate()
            .map_err(|(what, why)| format!("{what}: {why}"))?;
        if settings.draws > MAX_DRAWS {
            return Err(format!(
                "runs: {} is more than {MAX_DRAWS} draws",
                settings.draws
            ));
        }
        Ok(Spec::MonteCarlo(mc))
    }

    /// Starts a study of the current settings on the lab's nominal A and B.
    /// Returns the number of runs.
    pub fn start(&mut self, lab: &Lab) -> Result<usize, String> {
        let pair = self.nominal(lab);
        let spec = Arc::new(Self::spec(&self.settings, &pair)?);
        let n = spec.len();
        self.runner.start(spec.clone(), (0..n).collect());
        self.set_ran(spec, pair);
        Ok(n)
    }

    /// As [`Robustness::start`], on the frame backend (the wasm32 fallback;
    /// natively, for the tests).
    pub fn start_frames(&mut self, lab: &Lab) -> Result<usize, String> {
        let pair = self.nominal(lab);
        let spec = Arc::new(Self::spec(&self.settings, &pair)?);
        let n = spec.len();
        self.runner.start_frames(spec.clone(), (0..n).collect());
        self.set_ran(spec, pair);
        Ok(n)
    }

    fn set_ran(&mut self, spec: Arc<Spec>, pair: [Scenario; 2]) {
        self.ran = Some(Ran {
            settings: self.settings,
            scenarios: pair,
            spec,
        });
        self.summary.clear();
        self.boxes.clear();
        self.summarised_rows = 0;
        self.summarised_at = None;
        self.generation += 1;
        self.order_cache = None;
        self.list_page = 0;
    }

    /// Indices into the rows, worst run of metric column `col` first (cached
    /// until the rows or the column change: sorting thousands of rows every
    /// frame would cost the frame).
    pub fn order(&mut self, col: usize) -> Vec<usize> {
        let key = (self.generation, col, self.runner.rows().len());
        match &self.order_cache {
            Some((k, order)) if *k == key => order.clone(),
            _ => {
                let order = stats::worst_first(self.runner.rows(), col);
                self.order_cache = Some((key, order.clone()));
                order
            }
        }
    }

    pub fn cancel(&mut self) {
        self.runner.cancel();
    }

    pub fn running(&self) -> bool {
        !self.runner.finished()
    }

    /// Called once per frame whatever tab is shown: takes new rows and, now
    /// and then (always at the end), recomputes the summary. Returns whether
    /// the study is still running.
    pub fn tick(&mut self) -> bool {
        self.runner.poll();
        let running = self.running();
        let rows = self.runner.rows().len();
        let due = self
            .summarised_at
            .is_none_or(|t| t.elapsed().as_secs_f64() >= SUMMARY_EVERY_S);
        if rows != self.summarised_rows && (!running || due) {
            self.resummarise();
        }
        running
    }

    fn resummarise(&mut self) {
        let rows = self.runner.rows();
        let keys = metric_keys();
        self.summary = summarise(rows, &keys);
        self.boxes = KEY_METRICS
            .iter()
            .map(|k| {
                let col = keys.iter().position(|x| x == k);
                GROUPS.map(|g| col.and_then(|c| box_stats(rows, g, c)))
            })
            .collect();
        self.summarised_rows = rows.len();
        self.summarised_at = Some(Instant::now());
    }

    /// A or B changed since the study shown ran.
    pub fn stale(&self, lab: &Lab) -> bool {
        self.ran
            .as_ref()
            .is_some_and(|r| r.scenarios != self.nominal(lab))
    }

    /// The study's summary of one side, if it has rows of it.
    pub fn group(&self, side: Side) -> Option<&GroupSummary> {
        self.summary
            .iter()
            .find(|g| g.group == GROUPS[side.index()])
    }

    /// Loads run `k` of the study into the lab (its side flies the run's
    /// scenario, and so the other side flies the same draw). The nominal
    /// scenarios are kept for [`Robustness::back_to_nominal`].
    pub fn load(&mut self, lab: &mut Lab, k: usize) -> Result<(), String> {
        let spec = self
            .ran
            .as_ref()
            .map(|r| r.spec.clone())
            .ok_or("no study has run yet")?;
        let (side, sc, params) = Self::load_target(&spec, k)?;
        let nominal = self.nominal(lab);
        let pair = lab.propose(side, sc)?;
        lab.commit(pair.clone());
        self.viewing = Some(Viewing {
            run: k,
            side,
            draw: k / GROUPS.len(),
            nominal,
            loaded: pair,
            params,
            generation: self.generation,
        });
        Ok(())
    }

    /// Run `k` of a study's `spec`: the side it flies, its scenario and its
    /// parameter values, or why it cannot be loaded.
    pub fn load_target(spec: &Spec, k: usize) -> Result<(Side, Scenario, Vec<f64>), String> {
        let job = spec.job(k).ok_or_else(|| {
            format!(
                "run {k} is not in the study (it has runs 0…{})",
                spec.len().saturating_sub(1)
            )
        })?;
        let side = match job.group.as_str() {
            "A" => Side::A,
            "B" => Side::B,
            g => return Err(format!("run {k} flies {g}, which is neither A nor B")),
        };
        let params = job.params.clone();
        let sc = job.scenario.map_err(|e| e.to_string())?;
        Ok((side, sc, params))
    }

    /// The run of the study shown that is loaded in the 3D view, if any.
    pub fn viewing_run(&self) -> Option<usize> {
        self.viewing
            .as_ref()
            .filter(|v| v.generation == self.generation)
            .map(|v| v.run)
    }

    /// Leaves a loaded run: the lab gets back the scenarios it had before
    /// (edits made while viewing the run go with it).
    pub fn back_to_nominal(&mut self, lab: &mut Lab) {
        if let Some(v) = self.viewing.take() {
            lab.commit(v.nominal);
        }
    }

    /// Whether the lab was edited since run `viewing` was loaded.
    pub fn edited_since_load(&self, lab: &Lab) -> bool {
        self.viewing.as_ref().is_some_and(|v| {
            v.loaded[0] != *lab.scenario(Side::A) || v.loaded[1] != *lab.scenario(Side::B)
        })
    }
}
