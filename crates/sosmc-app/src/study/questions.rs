//! The two questions of "optimum" in the lab, each the core function the
//! CLI's `sosmc optimize` runs for it, on B's scenario:
//!
//! - **the optimum shape at a fixed ω0** ([`optimum_shape`], `--omega0 W`):
//!   Nelder–Mead over the shapes μ³ + a2μ² + a1μ + 1 at that speed, priced by
//!   the optimiser's cost, every prototype and preset shape priced at the
//!   same ω0 beside it;
//! - **the fastest design within the bounds** ([`fastest`], `--fastest`):
//!   every shape's largest ω0 with peak |φ|, |θ| ≤ the tilt bound (and the
//!   other constraints asked), the answer the largest of them.
//!
//! The constraints are hard (the core's [`Constraints`]): with none met the
//! answer is the least-violating design, flagged infeasible.
//!
//! Where it runs: natively on a background thread started through the
//! platform's job handle ([`crate::platform::job::on_thread`]; Stop makes
//! its runner fly nothing more, and the answer is dropped); in frames in the
//! browser, which gives the questions no worker (and natively on request,
//! for the tests): each frame replays the whole job
//! with every flight so far remembered, flying at most a frame's budget of
//! new ones. A flight is a function of its scenario alone and both searches
//! are deterministic, so the replay's answer is the thread's. (The browser's
//! optimiser worker runs the pole search only; these jobs are serde
//! [`Job`]s so a worker can be given them as they are.)
//!
//! May import: the lab, the sweep's context check, the platform's job
//! handle and backgrounds, the core.

use crate::model::lab::{Lab, Side};
use crate::platform::background::{Background, FRAME_BUDGET_MS};
use crate::platform::job::{self, JobEvent, JobHandle, Stop};
use serde::{Deserialize, Serialize};
use sosmc::batch::{Row, Spec, run_one};
use sosmc::control::shape::{ShapeName, custom};
use sosmc::cost::Cost;
use sosmc::fastest::{Bounds, Constraints, Fastest, Range, fastest, fastest_of};
use sosmc::shape_search::{ShapeFound, ShapeSearch, optimum_shape};
use sosmc::{Design, Scenario};
use std::cell::{Cell, RefCell};
use std::collections::HashMap;
use web_time::Instant;

/// Which question.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Question {
    /// The optimum shape at a fixed ω0.
    AtSpeed,
    /// The fastest design within the bounds.
    Fastest,
}

impl Question {
    pub fn key(self) -> &'static str {
        match self {
            Question::AtSpeed => "at_speed",
            Question::Fastest => "fastest",
        }
    }
}

/// Largest evaluation budget offered for the shape search.
pub const MAX_EVALS: usize = 400;

/// The questions' controls.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuestionSettings {
    /// The fixed speed of the first question, rad/s.
    pub omega0: f64,
    /// Flights of the shape search, the candidates' included.
    pub max_evals: usize,
    /// Whether the first question bounds the tilt too (the second always does).
    pub tilt_bound: bool,
    /// Largest peak |φ|, |θ|, rad.
    pub max_tilt: f64,
    /// No step may ask a rotor for ω² < 0.
    pub realisable: bool,
    /// Every x, y step settles to 2 % before the next.
    pub settled: bool,
}

impl Default for QuestionSettings {
    /// The report's questions: the reference's ω0 = 2, a tilt bound of
    /// 0.1 rad for the fastest (`sosmc optimize --fastest`'s default).
    fn default() -> Self {
        Self {
            omega0: 2.0,
            max_evals: 40,
            tilt_bound: false,
            max_tilt: Bounds::default().max_tilt,
            realisable: false,
            settled: false,
        }
    }
}

impl QuestionSettings {
    /// The constraints of question `q`.
    pub fn constraints(&self, q: Question) -> Constraints {
        Constraints {
            max_tilt: (q == Question::Fastest || self.tilt_bound).then_some(self.max_tilt),
            realisable: self.realisable,
            settled: self.settled,
        }
    }

    /// The job of question `q` on `b` priced by `cost` (the optimiser's), or
    /// the refusal, the field named.
    pub fn job(
        &self,
        q: Question,
        b: &Scenario,
        cost: Result<Cost, String>,
    ) -> Result<Job, String> {
        let mut base = b.clone();
        base.controller.kind = sosmc::ControllerKind::Sosmc;
        base.record_every = u32::MAX;
        let constraints = self.constraints(q);
        constraints
            .validate()
            .map_err(|(k, m)| format!("{k}: {m}"))?;
        let job = match q {
            Question::AtSpeed => {
                if !(self.omega0.is_finite() && self.omega0 > 0.0) {
                    return Err(format!(
                        "omega0: must be a finite number > 0, got {}",
                        self.omega0
                    ));
                }
                if self.max_evals > MAX_EVALS {
                    return Err(format!(
                        "max_evals: {} is more than {MAX_EVALS}",
                        self.max_evals
                    ));
                }
                // The core's least budget: every candidate and a first simplex.
                let least = ShapeName::all().len() + 3;
                if self.max_evals < least {
                    return Err(format!(
                        "max_evals: at least {least} (every prototype and preset shape and a first simplex), got {}",
                        self.max_evals
                    ));
                }
                Job::AtSpeed {
                    base,
                    omega0: self.omega0,
                    cost: cost.map_err(|e| format!("cost: {e}"))?,
                    max_evals: self.max_evals,
                    constraints,
                }
            }
            Question::Fastest => Job::Fastest {
                base,
                max_tilt: self.max_tilt,
                realisable: self.realisable,
                settled: self.settled,
            },
        };
        job.check()?;
        Ok(job)
    }
}

/// One whole question, as a worker (or a replay) is given it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Job {
    AtSpeed {
        base: Scenario,
        omega0: f64,
        cost: Cost,
        max_evals: usize,
        constraints: Constraints,
    },
    Fastest {
        base: Scenario,
        max_tilt: f64,
        realisable: bool,
        settled: bool,
    },
}

/// Every prototype and preset shape, named.
fn shapes() -> Vec<(String, [f64; 2])> {
    ShapeName::all()
        .into_iter()
        .map(|n| (n.name().to_string(), n.coefficients()))
        .collect()
}

impl Job {
    pub fn question(&self) -> Question {
        match self {
            Job::AtSpeed { .. } => Question::AtSpeed,
            Job::Fastest { .. } => Question::Fastest,
        }
    }

    pub fn base(&self) -> &Scenario {
        match self {
            Job::AtSpeed { base, .. } | Job::Fastest { base, .. } => base,
        }
    }

    /// The shape search as the core takes it.
    pub fn shape_search(&self) -> Option<ShapeSearch> {
        match self {
            Job::AtSpeed {
                base,
                omega0,
                cost,
                max_evals,
                constraints,
            } => Some(ShapeSearch {
                base: base.clone(),
                omega0: *omega0,
                cost: cost.clone(),
                max_evals: *max_evals,
                constraints: *constraints,
            }),
            Job::Fastest { .. } => None,
        }
    }

    /// The fastest search's bounds.
    pub fn bounds(&self) -> Option<Bounds> {
        match self {
            Job::Fastest {
                max_tilt,
                realisable,
                settled,
                ..
            } => Some(Bounds {
                max_tilt: *max_tilt,
                realisable: *realisable,
                settled: *settled,
            }),
            Job::AtSpeed { .. } => None,
        }
    }

    /// The core's refusal of the job, before anything flies.
    pub fn check(&self) -> Result<(), String> {
        self.base()
            .validate()
            .map_err(|e| format!("scenario: {e}"))?;
        if let Some(b) = self.bounds() {
            sosmc::fastest::validate(&b, &Range::default())
                .map_err(|(k, m)| format!("{k}: {m}"))?;
        }
        Ok(())
    }

    /// At most this many flights (the progress bar's end).
    pub fn flights(&self) -> usize {
        match self {
            Job::AtSpeed { max_evals, .. } => *max_evals,
            Job::Fastest { settled, .. } => {
                let grid = if *settled {
                    sosmc::fastest::SETTLE_GRID - 1
                } else {
                    0
                };
                shapes().len() * (2 + grid + Range::default().steps)
            }
        }
    }

    /// Runs the question through `runner`: the core function the CLI runs.
    pub fn run(&self, runner: &dyn Fn(&Spec) -> Vec<Row>) -> Result<Answer, String> {
        match self {
            Job::AtSpeed { .. } => {
                let s = self.shape_search().ok_or("not a shape search")?;
                optimum_shape(&s, runner).map(Answer::AtSpeed)
            }
            Job::Fastest { base, .. } => {
                let b = self.bounds().ok_or("not a fastest search")?;
                fastest(base, &shapes(), &b, &Range::default(), runner).map(Answer::Fastest)
            }
        }
    }
}

/// What a question found.
#[derive(Clone, Debug, PartialEq)]
pub enum Answer {
    AtSpeed(ShapeFound),
    Fastest(Vec<Fastest>),
}

/// One row of the answer's table: a shape at its speed.
#[derive(Clone, Debug, PartialEq)]
pub struct Line {
    pub name: String,
    pub a2: f64,
    pub a1: f64,
    /// The speed it is shown at (None: no speed inside the bounds).
    pub omega0: Option<f64>,
    /// The cost at ω0 (first question) or RMSE x + y at its fastest (second).
    pub value: Option<f64>,
    /// "met", or what it breaks.
    pub constraints: String,
    pub feasible: bool,
}

/// The answer's design, ready to fly.
#[derive(Clone, Debug, PartialEq)]
pub struct Optimum {
    pub name: String,
    pub a2: f64,
    pub a1: f64,
    pub omega0: f64,
    pub design: Design,
    pub value: Option<f64>,
    /// No design seen met the constraints: this is the least-violating one.
    pub infeasible: bool,
    /// What it breaks (empty when feasible).
    pub breaks: String,
}

fn breach_text(b: &[sosmc::fastest::Breach]) -> String {
    b.iter()
        .map(|b| b.text.as_str())
        .collect::<Vec<_>>()
        .join("; ")
}

impl Answer {
    /// Every prototype and preset shape: at the fixed ω0 (first question) or
    /// at its fastest ω0 (second).
    pub fn lines(&self) -> Vec<Line> {
        match self {
            Answer::AtSpeed(f) => {
                let met = if f.constraints.none() {
                    "none asked"
                } else {
                    "met"
                };
                f.candidates
                    .iter()
                    .map(|c| Line {
                        name: c.name.clone(),
                        a2: c.a2,
                        a1: c.a1,
                        omega0: Some(f.omega0),
                        value: Some(c.cost),
                        constraints: if c.feasible() {
                            met.into()
                        } else {
                            breach_text(&c.breaches)
                        },
                        feasible: c.feasible(),
                    })
                    .collect()
            }
            Answer::Fastest(v) => v
                .iter()
                .map(|f| Line {
                    name: f.name.clone(),
                    a2: f.a2,
                    a1: f.a1,
                    omega0: f.omega0,
                    value: f.rmse.map(|[x, y]| x + y),
                    constraints: if f.omega0.is_some() {
                        "met".into()
                    } else {
                        f.why.clone()
                    },
                    feasible: f.omega0.is_some(),
                })
                .collect(),
        }
    }

    /// The answer: the optimum shape at ω0, or the fastest shape at its
    /// fastest speed; the least-violating design, flagged, when none is
    /// feasible (the fastest question's at its slowest speed).
    pub fn optimum(&self) -> Option<Optimum> {
        match self {
            Answer::AtSpeed(f) => Some(Optimum {
                name: f.best.name.clone(),
                a2: f.best.a2,
                a1: f.best.a1,
                omega0: f.omega0,
                design: custom(f.best.a2, f.best.a1, f.omega0).ok()?,
                value: Some(f.best.cost),
                infeasible: f.infeasible,
                breaks: breach_text(&f.best.breaches),
            }),
            Answer::Fastest(v) => {
                let (i, infeasible) = fastest_of(v)?;
                let f = &v[i];
                let w = f.omega0.unwrap_or(Range::default().lo);
                Some(Optimum {
                    name: f.name.clone(),
                    a2: f.a2,
                    a1: f.a1,
                    omega0: w,
                    design: custom(f.a2, f.a1, w).ok()?,
                    value: f.rmse.map(|[x, y]| x + y),
                    infeasible,
                    breaks: if infeasible {
                        f.why.clone()
                    } else {
                        String::new()
                    },
                })
            }
        }
    }
}

enum Running {
    Idle,
    /// On a thread (natively): its events are the flights so far.
    Thread(JobHandle<usize, Answer>),
    Frames(Box<Replay>),
}

/// The questions' state.
pub struct Questions {
    pub settings: QuestionSettings,
    /// The job of the answer shown (or under way).
    pub asked: Option<Job>,
    pub answer: Option<Answer>,
    /// Why the last job failed or stopped.
    pub note: Option<String>,
    running: Running,
    flown: usize,
    backend: Background,
    started: Option<Instant>,
    elapsed: f64,
}

impl Default for Questions {
    fn default() -> Self {
        Self {
            settings: QuestionSettings::default(),
            asked: None,
            answer: None,
            note: None,
            running: Running::Idle,
            flown: 0,
            backend: Background::Threads,
            started: None,
            elapsed: 0.0,
        }
    }
}

impl Questions {
    /// Asks question `q` of B's scenario, `cost` the optimiser's (on a
    /// thread natively, in frames on wasm32 or when `frames`); the refusal
    /// otherwise, and then nothing changes.
    pub fn start(
        &mut self,
        q: Question,
        lab: &Lab,
        cost: Result<Cost, String>,
        frames: bool,
    ) -> Result<(), String> {
        let job = self.settings.job(q, lab.scenario(Side::B), cost)?;
        self.stop();
        self.answer = None;
        self.note = None;
        self.flown = 0;
        self.started = Some(Instant::now());
        self.elapsed = 0.0;
        self.asked = Some(job.clone());
        // In the browser the questions have no worker: frames.
        if Background::asked(frames) == Background::Threads {
            match start_thread(job.clone()) {
                Ok(t) => {
                    self.running = Running::Thread(t);
                    self.backend = Background::Threads;
                    return Ok(());
                }
                Err(e) => self.note = Some(format!("no thread could start ({e}): in frames")),
            }
        }
        self.running = Running::Frames(Box::new(Replay::new(job)));
        self.backend = Background::Frames;
        Ok(())
    }

    /// Stops the job under way; its answer is dropped (a half-run search
    /// has no answer to give).
    pub fn stop(&mut self) {
        match std::mem::replace(&mut self.running, Running::Idle) {
            Running::Idle => {}
            Running::Thread(mut t) => {
                // Its runner flies nothing more; the answer is dropped with it.
                t.cancel();
                self.note = Some("stopped: no answer".into());
            }
            Running::Frames(_) => self.note = Some("stopped: no answer".into()),
        }
    }

    pub fn running(&self) -> bool {
        !matches!(self.running, Running::Idle)
    }

    /// Threads, or frames (in the browser the questions have no worker).
    pub fn backend(&self) -> Background {
        self.backend
    }

    /// Flights so far and at most.
    pub fn progress(&self) -> (usize, usize) {
        (self.flown, self.asked.as_ref().map_or(0, Job::flights))
    }

    /// Wall time of the job, s (frozen once it ended).
    pub fn elapsed(&self) -> f64 {
        self.elapsed
    }

    /// Takes what the job did since the last frame. Returns whether it still runs.
    pub fn tick(&mut self) -> bool {
        let done = match &mut self.running {
            Running::Idle => return false,
            Running::Thread(t) => {
                let mut done = None;
                for e in t.poll() {
                    match e {
                        JobEvent::Progress(n) => self.flown = n,
                        JobEvent::Done(r) => done = Some(r),
                        JobEvent::Failed(e) => done = Some(Err(e)),
                    }
                }
                done
            }
            Running::Frames(r) => {
                let out = r.step(FRAME_BUDGET_MS);
                self.flown = r.memo.borrow().len();
                out
            }
        };
        if let Some(t0) = self.started {
            self.elapsed = t0.elapsed().as_secs_f64();
        }
        if let Some(r) = done {
            match r {
                Ok(a) => self.answer = Some(a),
                Err(e) => self.note = Some(e),
            }
            self.running = Running::Idle;
        }
        self.running()
    }

    /// The design to apply, or why not.
    pub fn check_apply(&self) -> Result<Optimum, String> {
        if self.running() {
            return Err("the question is still being answered".into());
        }
        self.answer
            .as_ref()
            .ok_or("no question has been answered yet")?
            .optimum()
            .ok_or_else(|| "the answer has no design".into())
    }

    /// Gives `side` the answer's design (x–θ, y–φ linked), which re-runs it.
    pub fn apply(&self, lab: &mut Lab, side: Side) -> Result<(), String> {
        let o = self.check_apply()?;
        lab.set(
            side,
            crate::model::lab::with_design(lab.scenario(side), o.design),
        )?;
        Ok(())
    }

    /// B's scenario changed (other than its x–θ design) since this job ran.
    pub fn stale(&self, lab: &Lab) -> bool {
        self.asked.as_ref().is_some_and(|j| {
            let mut b = lab.scenario(Side::B).clone();
            b.controller.kind = sosmc::ControllerKind::Sosmc;
            b.record_every = u32::MAX;
            !super::sweep::same_context(j.base(), &b)
        })
    }

    /// `state().study.question`.
    pub fn hook_state(&self, lab: &Lab) -> serde_json::Value {
        use serde_json::json;
        let finite = |v: Option<f64>| v.filter(|x| x.is_finite());
        let (flown, total) = self.progress();
        let s = &self.settings;
        json!({
            "running": self.running(),
            "backend": self.backend.key(),
            "question": self.asked.as_ref().map(|j| j.question().key()),
            "flown": flown,
            "flights": total,
            "elapsed_ms": self.elapsed * 1e3,
            "note": self.note,
            "stale": self.stale(lab),
            "settings": {
                "omega0": s.omega0, "max_evals": s.max_evals, "tilt_bound": s.tilt_bound,
                "max_tilt": s.max_tilt, "realisable": s.realisable, "settled": s.settled,
            },
            "optimum": self.answer.as_ref().and_then(Answer::optimum).map(|o| json!({
                "name": o.name, "a2": o.a2, "a1": o.a1, "omega0": o.omega0,
                "design": o.design, "value": finite(o.value), "infeasible": o.infeasible,
                "breaks": o.breaks,
            })),
            "lines": self.answer.as_ref().map(|a| a.lines().iter().map(|l| json!({
                "name": l.name, "a2": l.a2, "a1": l.a1, "omega0": l.omega0,
                "value": finite(l.value), "feasible": l.feasible, "constraints": l.constraints,
            })).collect::<Vec<_>>()),
        })
    }
}

/// The job on a thread: one run serially, a longer batch on every core; a
/// stop makes its runner fly nothing more (the answer is dropped). Each
/// batch reports the flights so far.
fn start_thread(asked: Job) -> Result<JobHandle<usize, Answer>, String> {
    job::on_thread(
        "sosmc-question",
        "the question's thread stopped with an error",
        Stop::BetweenSteps,
        move |ctx| {
            let batch = ctx.runner();
            let flown = Cell::new(0usize);
            let runner = |spec: &Spec| -> Vec<Row> {
                if ctx.stopped() {
                    // Stopped: fly nothing more (the answer is dropped).
                    return Vec::new();
                }
                let rows = batch(spec);
                flown.set(flown.get() + rows.len());
                ctx.emit(flown.get());
                rows
            };
            asked.run(&runner)
        },
    )
}

/// The key of run `i` of a job's batch: its x–θ design's exact numbers (the
/// rest of the scenario is the job's base, the same for every flight).
fn key_of(spec: &Spec, i: usize) -> String {
    match spec {
        Spec::List(v) => v
            .get(i)
            .map(|v| format!("{:?}", v.scenario.controller.placement.x_theta))
            .unwrap_or_default(),
        _ => serde_json::to_string(spec).unwrap_or_default() + &i.to_string(),
    }
}

/// A job run in frames by replaying it with its flights remembered.
pub struct Replay {
    job: Job,
    memo: RefCell<HashMap<String, Row>>,
}

impl Replay {
    pub fn new(job: Job) -> Self {
        Self {
            job,
            memo: RefCell::new(HashMap::new()),
        }
    }

    /// Replays the job, flying new runs for up to `budget_ms` (at least
    /// one). Some(answer) when it ran to its end.
    pub fn step(&mut self, budget_ms: f64) -> Option<Result<Answer, String>> {
        let t0 = Instant::now();
        let flown = Cell::new(0usize);
        let cut = Cell::new(false);
        let runner = |spec: &Spec| -> Vec<Row> {
            let mut rows = Vec::with_capacity(spec.len());
            for i in 0..spec.len() {
                if cut.get() {
                    return Vec::new();
                }
                let key = key_of(spec, i);
                if let Some(r) = self.memo.borrow().get(&key) {
                    rows.push(r.clone());
                    continue;
                }
                if flown.get() > 0 && t0.elapsed().as_secs_f64() * 1e3 >= budget_ms {
                    cut.set(true);
                    return Vec::new();
                }
                let Some(r) = run_one(spec, i) else {
                    return Vec::new();
                };
                flown.set(flown.get() + 1);
                self.memo.borrow_mut().insert(key, r.clone());
                rows.push(r);
            }
            rows
        };
        let out = self.job.run(&runner);
        (!cut.get()).then_some(out)
    }
}

/// The side an answer is applied to, as the hook names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
pub enum ApplyTo {
    #[serde(rename = "a")]
    A,
    #[serde(rename = "b")]
    B,
}

impl ApplyTo {
    pub fn side(self) -> Side {
        match self {
            ApplyTo::A => Side::A,
            ApplyTo::B => Side::B,
        }
    }
}

/// `{"study": {"question": {...}}}`: the settings (fields left out change
/// nothing), then stop, ask, apply. Unknown fields are refused.
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct QuestionCommand {
    pub omega0: Option<f64>,
    pub max_evals: Option<usize>,
    pub tilt_bound: Option<bool>,
    pub max_tilt: Option<f64>,
    pub realisable: Option<bool>,
    pub settled: Option<bool>,
    /// Ask this question (after the settings above).
    pub ask: Option<Question>,
    /// Answer it in frames even where a thread exists.
    pub frames: bool,
    pub stop: bool,
    /// Give this side the answer's design.
    pub apply: Option<ApplyTo>,
}

impl QuestionCommand {
    pub fn settings(&self, now: QuestionSettings) -> QuestionSettings {
        QuestionSettings {
            omega0: self.omega0.unwrap_or(now.omega0),
            max_evals: self.max_evals.unwrap_or(now.max_evals),
            tilt_bound: self.tilt_bound.unwrap_or(now.tilt_bound),
            max_tilt: self.max_tilt.unwrap_or(now.max_tilt),
            realisable: self.realisable.unwrap_or(now.realisable),
            settled: self.settled.unwrap_or(now.settled),
        }
    }

    /// Whether the command changes a setting.
    pub fn touches(&self) -> bool {
        self.omega0.is_some()
            || self.max_evals.is_some()
            || self.tilt_bound.is_some()
            || self.max_tilt.is_some()
            || self.realisable.is_some()
            || self.settled.is_some()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_job_is_a_serde_message_that_refuses_unknown_fields() {
        let s = QuestionSettings::default();
        for q in [Question::AtSpeed, Question::Fastest] {
            let job = s
                .job(q, &Scenario::default(), Ok(Cost::default()))
                .expect("the defaults are a job");
            let text = serde_json::to_string(&job).expect("serialises");
            let back: Job = serde_json::from_str(&text).expect("reads back");
            assert_eq!(back, job);
            let mut v: serde_json::Value = serde_json::from_str(&text).expect("JSON");
            v["bogus"] = 1.into();
            let e = serde_json::from_value::<Job>(v).expect_err("an unknown field");
            assert!(e.to_string().contains("bogus"), "{e}");
        }
        // Constraints on their own refuse unknown fields too.
        let e = serde_json::from_str::<Constraints>(r#"{"max_tilt": 0.1, "tilt": 1}"#)
            .expect_err("unknown");
        assert!(e.to_string().contains("tilt"), "{e}");
    }

    #[test]
    fn bad_settings_are_refused_by_name_before_anything_flies() {
        let b = Scenario::default();
        let s = QuestionSettings {
            omega0: 0.0,
            ..QuestionSettings::default()
        };
        let e = s
            .job(Question::AtSpeed, &b, Ok(Cost::default()))
            .unwrap_err();
        assert!(e.starts_with("omega0"), "{e}");
        // ω0 is not the fastest question's: it is not refused there.
        assert!(s.job(Question::Fastest, &b, Ok(Cost::default())).is_ok());
        let s = QuestionSettings {
            max_tilt: -1.0,
            ..QuestionSettings::default()
        };
        let e = s
            .job(Question::Fastest, &b, Ok(Cost::default()))
            .unwrap_err();
        assert!(e.starts_with("max-tilt"), "{e}");
        let s = QuestionSettings {
            max_evals: 3,
            ..QuestionSettings::default()
        };
        let e = s
            .job(Question::AtSpeed, &b, Ok(Cost::default()))
            .unwrap_err();
        assert!(e.starts_with("max_evals"), "{e}");
        let e = QuestionSettings::default()
            .job(Question::AtSpeed, &b, Err("every weight is 0".into()))
            .unwrap_err();
        assert!(e.starts_with("cost"), "{e}");
    }
}
