//! Runs a batch off the frame and hands its rows to the view as they come.
//!
//! The view owns one [`Runner`] and calls [`Runner::poll`] every frame; the
//! runner never blocks the frame. Where the runs happen depends on the
//! platform ([`Background`]):
//!
//! - native: a background `std::thread` calling [`sosmc_batch::run`] on every
//!   core, one chunk of indices at a time, so rows stream in while it runs and
//!   a cancel keeps every run that finished;
//! - wasm32: web workers (`crate::platform::workers::Workers`, built for wasm32 only) when they start, and
//!   otherwise (or for the runs left when a worker fails) a few runs of
//!   [`sosmc::batch::run_one`] inside each frame, ~[`FRAME_BUDGET_MS`] of them,
//!   so the page never freezes.
//!
//! Every row depends only on the spec and its index, so whatever ran it, the
//! rows put back in index order are the same (the tests compare them with
//! [`sosmc::batch::run_serial`]).

use crate::platform::background::{Background, FRAME_BUDGET_MS};
use sosmc::batch::{Row, Spec, run_one};
use std::collections::VecDeque;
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
    #[cfg(not(target_arch = "wasm32"))]
    Threads {
        progress: Arc<sosmc_batch::Progress>,
        rows: std::sync::mpsc::Receiver<Vec<Row>>,
        thread: Option<std::thread::JoinHandle<()>>,
        threads: usize,
    },
    #[cfg(target_arch = "wasm32")]
    Workers(crate::platform::workers::Workers),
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
    /// Starts `indices` of `spec` on the platform's best backend, dropping any
    /// study under way (it is cancelled first). Indices past the end are skipped.
    pub fn start(&mut self, spec: Arc<Spec>, indices: Vec<usize>) {
        self.reset(spec, indices);
        match Background::OFF_FRAME {
            #[cfg(not(target_arch = "wasm32"))]
            Background::Threads => self.start_threads(),
            #[cfg(target_arch = "wasm32")]
            Background::Workers => self.start_workers(),
            _ => self.start_frames_here(),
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

    #[cfg(not(target_arch = "wasm32"))]
    fn start_threads(&mut self) {
        let Some(spec) = self.spec.clone() else {
            return;
        };
        let threads = sosmc_batch::default_threads();
        let progress = Arc::new(sosmc_batch::Progress::new());
        let (tx, rx) = std::sync::mpsc::channel();
        let indices = self.indices.clone();
        let p = progress.clone();
        // A few runs per thread per chunk: rows arrive every few tens of ms,
        // and the pool's start-up per chunk stays negligible beside the runs.
        let chunk = (threads * 4).max(8);
        let spawned = std::thread::Builder::new()
            .name("sosmc-study".into())
            .spawn(move || {
                for part in indices.chunks(chunk) {
                    if p.is_cancelled() {
                        break;
                    }
                    let out = sosmc_batch::run(&spec, part, threads, &p);
                    // The receiver is gone: nobody wants the rows any more.
                    if tx.send(out.rows).is_err() || out.cancelled {
                        break;
                    }
                }
            });
        match spawned {
            Ok(thread) => {
                self.job = Job::Threads {
                    progress,
                    rows: rx,
                    thread: Some(thread),
                    threads,
                };
                self.backend = Background::Threads;
                self.workers = threads;
            }
            Err(e) => {
                self.note = Some(format!("no thread could start ({e}): running in frames"));
                self.job = Job::Frames(self.indices.iter().copied().collect());
                self.backend = Background::Frames;
            }
        }
    }

    #[cfg(target_arch = "wasm32")]
    fn start_workers(&mut self) {
        let text = match &self.spec {
            Some(spec) => serde_json::to_string(&**spec),
            None => return,
        };
        let started = text
            .map_err(|e| e.to_string())
            .and_then(|t| crate::platform::workers::Workers::start(&t, &self.indices, 0));
        match started {
            Ok(w) => {
                self.workers = w.worker_count();
                self.job = Job::Workers(w);
                self.backend = Background::Workers;
            }
            Err(e) => {
                self.note = Some(format!("{e}: running in frames"));
                self.job = Job::Frames(self.indices.iter().copied().collect());
                self.backend = Background::Frames;
            }
        }
    }

    /// Takes what finished since the last call (for the frame backend: runs
    /// up to [`FRAME_BUDGET_MS`] now, at least one). Cheap when idle.
    pub fn poll(&mut self) -> Poll {
        let mut new: Vec<Row> = Vec::new();
        let mut finished = false;
        match &mut self.job {
            Job::Idle => {}
            #[cfg(not(target_arch = "wasm32"))]
            Job::Threads { rows, thread, .. } => loop {
                match rows.try_recv() {
                    Ok(mut r) => new.append(&mut r),
                    Err(std::sync::mpsc::TryRecvError::Empty) => break,
                    Err(std::sync::mpsc::TryRecvError::Disconnected) => {
                        finished = true;
                        // The thread has ended (its sender is dropped); a
                        // panic in it would show here.
                        if let Some(t) = thread.take()
                            && t.join().is_err()
                        {
                            self.note = Some("the study's thread stopped with an error".into());
                        }
                        break;
                    }
                }
            },
            #[cfg(target_arch = "wasm32")]
            Job::Workers(w) => {
                new = w.take_rows();
                if let Some(e) = w.error() {
                    // Finish what the workers did not on the frame backend.
                    w.cancel();
                    let mut have: std::collections::HashSet<usize> =
                        self.rows.iter().map(|r| r.run).collect();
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
                } else if w.finished() {
                    finished = true;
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
            #[cfg(not(target_arch = "wasm32"))]
            Job::Threads { progress, .. } => progress.cancel(),
            #[cfg(target_arch = "wasm32")]
            Job::Workers(w) => w.cancel(),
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
            #[cfg(not(target_arch = "wasm32"))]
            Job::Threads { progress, .. } => progress.done().max(self.rows.len()),
            #[cfg(target_arch = "wasm32")]
            Job::Workers(w) => w.done().max(self.rows.len()),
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
        match &self.job {
            #[cfg(not(target_arch = "wasm32"))]
            Job::Threads { threads, .. } => *threads,
            _ => self.workers,
        }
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
