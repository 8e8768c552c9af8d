//! The optimiser in the lab: the core's [`optimize`] (Nelder–Mead from the
//! presets over B's x–θ poles, y–φ linked) run off the frame, every
//! evaluation reaching the view as it happens, so the search path can be
//! drawn live on the s-plane and the heatmap.
//!
//! Where it runs, started through the platform's one job handle
//! ([`crate::platform::job`]):
//!
//! - on a thread natively ([`job::on_thread`]): each [`Eval`] is an event,
//!   and Stop makes the core's `observe` return false (the search ends
//!   after the evaluation under way);
//! - on a web worker in the browser ([`job::optimise_on_worker`]), which
//!   runs the whole search and posts each evaluation; Stop terminates it;
//! - in frames (where neither starts; natively on request, for the tests): argmin's
//!   executor cannot pause, so each frame *replays* the search from the start
//!   with every design priced so far remembered, and flies at most a frame's
//!   budget of new runs before it stops the replay. A run is a function of its
//!   scenario alone and Nelder–Mead is deterministic, so a replay takes the
//!   same path as one uninterrupted search: the frames give the thread's
//!   result, one new evaluation (or part of a robust set) per frame, and the
//!   page never freezes for longer than one run.
//!
//! May import: the lab, the sweep's weights and design, the platform's job
//! handle and backgrounds, the core.

use super::sweep::{Weights, b_design};
use crate::model::lab::{Lab, Side};
use crate::platform::background::{Background, FRAME_BUDGET_MS};
use crate::platform::job::{self, Ended, JobEvent, JobHandle, Stop, found_of};
use sosmc::batch::{Row, Spec, run_one};
use sosmc::optimize::{Eval, Found, Problem, Robust, optimize};
use sosmc::{Design, Preset, Scenario};
use std::cell::{Cell, RefCell};
use std::collections::HashMap;
use web_time::Instant;

/// Largest evaluation budget offered (the CLI's default is 300).
pub const MAX_EVALS: usize = 2000;

/// Largest robust set offered (plants per evaluation).
pub const MAX_ROBUST: usize = 200;

/// The optimiser's controls.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OptSettings {
    pub weights: Weights,
    /// Evaluations in all, the presets' included.
    pub max_evals: usize,
    /// Plants per evaluation for a robust cost (0: the nominal plant only).
    pub robust: usize,
    /// ± % of nominal the robust plants are drawn within.
    pub spread_pct: f64,
    pub seed: u64,
    /// ζmin of the search region (the core's `Problem::min_zeta`).
    pub min_zeta: f64,
    /// α of the search region: every pole has Re p ≤ −α.
    pub min_decay: f64,
}

impl Default for OptSettings {
    fn default() -> Self {
        Self {
            weights: Weights::default(),
            max_evals: 60,
            robust: 0,
            spread_pct: 20.0,
            seed: 1,
            min_zeta: sosmc::optimize::DEFAULT_MIN_ZETA,
            min_decay: sosmc::optimize::DEFAULT_MIN_DECAY,
        }
    }
}

impl OptSettings {
    /// The core's problem of these settings over B's scenario, or the core's
    /// refusal.
    pub fn problem(&self, b: &Scenario) -> Result<Problem, String> {
        let mut p = Problem::new(b.clone());
        p.cost = self.weights.cost().map_err(|e| format!("cost: {e}"))?;
        if self.max_evals > MAX_EVALS {
            return Err(format!(
                "max-evals: {} is more than {MAX_EVALS}",
                self.max_evals
            ));
        }
        p.max_evals = self.max_evals;
        p.min_zeta = self.min_zeta;
        p.min_decay = self.min_decay;
        if self.robust > MAX_ROBUST {
            return Err(format!(
                "robust: {} plants is more than {MAX_ROBUST}",
                self.robust
            ));
        }
        p.robust = (self.robust > 0).then_some(Robust {
            draws: self.robust,
            spread_pct: self.spread_pct,
            seed: self.seed,
        });
        p.validate()
            .map_err(|(what, why)| format!("{what}: {why}"))?;
        Ok(p)
    }
}

enum Job {
    Idle,
    /// On a thread natively, on a web worker in the browser.
    Off(JobHandle<Eval, Found>),
    Frames(Box<Replay>),
}

/// The optimiser's state.
pub struct Optimiser {
    pub settings: OptSettings,
    /// Every evaluation so far, in order (the search path).
    pub path: Vec<Eval>,
    /// The search's result once it ended (ran out, or was stopped).
    pub found: Option<Found>,
    /// The problem of the search shown.
    pub problem: Option<Problem>,
    /// Whether the result was applied to B since it ended.
    pub applied: bool,
    /// Stop was asked for.
    pub stop_asked: bool,
    job: Job,
    backend: Background,
    started: Option<Instant>,
    elapsed: f64,
    pub note: Option<String>,
}

impl Default for Optimiser {
    fn default() -> Self {
        Self {
            settings: OptSettings::default(),
            path: Vec::new(),
            found: None,
            problem: None,
            applied: false,
            stop_asked: false,
            job: Job::Idle,
            backend: Background::OFF_FRAME,
            started: None,
            elapsed: 0.0,
            note: None,
        }
    }
}

impl Optimiser {
    /// Starts a search of the settings over B (on a thread natively, in
    /// frames on wasm32 or when `frames`); the core's refusal otherwise, and
    /// then nothing changes.
    pub fn start(&mut self, lab: &Lab, frames: bool) -> Result<(), String> {
        let problem = self.settings.problem(lab.scenario(Side::B))?;
        self.stop();
        self.path.clear();
        self.found = None;
        self.applied = false;
        self.stop_asked = false;
        self.note = None;
        self.started = Some(Instant::now());
        self.elapsed = 0.0;
        self.problem = Some(problem.clone());
        let want = Background::asked(frames);
        let tried = match want {
            Background::Threads => Some(
                start_thread(problem.clone())
                    .map_err(|e| format!("no thread could start ({e}): in frames")),
            ),
            Background::Workers => Some(
                job::optimise_on_worker(&problem).map_err(|e| format!("{e}: searching in frames")),
            ),
            Background::Frames => None,
        };
        match tried {
            Some(Ok(handle)) => {
                self.backend = handle.backend();
                self.job = Job::Off(handle);
                return Ok(());
            }
            Some(Err(note)) => self.note = Some(note),
            None => {}
        }
        self.job = Job::Frames(Box::new(Replay::new(problem)));
        self.backend = Background::Frames;
        Ok(())
    }

    /// Asks the search to stop: it ends after the evaluation under way (the
    /// best so far is kept and can be applied).
    pub fn stop(&mut self) {
        match &mut self.job {
            Job::Idle => {}
            Job::Off(handle) => {
                self.stop_asked = true;
                // A thread ends after the evaluation under way, with its
                // result; a worker at once: the search is the path so far.
                if handle.cancel() == Ended::Now {
                    for e in handle.poll() {
                        if let JobEvent::Progress(e) = e {
                            self.path.push(e);
                        }
                    }
                    if let Some(p) = &self.problem {
                        let runs = self.path.len() * p.robust.map_or(1, |r| r.draws);
                        self.found = Some(found_of(p, self.path.clone(), runs, true));
                    }
                    self.job = Job::Idle;
                }
            }
            Job::Frames(r) => {
                self.stop_asked = true;
                let found = r.finish();
                self.path = found.path.clone();
                self.found = Some(found);
                self.job = Job::Idle;
            }
        }
    }

    pub fn running(&self) -> bool {
        !matches!(self.job, Job::Idle)
    }

    pub fn backend(&self) -> Background {
        self.backend
    }

    /// Wall time of the search, s (frozen once it ended).
    pub fn elapsed(&self) -> f64 {
        self.elapsed
    }

    /// Takes what the search did since the last frame. Returns whether it
    /// still runs.
    pub fn tick(&mut self) -> bool {
        match &mut self.job {
            Job::Idle => return false,
            Job::Off(handle) => {
                for event in handle.poll() {
                    match event {
                        JobEvent::Progress(e) => self.path.push(e),
                        JobEvent::Done(Ok(f)) => {
                            self.path = f.path.clone();
                            self.found = Some(f);
                            self.job = Job::Idle;
                            break;
                        }
                        JobEvent::Done(Err(e)) => {
                            self.note = Some(e);
                            self.job = Job::Idle;
                            break;
                        }
                        JobEvent::Failed(e) if self.backend == Background::Workers => {
                            // Search again in frames (the replay starts from the beginning).
                            self.note = Some(format!(
                                "the optimiser's worker failed ({e}): searching in frames"
                            ));
                            self.path.clear();
                            self.job = match &self.problem {
                                Some(p) => Job::Frames(Box::new(Replay::new(p.clone()))),
                                None => Job::Idle,
                            };
                            self.backend = Background::Frames;
                            break;
                        }
                        JobEvent::Failed(e) => {
                            self.note = Some(e);
                            self.job = Job::Idle;
                            break;
                        }
                    }
                }
            }
            Job::Frames(r) => match r.step(FRAME_BUDGET_MS) {
                Some(found) => {
                    self.path = found.path.clone();
                    self.found = Some(found);
                    self.job = Job::Idle;
                }
                None => self.path = r.path.clone(),
            },
        }
        if let Some(t0) = self.started {
            self.elapsed = t0.elapsed().as_secs_f64();
        }
        self.running()
    }

    /// The best evaluation so far inside the problem's region (the core's
    /// [`Problem::best_of`] rule).
    pub fn best(&self) -> Option<&Eval> {
        let p = self.problem.as_ref()?;
        self.path
            .iter()
            .filter(|e| e.cost.is_finite() && p.admits(&e.design))
            .min_by(|a, b| a.cost.total_cmp(&b.cost))
    }

    /// The presets' costs so far (the search prices them first, in order).
    pub fn preset_costs(&self) -> Vec<(Preset, f64)> {
        if let Some(f) = &self.found {
            return f.presets.clone();
        }
        let presets = self
            .problem
            .as_ref()
            .map_or_else(Vec::new, |p| p.presets.clone());
        presets
            .into_iter()
            .zip(self.path.iter().filter(|e| e.start.is_none()))
            .map(|(p, e)| (p, e.cost))
            .collect()
    }

    /// Refuses "apply to B" while the search runs or before it found a design.
    pub fn check_apply(&self) -> Result<Design, String> {
        if self.running() {
            return Err("the optimiser is still running: stop it or let it finish".into());
        }
        match &self.found {
            Some(f) if f.best.cost.is_finite() => Ok(f.best.design),
            Some(_) => Err("the search found no design that flew".into()),
            None => Err("no optimisation has run yet".into()),
        }
    }

    /// [`Optimiser::check_apply`] as it would answer after [`Optimiser::stop`],
    /// changing nothing: a search in frames or in a worker ends on the stop
    /// (with the best so far), one on a thread only after its evaluation
    /// under way, so there it is still running.
    pub fn check_apply_after_stop(&self) -> Result<Design, String> {
        let found = match &self.job {
            Job::Idle => return self.check_apply(),
            // A thread ends only after its evaluation under way.
            Job::Off(h) if h.backend() != Background::Workers => return self.check_apply(),
            Job::Off(h) => {
                let Some(p) = &self.problem else {
                    return self.check_apply();
                };
                let mut path = self.path.clone();
                path.extend(h.peek());
                let runs = path.len() * p.robust.map_or(1, |r| r.draws);
                found_of(p, path, runs, true)
            }
            Job::Frames(r) => r.finished(),
        };
        if found.best.cost.is_finite() {
            Ok(found.best.design)
        } else {
            Err("the search found no design that flew".into())
        }
    }

    /// Sets B's x–θ poles to the best design (y–φ linked), which re-runs B.
    pub fn apply(&mut self, lab: &mut Lab) -> Result<(), String> {
        let d = self.check_apply()?;
        lab.set(
            Side::B,
            crate::model::lab::with_design(lab.scenario(Side::B), d),
        )?;
        self.applied = true;
        Ok(())
    }

    /// B's scenario changed (other than its x–θ design) since this search ran.
    pub fn stale(&self, lab: &Lab) -> bool {
        self.problem
            .as_ref()
            .is_some_and(|p| !super::sweep::same_context(&p.base, lab.scenario(Side::B)))
    }

    /// Whether B flies the best design now.
    pub fn is_applied(&self, lab: &Lab) -> bool {
        self.found
            .as_ref()
            .is_some_and(|f| b_design(lab) == f.best.design)
    }
}

/// The search on a thread: every evaluation reported as it happens; Stop
/// is the observer's answer, so the batches are never cut and every
/// evaluation is priced whole (one run serially, a robust set on every core).
fn start_thread(problem: Problem) -> Result<JobHandle<Eval, Found>, String> {
    job::on_thread(
        "sosmc-optimise",
        "the optimiser's thread stopped with an error",
        Stop::BetweenSteps,
        move |ctx| {
            let runner = ctx.runner();
            Ok(optimize(&problem, &runner, &mut |e| {
                // The view may be gone: then nobody wants the rest.
                ctx.emit(*e) && !ctx.stopped()
            }))
        },
    )
}

/// A search run in frames by replaying it with its priced designs remembered.
pub struct Replay {
    problem: Problem,
    /// The rows of every design priced so far, by the design's exact numbers.
    memo: RefCell<HashMap<String, Vec<Row>>>,
    /// A robust set's rows so far for the design being priced across frames.
    partial: RefCell<Option<(String, Vec<Row>)>>,
    /// The path of the last replay.
    pub path: Vec<Eval>,
}

/// The key of the design a spec prices (its x–θ design's exact numbers).
fn key_of(spec: &Spec) -> String {
    let sc = match spec {
        Spec::List(v) => v.first().map(|v| &v.scenario),
        Spec::MonteCarlo(mc) => mc.variants.first().map(|v| &v.scenario),
        _ => None,
    };
    match sc {
        Some(sc) => format!("{:?}", sc.controller.placement.x_theta),
        None => serde_json::to_string(spec).unwrap_or_default(),
    }
}

impl Replay {
    pub fn new(problem: Problem) -> Self {
        Self {
            problem,
            memo: RefCell::new(HashMap::new()),
            partial: RefCell::new(None),
            path: Vec::new(),
        }
    }

    /// Replays the search, flying new runs for up to `budget_ms` (at least
    /// one). Some(result) when the search ran to its end.
    pub fn step(&mut self, budget_ms: f64) -> Option<Found> {
        let t0 = Instant::now();
        let over = || t0.elapsed().as_secs_f64() * 1e3 >= budget_ms;
        let flown = Cell::new(0usize);
        let cut = Cell::new(false);
        let runner = |spec: &Spec| -> Vec<Row> {
            if cut.get() {
                return Vec::new();
            }
            let key = key_of(spec);
            if let Some(rows) = self.memo.borrow().get(&key) {
                return rows.clone();
            }
            let mut rows = match self.partial.borrow_mut().take() {
                Some((k, rows)) if k == key => rows,
                _ => Vec::new(),
            };
            while rows.len() < spec.len() {
                if flown.get() > 0 && over() {
                    *self.partial.borrow_mut() = Some((key, rows));
                    cut.set(true);
                    return Vec::new();
                }
                rows.extend(run_one(spec, rows.len()));
                flown.set(flown.get() + 1);
            }
            self.memo.borrow_mut().insert(key, rows.clone());
            rows
        };
        let mut path = Vec::new();
        let found = optimize(&self.problem, &runner, &mut |e| {
            if cut.get() {
                // Priced from no rows: not a real evaluation.
                return false;
            }
            path.push(*e);
            if flown.get() > 0 && over() {
                cut.set(true);
                return false;
            }
            true
        });
        self.path = path;
        (!cut.get()).then_some(found)
    }

    /// The search as far as it got: a last replay that flies nothing new.
    pub fn finish(&mut self) -> Found {
        let found = self.finished();
        self.path = found.path.clone();
        found
    }

    /// What [`Replay::finish`] would answer now, changing nothing.
    pub fn finished(&self) -> Found {
        let cut = Cell::new(false);
        let runner = |spec: &Spec| -> Vec<Row> {
            match self.memo.borrow().get(&key_of(spec)) {
                Some(rows) if !cut.get() => rows.clone(),
                _ => {
                    cut.set(true);
                    Vec::new()
                }
            }
        };
        let mut found = optimize(&self.problem, &runner, &mut |_| !cut.get());
        if cut.get() {
            // The last evaluation was not flown.
            found.path.pop();
            found.stopped = true;
            if !found.path.is_empty() {
                found.best = self.problem.best_of(&found.path);
            }
            found.presets.retain(|(p, _)| {
                found
                    .path
                    .iter()
                    .any(|e| e.start.is_none() && e.design == p.design())
            });
        }
        found
    }
}
