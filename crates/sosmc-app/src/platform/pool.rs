//! A batch's runs on the platform's pool, the same API on both targets:
//! natively a background `std::thread` calling `sosmc_batch::run` on every
//! core, one chunk of indices at a time (rows stream in while it runs, and a
//! cancel keeps every run that finished); in the browser the web workers of
//! `platform::workers` (built for wasm32 only), which a cancel terminates.
//!
//! [`Pool::start`] fails where the pool cannot start (no thread, no worker):
//! the caller then runs the batch in frames ([`super::background::Background::Frames`]).
//! Every row depends only on the spec and its index, so the rows are the
//! same whichever pool flew them.
//!
//! May import: the core's batch types, `sosmc-batch` (natively) and
//! `platform::workers` (in the browser); nothing of the lab.

use super::background::Background;
use sosmc::batch::{Row, Spec};
use std::sync::Arc;

/// How a pool stands after a [`Pool::take_rows`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum PoolState {
    /// Runs are still under way.
    Running,
    /// Nothing more will come; `lost` says why runs were lost, if they were
    /// (natively the pool's thread stopped with an error).
    Finished { lost: Option<String> },
    /// A web worker failed: the runs not received are for the caller to fly
    /// elsewhere (the workers are stopped).
    Failed(String),
}

/// A batch running off the frame. Dropping it stops it.
pub struct Pool {
    inner: Inner,
    workers: usize,
}

#[cfg(not(target_arch = "wasm32"))]
struct Inner {
    progress: Arc<sosmc_batch::Progress>,
    rows: std::sync::mpsc::Receiver<Vec<Row>>,
    thread: Option<std::thread::JoinHandle<()>>,
}

#[cfg(target_arch = "wasm32")]
struct Inner(super::workers::Workers);

impl Pool {
    /// Where a pool's runs happen: threads natively, web workers in the browser.
    pub const BACKEND: Background = Background::OFF_FRAME;

    /// Starts `indices` of `spec` on every core. Err says why no pool
    /// started (natively "no thread could start (…)"; in the browser why the
    /// workers did not).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn start(spec: &Arc<Spec>, indices: &[usize]) -> Result<Pool, String> {
        let spec = spec.clone();
        let threads = sosmc_batch::default_threads();
        let progress = Arc::new(sosmc_batch::Progress::new());
        let (tx, rx) = std::sync::mpsc::channel();
        let indices = indices.to_vec();
        let p = progress.clone();
        // A few runs per thread per chunk: rows arrive every few tens of ms,
        // and the pool's start-up per chunk stays negligible beside the runs.
        let chunk = (threads * 4).max(8);
        let thread = std::thread::Builder::new()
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
            })
            .map_err(|e| format!("no thread could start ({e})"))?;
        Ok(Pool {
            inner: Inner {
                progress,
                rows: rx,
                thread: Some(thread),
            },
            workers: threads,
        })
    }

    /// Starts `indices` of `spec` on the page's web workers (one per core).
    #[cfg(target_arch = "wasm32")]
    pub fn start(spec: &Arc<Spec>, indices: &[usize]) -> Result<Pool, String> {
        let w = serde_json::to_string(&**spec)
            .map_err(|e| e.to_string())
            .and_then(|t| super::workers::Workers::start(&t, indices, 0))?;
        Ok(Pool {
            workers: w.worker_count(),
            inner: Inner(w),
        })
    }

    /// The rows finished since the last call, in any order (each has its
    /// `run`), and how the pool stands.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn take_rows(&mut self) -> (Vec<Row>, PoolState) {
        let mut new = Vec::new();
        loop {
            match self.inner.rows.try_recv() {
                Ok(mut r) => new.append(&mut r),
                Err(std::sync::mpsc::TryRecvError::Empty) => return (new, PoolState::Running),
                Err(std::sync::mpsc::TryRecvError::Disconnected) => {
                    // The thread has ended (its sender is dropped); a panic
                    // in it would show here.
                    let lost = match self.inner.thread.take().map(|t| t.join()) {
                        Some(Err(_)) => Some("the study's thread stopped with an error".into()),
                        _ => None,
                    };
                    return (new, PoolState::Finished { lost });
                }
            }
        }
    }

    /// The rows finished since the last call, in any order (each has its
    /// `run`), and how the pool stands.
    #[cfg(target_arch = "wasm32")]
    pub fn take_rows(&mut self) -> (Vec<Row>, PoolState) {
        let w = &mut self.inner.0;
        let new = w.take_rows();
        let state = if let Some(e) = w.error() {
            w.cancel();
            self.workers = 0;
            PoolState::Failed(e)
        } else if w.finished() {
            PoolState::Finished { lost: None }
        } else {
            PoolState::Running
        };
        (new, state)
    }

    /// Runs finished so far (a thread pool counts a run before its chunk's
    /// rows arrive).
    pub fn done(&self) -> usize {
        #[cfg(not(target_arch = "wasm32"))]
        return self.inner.progress.done();
        #[cfg(target_arch = "wasm32")]
        return self.inner.0.done();
    }

    /// Stops the batch: natively the runs under way finish and their rows
    /// still arrive; in the browser the workers are terminated at once.
    pub fn cancel(&mut self) {
        #[cfg(not(target_arch = "wasm32"))]
        self.inner.progress.cancel();
        #[cfg(target_arch = "wasm32")]
        self.inner.0.cancel();
    }

    /// Threads or workers computing.
    pub fn worker_count(&self) -> usize {
        self.workers
    }
}

#[cfg(not(target_arch = "wasm32"))]
impl Drop for Pool {
    /// A batch nobody will read stops (its thread ends after the runs under way).
    fn drop(&mut self) {
        self.inner.progress.cancel();
    }
}
