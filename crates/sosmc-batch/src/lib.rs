//! The thread pool of a batch: [`sosmc::batch::run_serial_lanes`] on every
//! core, on chunks of the indices (each a lockstep group's runs, or one run).
//!
//! The core has no threads (it builds for wasm32 as it is); this crate adds
//! them natively. Rows come back in the order of the indices given, and each
//! row depends only on the batch and its index, so the output is the same on
//! one thread or many (tested).

use rayon::prelude::*;
use sosmc::batch::{Row, Spec, run_serial, run_serial_lanes};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// Shared between a running batch and whoever watches it (a progress bar, a
/// Ctrl-C handler, the lab's cancel button).
#[derive(Debug, Default)]
pub struct Progress {
    done: AtomicUsize,
    cancel: AtomicBool,
}

impl Progress {
    pub fn new() -> Self {
        Self::default()
    }

    /// Runs finished so far.
    pub fn done(&self) -> usize {
        self.done.load(Ordering::Relaxed)
    }

    /// Asks the batch to stop: runs under way finish, no new run starts.
    pub fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }

    pub fn is_cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }
}

/// What a batch returns: the rows that ran, in the order of the indices given.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    pub rows: Vec<Row>,
    /// True when [`Progress::cancel`] stopped it before every index ran.
    pub cancelled: bool,
}

/// Runs `indices` of `spec` on `threads` threads (0: one per core), in
/// lockstep groups of [`sosmc::lockstep::DEFAULT_LANES`] where the runs
/// qualify. Indices past the end of the batch are skipped.
pub fn run(spec: &Spec, indices: &[usize], threads: usize, progress: &Progress) -> Outcome {
    run_lanes(
        spec,
        indices,
        threads,
        sosmc::lockstep::DEFAULT_LANES,
        progress,
    )
}

/// Runs per task of the pool on `lanes` lanes: one run on one lane (a slow
/// or early diverging run does not leave a core idle at the end); with
/// lockstep, four groups' worth, so that a lane whose run ends takes the
/// next, while a cancel still stops the batch within a few runs' time (a task
/// checks it before it starts; tasks of a quarter of a thread's share made a
/// 100,000-run batch take minutes to stop, and measured no faster).
pub fn chunk_len(lanes: usize) -> usize {
    if lanes <= 1 { 1 } else { 4 * lanes }
}

/// [`run`] on `lanes` lanes (1: every run one at a time, the scalar path;
/// the same rows on any number of lanes, bit for bit).
pub fn run_lanes(
    spec: &Spec,
    indices: &[usize],
    threads: usize,
    lanes: usize,
    progress: &Progress,
) -> Outcome {
    let work = || {
        indices
            .par_chunks(chunk_len(lanes))
            .with_max_len(1)
            .map(|chunk| {
                if progress.is_cancelled() {
                    return Vec::new();
                }
                let rows = run_serial_lanes(spec, chunk.iter().copied(), lanes);
                progress.done.fetch_add(rows.len(), Ordering::Relaxed);
                rows
            })
            .collect::<Vec<Vec<Row>>>()
    };
    let rows = match rayon::ThreadPoolBuilder::new().num_threads(threads).build() {
        Ok(pool) => pool.install(work),
        // No pool could be made (no threads on this platform): run here.
        Err(_) => vec![run_serial_lanes(spec, indices.iter().copied(), lanes)],
    };
    let want = indices.iter().filter(|&&i| i < spec.len()).count();
    let rows: Vec<Row> = rows.into_iter().flatten().collect();
    Outcome {
        cancelled: rows.len() < want,
        rows,
    }
}

/// The runner the core's optimiser ([`sosmc::optimize::optimize`]) and the
/// report take (`Fn(&Spec) -> Vec<Row>`), on `threads` threads (0: one per
/// core): a batch of one run on the caller's thread (the optimiser's nominal
/// evaluations: a pool per run would cost more than the run), a longer one on
/// the pool. Once `progress` is cancelled every batch comes back empty or
/// short (runs under way finish, no new one starts), so whoever loops over
/// batches ends within a run or two.
pub fn runner(threads: usize, progress: &Progress) -> impl Fn(&Spec) -> Vec<Row> + '_ {
    move |spec: &Spec| -> Vec<Row> {
        if progress.is_cancelled() {
            Vec::new()
        } else if spec.len() == 1 {
            run_serial(spec, 0..1)
        } else {
            let all: Vec<usize> = (0..spec.len()).collect();
            run(spec, &all, threads, progress).rows
        }
    }
}

/// The number of threads `threads = 0` stands for.
pub fn default_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}
