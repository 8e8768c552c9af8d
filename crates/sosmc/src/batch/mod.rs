//! Many runs at once: what a batch is, how its runs are numbered, sliced into
//! shards and reduced to one row each.
//!
//! A batch is a [`Spec`]: a list of named scenarios, a base scenario and a list
//! of patches, or a Monte Carlo study ([`crate::montecarlo`]). Every run of it
//! has an index `0..len`, and everything about run `i` (its scenario, its random
//! draws) is a function of the spec and `i` alone. That is what makes a batch
//! reproducible whatever runs it: one thread or many, native or wasm32, one
//! machine or a shard per machine. This module has no threads: the CLI's thread
//! pool (`sosmc-batch`), the lab's web workers and a future Python package all
//! call [`run_one`] on indices they choose and put the rows back in index order.

mod output;
mod shard;
mod summary;

pub use output::{Format, Header, Merged, Part, PartFile, merge, merge_files, sidecar_name};
pub use shard::Shard;
pub use summary::{GroupSummary, Stat, groups, quantile, summarise};

pub use crate::job::{Job, Variant};

use crate::montecarlo::MonteCarlo;
use crate::scenario::{Scenario, ScenarioError};
use crate::sim::Outcome;
use crate::sweep::Sweep;
use crate::table::{Reading, metric_rows};
use serde::{Deserialize, Serialize};
use serde_json::Value;

/// What a batch runs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Spec {
    /// Each scenario once, in order.
    List(Vec<Variant>),
    /// One base scenario with each patch merged onto it (RFC 7386, with the
    /// form replacement of [`crate::patch::apply`]); a patch the scenario
    /// refuses gives an `invalid` row, not an error of the whole batch.
    Patches {
        base: Box<Scenario>,
        patches: Vec<(String, Value)>,
    },
    /// Plants drawn around nominal, every variant flown on the same draws.
    MonteCarlo(MonteCarlo),
    /// A grid over two parameters of the x–θ polynomial.
    Sweep(Box<Sweep>),
}

impl Spec {
    /// Which study this is: the `kind` of a part's header.
    pub fn kind(&self) -> &'static str {
        match self {
            Spec::List(_) | Spec::Patches { .. } => "batch",
            Spec::MonteCarlo(_) => "montecarlo",
            Spec::Sweep(_) => "sweep",
        }
    }

    /// Runs in the whole batch.
    pub fn len(&self) -> usize {
        match self {
            Spec::List(v) => v.len(),
            Spec::Patches { patches, .. } => patches.len(),
            Spec::MonteCarlo(mc) => mc.len(),
            Spec::Sweep(sw) => sw.len(),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The names of the per-run parameter columns (the Monte Carlo draw's
    /// plant values; none for a list or patches).
    pub fn param_columns(&self) -> Vec<String> {
        match self {
            Spec::List(_) | Spec::Patches { .. } => Vec::new(),
            Spec::MonteCarlo(mc) => mc.param_columns(),
            Spec::Sweep(sw) => sw.param_columns(),
        }
    }

    /// Run `index`, as it would be simulated (with the scenario's own
    /// `record_every`, so the lab can load it into the 3D view and plots).
    pub fn job(&self, index: usize) -> Option<Job> {
        if index >= self.len() {
            return None;
        }
        Some(match self {
            Spec::List(v) => Job {
                index,
                group: v[index].name.clone(),
                params: Vec::new(),
                scenario: Ok(v[index].scenario.clone()),
            },
            Spec::Patches { base, patches } => Job {
                index,
                group: patches[index].0.clone(),
                params: Vec::new(),
                scenario: crate::patch::apply(base, &patches[index].1),
            },
            Spec::MonteCarlo(mc) => mc.job(index),
            Spec::Sweep(sw) => sw.job(index),
        })
    }

    /// FNV-1a of the spec's JSON and the crate version: parts of one batch
    /// carry the same fingerprint, parts of another (or of another build of
    /// the model) do not, so [`merge`] can refuse to mix them.
    pub fn fingerprint(&self) -> String {
        let text = serde_json::to_string(self).unwrap_or_default();
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for b in env!("CARGO_PKG_VERSION")
            .bytes()
            .chain([0])
            .chain(text.bytes())
        {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
        format!("{h:016x}")
    }

    /// The header a part of this batch carries (`shard` None for the whole).
    pub fn header(&self, shard: Option<Shard>) -> Header {
        Header {
            kind: self.kind().to_string(),
            version: env!("CARGO_PKG_VERSION").to_string(),
            fingerprint: self.fingerprint(),
            runs: self.len(),
            shard,
            params: self.param_columns(),
            metrics: metric_keys(),
        }
    }
}

/// How one run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Flew the whole duration.
    Ok,
    /// Stopped early by the divergence checks; its metrics cover the run up to there.
    Diverged,
    /// The scenario was refused (a patch made it invalid); no metrics.
    Invalid,
    /// The SOSMC's designed polynomial is not Hurwitz. It is flown anyway (to
    /// show what that does); its metrics, if it lasted, and its divergence
    /// reason, if it did not, are kept.
    Unstable,
}

impl Status {
    pub fn name(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Diverged => "diverged",
            Status::Invalid => "invalid",
            Status::Unstable => "unstable",
        }
    }

    pub fn from_name(s: &str) -> Option<Self> {
        match s {
            "ok" => Some(Status::Ok),
            "diverged" => Some(Status::Diverged),
            "invalid" => Some(Status::Invalid),
            "unstable" => Some(Status::Unstable),
            _ => None,
        }
    }
}

/// One metric of one run: a number, a step that never settled (worse than any
/// number), or nothing to measure.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Cell {
    Value(f64),
    Never,
    Absent,
}

impl Cell {
    /// The number to rank, lower is better: `Never` is +∞.
    pub fn score(self) -> Option<f64> {
        match self {
            Cell::Value(v) => Some(v),
            Cell::Never => Some(f64::INFINITY),
            Cell::Absent => None,
        }
    }

    /// CSV text: the shortest round-trip number, `inf` for a step that never
    /// settled, or empty. `inf` rather than a word: it is how the step ranks
    /// ([`Cell::score`]: +∞, a settling time that never ends), and pandas and
    /// numpy read it as a number, so the column stays numeric (with a word it
    /// would come back as text); the JSON form keeps `"never"`, JSON having no ∞.
    pub fn text(self) -> String {
        match self {
            Cell::Value(v) => v.to_string(),
            Cell::Never => "inf".into(),
            Cell::Absent => String::new(),
        }
    }

    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "" => Some(Cell::Absent),
            "never" => Some(Cell::Never),
            _ => s.parse().ok().map(Cell::Value),
        }
    }
}

impl From<Reading> for Cell {
    fn from(r: Reading) -> Self {
        match r {
            Reading::Value(v) => Cell::Value(v),
            Reading::Never => Cell::Never,
            Reading::Absent => Cell::Absent,
        }
    }
}

impl Serialize for Cell {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            // JSON has no ∞ or NaN: a non-finite value (a metric of a run that
            // blew up) is written as null, like an absent one.
            Cell::Value(v) if v.is_finite() => s.serialize_f64(*v),
            Cell::Value(_) | Cell::Absent => s.serialize_none(),
            Cell::Never => s.serialize_str("never"),
        }
    }
}

impl<'de> Deserialize<'de> for Cell {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        match Value::deserialize(d)? {
            Value::Null => Ok(Cell::Absent),
            Value::String(s) if s == "never" => Ok(Cell::Never),
            Value::Number(n) => n
                .as_f64()
                .map(Cell::Value)
                .ok_or_else(|| serde::de::Error::custom("metric is not a number")),
            other => Err(serde::de::Error::custom(format!(
                "a metric must be a number, null or \"never\", not {other}"
            ))),
        }
    }
}

/// The outcome and metrics of one run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// Index in the whole batch.
    pub run: usize,
    pub group: String,
    pub params: Vec<f64>,
    pub status: Status,
    /// When a diverged run stopped, s.
    pub stopped_at: Option<f64>,
    /// Why a run diverged or was refused; empty when it flew.
    pub reason: String,
    /// Values of [`metric_keys`], in order.
    pub metrics: Vec<Cell>,
}

impl Row {
    /// The value of the metric `key` (as [`metric_keys`] names it).
    pub fn metric(&self, key: &str) -> Option<Cell> {
        let i = crate::table::catalogue()
            .iter()
            .position(|r| r.key == key)?;
        self.metrics.get(i).copied()
    }

    /// The metric `key` as a number: None when it is absent or never reached.
    pub fn value(&self, key: &str) -> Option<f64> {
        match self.metric(key)? {
            Cell::Value(v) => Some(v),
            _ => None,
        }
    }
}

/// The metric columns of every row: the keys of [`metric_rows`] (`rmse.x`,
/// `settling_time.y`, `peak_tilt.phi`, …), the names `sosmc compare --json` uses.
pub fn metric_keys() -> Vec<String> {
    crate::table::catalogue()
        .iter()
        .map(|r| r.key.clone())
        .collect()
}

/// Simulates run `index` of `spec` and reduces it to its row. The trajectory
/// is not kept (only the first and last samples are stored), which changes
/// nothing simulated: sampling is a record of the run, not a part of it.
/// `None` only for an index past the end.
pub fn run_one(spec: &Spec, index: usize) -> Option<Row> {
    let job = spec.job(index)?;
    Some(run_job(job))
}

/// Simulates one job and reduces it to its row.
pub fn run_job(job: Job) -> Row {
    match prepared(&job) {
        Ok(sc) => {
            let r = crate::sim::run(&sc);
            row_of(job, &sc, r, true)
        }
        Err(reason) => invalid_row(&job, reason),
    }
}

/// Simulates one job with `ctl` as the law instead of the scenario's own (a
/// law from outside the core, such as Python's `controller=` object), reduced
/// to its row as [`run_job`] does: the same plant, loop, checks and metrics
/// ([`crate::run_with_controller`], which resets `ctl` first). The scenario's
/// SOSMC design does not fly, so no row is [`Status::Unstable`].
pub fn run_job_with<C: crate::Controller>(job: Job, ctl: &mut C) -> Row {
    match prepared(&job) {
        Ok(sc) => {
            let r = crate::sim::run_with_controller(&sc, ctl, crate::sim::RunOptions::default());
            row_of(job, &sc, r, false)
        }
        Err(reason) => invalid_row(&job, reason),
    }
}

/// The job's scenario as a batch flies it (no trajectory kept), or why it
/// is refused.
fn prepared(job: &Job) -> Result<Scenario, String> {
    match &job.scenario {
        Ok(sc) => {
            let mut sc = sc.clone();
            sc.record_every = u32::MAX;
            Ok(sc)
        }
        Err(e) => Err(e.to_string()),
    }
}

fn invalid_row(job: &Job, reason: String) -> Row {
    Row {
        run: job.index,
        group: job.group.clone(),
        params: job.params.clone(),
        status: Status::Invalid,
        stopped_at: None,
        reason,
        metrics: vec![Cell::Absent; crate::table::catalogue().len()],
    }
}

/// The row of a job flown as `sc` with result `r`; `own_law`: by the
/// scenario's own controller (whose SOSMC design can make the row unstable).
fn row_of(
    job: Job,
    sc: &Scenario,
    r: Result<crate::sim::SimResult, ScenarioError>,
    own_law: bool,
) -> Row {
    let r = match r {
        Ok(r) => r,
        Err(e) => return invalid_row(&job, e.to_string()),
    };
    let unstable = own_law
        && sc.controller.kind == crate::scenario::ControllerKind::Sosmc
        && !r.design_stable();
    let (status, stopped_at, reason) = match r.outcome {
        Outcome::Completed => (Status::Ok, None, String::new()),
        Outcome::Diverged { t, reason, .. } => (Status::Diverged, Some(t), reason),
    };
    let status = if unstable { Status::Unstable } else { status };
    Row {
        run: job.index,
        group: job.group,
        params: job.params,
        status,
        stopped_at,
        reason,
        metrics: metric_rows(&r.metrics)
            .into_iter()
            .map(|m| m.reading.into())
            .collect(),
    }
}

/// Simulates the jobs and reduces each to its row, in the order given: the
/// runs the lockstep step covers advance `lanes` at a time
/// ([`crate::lockstep`]; the same rows, bit for bit), the others one by one;
/// `lanes` = 1 flies every run one at a time.
pub fn run_jobs(jobs: Vec<Job>, lanes: usize) -> Vec<Row> {
    let prepared: Vec<Result<Scenario, String>> = jobs.iter().map(prepared).collect();
    let flown: Vec<&Scenario> = prepared.iter().filter_map(|p| p.as_ref().ok()).collect();
    let mut results =
        crate::lockstep::run_all(&flown, lanes, crate::sim::RunOptions::default()).into_iter();
    jobs.into_iter()
        .zip(prepared)
        .map(|(job, p)| match p {
            Ok(sc) => match results.next() {
                Some(r) => row_of(job, &sc, r, true),
                None => invalid_row(&job, "the run gave no result".into()),
            },
            Err(reason) => invalid_row(&job, reason),
        })
        .collect()
}

/// Runs the given indices on this thread, in the order given (the
/// single-threaded reference every parallel runner must agree with), in
/// lockstep groups of [`crate::lockstep::DEFAULT_LANES`] where the runs
/// qualify (the same rows as one at a time: [`run_serial_lanes`] with 1).
pub fn run_serial(spec: &Spec, indices: impl IntoIterator<Item = usize>) -> Vec<Row> {
    run_serial_lanes(spec, indices, crate::lockstep::DEFAULT_LANES)
}

/// [`run_serial`] on `lanes` lanes (1: every run one at a time, the scalar path).
pub fn run_serial_lanes(
    spec: &Spec,
    indices: impl IntoIterator<Item = usize>,
    lanes: usize,
) -> Vec<Row> {
    let jobs = indices.into_iter().filter_map(|i| spec.job(i)).collect();
    run_jobs(jobs, lanes)
}
