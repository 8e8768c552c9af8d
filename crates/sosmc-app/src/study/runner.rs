//! Runs a batch off the frame and hands its rows to the view as they come.
//!
//! The view owns one [`Runner`] and calls [`Runner::poll`] every frame; the
//! runner never blocks the frame. Where the runs happen depends on the
//! platform ([`Background`]):
//!
//! - the platform's pool ([`crate::platform::pool::Pool`]): natively a
//!   background thread on every core, one chunk of indices at a time, so rows
//!   stream in while it runs and a cancel keeps every run that finished; in
//!   the browser web workers;
//! - otherwise (no pool starts, or for the runs left when a web worker
//!   fails, or on request) a few runs of [`sosmc::batch::run_one`] inside
//!   each frame, ~[`FRAME_BUDGET_MS`] of them, so the page never freezes.
//!
//! May import: the platform's pool and backgrounds, the core.
//!
//! Every row depends only on the spec and its index, so whatever ran it, the
//! rows put back in index order are the same (the tests compare them with
//! [`sosmc::batch::run_serial`]).

use crate::platform::background::{Background, FRAME_BUDGET_MS};
use crate::platform::pool::{Pool, PoolState};
use sosmc::batch::{Row, Spec, run_one};
use std::collections::{HashSet, VecDeque};
use std::sync::Arc;
use web_time::Instant;

/// What one [`Runner::poll`] saw.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Poll {
    /// Rows received by this poll (now in [`Runner::rows`]).
    pub new_rows: usize,
    /// Runs finished so far (a thread pool counts a run before its chunk's rows arrive).
    pub done: usize,
    /// Runs asked for.
    pub total: usize,
}

/// The backend's own state while it runs.
enum Job {
    Idle,
    /// The platform's pool: threads natively, web workers in the browser.
    Pool(Pool),
    Frames(VecDeque<usize>),
}

/// One study's runs: start, poll each frame, cancel.
pub struct Runner {
    spec: Option<Arc<Spec>>,
    /// The indices asked for, in the order given.
    indices: Vec<usize>,
    /// Rows received, in index order.
    rows: Vec<Row>,
    job: Job,
    backend: Background,
    workers: usize,
    started: Option<Instant>,
    /// Wall time from start to the last row, s (frozen once finished).
    elapsed: f64,
    cancelled: bool,
    /// Why a backend could not be used (the runs went on elsewhere), or why runs were lost.
    note: Option<String>,
}

impl Default for Runner {
    fn default() -> Self {
        Self {
            spec: None,
            indices: Vec::new(),
            rows: Vec::new(),
            job: Job::Idle,
            backend: Background::Frames,
            workers: 0,
            started: None,
            elapsed: 0.0,
            cancelled: false,
            note: None,
        }
    }
}

impl Runner {
    /// Starts `indices` of `spec` on the platform's pool, dropping any
    /// study under way (it is cancelled first); in frames when no pool
    /// starts. Indices past the end are skipped.
    pub fn start(&mut self, spec: Arc<Spec>, indices: Vec<usize>) {
        self.reset(spec, indices);
        let Some(spec) = self.spec.clone() else {
            return;
        };
        match Pool::start(&spec, &self.indices) {
            Ok(pool) => {
                self.workers = pool.worker_count();
                self.job = Job::Pool(pool);
                self.backend = Pool::BACKEND;
            }
            Err(e) => {
                self.note = Some(format!("{e}: running in frames"));
                self.start_frames_here();
            }
        }
    }

    /// Starts on the frame backend whatever the platform (what wasm32 falls
    /// back to; natively it lets the tests drive that path).
    pub fn start_frames(&mut self, spec: Arc<Spec>, indices: Vec<usize>) {
        self.reset(spec, indices);
        self.start_frames_here();
    }

    fn start_frames_here(&mut self) {
        self.job = Job::Frames(self.indices.iter().copied().collect());
        self.backend = Background::Frames;
    }

    fn reset(&mut self, spec: Arc<Spec>, indices: Vec<usize>) {
        self.cancel();
        let len = spec.len();
        self.indices = indices.into_iter().filter(|&i| i < len).collect();
        self.spec = Some(spec);
        self.rows.clear();
        self.job = Job::Idle;
        self.backend = Background::Frames;
        self.workers = 0;
        self.started = Some(Instant::now());
        self.elapsed = 0.0;
        self.cancelled = false;
        self.note = None;
    }

    /// Takes what finished since the last call (for the frame backend: runs
    /// up to [`FRAME_BUDGET_MS`] now, at least one). Cheap when idle.
    pub fn poll(&mut self) -> Poll {
        let mut new: Vec<Row> = Vec::new();
        let mut finished = false;
        match &mut self.job {
            Job::Idle => {}
            Job::Pool(pool) => {
                let state;
                (new, state) = pool.take_rows();
                match state {
                    PoolState::Running => {}
                    PoolState::Finished { lost } => {
                        finished = true;
                        if lost.is_some() {
                            self.note = lost;
                        }
                    }
                    PoolState::Failed(e) => {
                        // Finish what the pool did not on the frame backend.
                        let mut have: HashSet<usize> = self.rows.iter().map(|r| r.run).collect();
                        have.extend(new.iter().map(|r| r.run));
                        let rest: VecDeque<usize> = self
                            .indices
                            .iter()
                            .copied()
                            .filter(|i| !have.contains(i))
                            .collect();
                        self.note = Some(format!(
                            "a web worker failed ({e}): the rest runs in frames"
                        ));
                        self.backend = Background::Frames;
                        self.workers = 0;
                        self.job = Job::Frames(rest);
                    }
                }
            }
            Job::Frames(queue) => {
                if let Some(spec) = &self.spec {
                    let t0 = Instant::now();
                    while let Some(i) = queue.pop_front() {
                        new.extend(run_one(spec, i));
                        if t0.elapsed().as_secs_f64() * 1e3 >= FRAME_BUDGET_MS {
                            break;
                        }
                    }
                }
                finished = queue.is_empty();
            }
        }
        let new_rows = new.len();
        if new_rows > 0 {
            self.rows.append(&mut new);
            // Mostly in order already: the sort merges a few sorted runs.
            self.rows.sort_by_key(|r| r.run);
        }
        if !matches!(self.job, Job::Idle)
            && let Some(t0) = self.started
        {
            self.elapsed = t0.elapsed().as_secs_f64();
        }
        if finished {
            self.job = Job::Idle;
        }
        Poll {
            new_rows,
            done: self.done(),
            total: self.total(),
        }
    }

    /// Stops the study: runs under way finish (a thread pool's rows still
    /// arrive through [`Runner::poll`]), no new run starts.
    pub fn cancel(&mut self) {
        if self.finished() {
            return;
        }
        self.cancelled = true;
        match &mut self.job {
            Job::Idle => {}
            Job::Pool(pool) => pool.cancel(),
            Job::Frames(queue) => queue.clear(),
        }
    }

    /// Nothing is running (never started, done, or cancelled and drained).
    pub fn finished(&self) -> bool {
        matches!(self.job, Job::Idle)
    }

    /// Whether the last study was cancelled.
    pub fn cancelled(&self) -> bool {
        self.cancelled
    }

    /// Runs finished so far.
    pub fn done(&self) -> usize {
        match &self.job {
            Job::Pool(pool) => pool.done().max(self.rows.len()),
            Job::Idle | Job::Frames(_) => self.rows.len(),
        }
    }

    /// Runs asked for.
    pub fn total(&self) -> usize {
        self.indices.len()
    }

    /// Rows received so far, in index order.
    pub fn rows(&self) -> &[Row] {
        &self.rows
    }

    /// The spec of the last study started.
    pub fn spec(&self) -> Option<&Arc<Spec>> {
        self.spec.as_ref()
    }

    pub fn backend(&self) -> Background {
        self.backend
    }

    /// The backend as the progress bars name it: `threads ×2`, `frames`.
    pub fn backend_label(&self) -> String {
        self.backend.counted(self.worker_count())
    }

    /// Threads or workers computing (0 on the frame backend).
    pub fn worker_count(&self) -> usize {
        self.workers
    }

    /// Wall time since the start, s (frozen when it finished).
    pub fn elapsed(&self) -> f64 {
        self.elapsed
    }

    /// A fallback or failure to mention beside the progress bar.
    pub fn note(&self) -> Option<&str> {
        self.note.as_deref()
    }
}

impl Drop for Runner {
    /// A study nobody will read stops (its thread ends after the runs under way).
    fn drop(&mut self) {
        self.cancel();
    }
}
