//! One job off the frame (the optimiser's search, a question, the paper's
//! report), started and read through one handle with the same API on both
//! targets: [`JobHandle::poll`] each frame for its [`JobEvent`]s,
//! [`JobHandle::cancel`], [`JobHandle::backend`].
//!
//! Two ways to start one, each offered on both targets:
//!
//! - [`on_thread`]: natively a `std::thread` runs the job's function, given
//!   a [`Ctx`] (report progress, read a stop, a batch runner on every core
//!   through `sosmc-batch`). In the browser no thread starts (Err): a study
//!   asks for it only when [`Background::OFF_FRAME`] is `Threads`.
//! - [`optimise_on_worker`] and [`report_on_worker`]: in the browser the
//!   single web worker (`platform::workers::SingleWorker`, `batch-worker.js`)
//!   is given the request (`{type: "optimise", problem}` or `{type:
//!   "report"}`) and its messages become the same events. Natively no
//!   worker starts (Err).
//!
//! Where neither starts, the study runs its work in frames itself.
//!
//! May import: the core (`sosmc`), `sosmc-batch` natively, the platform's
//! workers in the browser; nothing of the lab.

use super::background::Background;
use sosmc::batch::{Row, Spec};
use sosmc::optimize::{Eval, Found, Problem};
use std::cell::RefCell;
use std::collections::VecDeque;

/// A batch runner a job's function is given: a batch's rows in index order.
pub type BatchRunner<'a> = Box<dyn Fn(&Spec) -> Vec<Row> + 'a>;

/// What a job reports, in order.
#[derive(Clone, Debug, PartialEq)]
pub enum JobEvent<E, T> {
    /// A step of the work (an evaluation, a stage, runs flown).
    Progress(E),
    /// The work ended with its answer or its own refusal.
    Done(Result<T, String>),
    /// The thread or worker stopped without an answer: why (natively the
    /// text given to [`on_thread`]; in the browser the worker's error).
    Failed(String),
}

/// How [`JobHandle::cancel`] ends a job.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ended {
    /// At once: the worker was terminated and what it was doing is lost; no
    /// `Done` follows.
    Now,
    /// Later: the thread reads the stop ([`Ctx::stopped`]) and ends with a
    /// `Done` (or its batch's runs under way finish first).
    Later,
}

/// What a cancel stops on a thread.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stop {
    /// Only [`Ctx::stopped`]: a batch under way is flown whole (an
    /// evaluation is always priced whole).
    BetweenSteps,
    /// Also the runner's batches: no run starts after the cancel, the runs
    /// under way finish (the report's build then ends within a run or two).
    InsideBatches,
}

/// A stage of the report's build.
#[derive(Clone, Debug, PartialEq)]
pub struct Stage {
    /// The stage's fraction of the whole build (0…1).
    pub fraction: f64,
    pub what: String,
    /// Simulations flown so far, when the build counts them itself (the
    /// worker does; natively [`JobHandle::runs`] does).
    pub runs: Option<usize>,
}

/// What the report's build reports.
#[derive(Clone, Debug, PartialEq)]
pub enum ReportEvent {
    Stage(Stage),
    /// The robustness set's batch (serde JSON of `sosmc::batch::Spec`) for
    /// the page's pool, whose rows go back with [`JobHandle::send_rows`].
    Batch(String),
}

/// A job under way. Dropping it stops reading it: in the browser the worker
/// is terminated; natively the thread runs on, its [`Ctx::emit`] answering
/// false from then on (the optimiser's search stops there; a question's or
/// the report's work runs to its end, as it did on its own thread).
pub struct JobHandle<E, T> {
    backend: Background,
    inner: Inner<E, T>,
    /// Events read from the thread or worker but not yet polled.
    pending: RefCell<VecDeque<JobEvent<E, T>>>,
}

impl<E: Clone, T> JobHandle<E, T> {
    /// Where the job runs: `threads` or `workers`.
    pub fn backend(&self) -> Background {
        self.backend
    }

    /// The events since the last call, in order; nothing after its `Done`
    /// or `Failed`.
    pub fn poll(&mut self) -> Vec<JobEvent<E, T>> {
        self.fill();
        self.pending.get_mut().drain(..).collect()
    }

    /// The progress events [`JobHandle::poll`] would give now, left in place.
    pub fn peek(&self) -> Vec<E> {
        self.fill();
        self.pending
            .borrow()
            .iter()
            .filter_map(|e| match e {
                JobEvent::Progress(p) => Some(p.clone()),
                _ => None,
            })
            .collect()
    }
}

/// The result of a search from its path: what a worker reports is the path
/// (and the runs), and a search stopped at once is the path so far.
pub fn found_of(problem: &Problem, path: Vec<Eval>, runs: usize, stopped: bool) -> Found {
    let best = problem.best_of(&path);
    let presets = problem
        .presets
        .iter()
        .copied()
        .zip(path.iter().filter(|e| e.start.is_none()))
        .map(|(p, e)| (p, e.cost))
        .collect();
    Found {
        best,
        path,
        presets,
        runs,
        stopped,
    }
}

use imp::Inner;
pub use imp::{Ctx, on_thread, optimise_on_worker, report_on_worker};

#[cfg(not(target_arch = "wasm32"))]
mod imp {
    use super::*;
    use std::sync::Arc;
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::sync::mpsc::{Receiver, Sender, TryRecvError};

    pub(super) struct Inner<E, T> {
        rx: Receiver<JobEvent<E, T>>,
        stop: Arc<AtomicBool>,
        progress: Arc<sosmc_batch::Progress>,
        mode: Stop,
        /// Said when the thread ends without a `Done`.
        lost: &'static str,
        /// A `Done` or `Failed` was passed on: nothing more is.
        ended: std::cell::Cell<bool>,
    }

    /// What a job's function is given on its thread.
    pub struct Ctx<'a, E, T> {
        tx: &'a Sender<JobEvent<E, T>>,
        stop: &'a AtomicBool,
        progress: &'a sosmc_batch::Progress,
    }

    impl<E, T> Ctx<'_, E, T> {
        /// Reports a step; false when nobody reads the job any more.
        pub fn emit(&self, e: E) -> bool {
            self.tx.send(JobEvent::Progress(e)).is_ok()
        }

        /// Whether a cancel was asked for.
        pub fn stopped(&self) -> bool {
            self.stop.load(Ordering::Relaxed) || self.progress.is_cancelled()
        }

        /// A batch runner: one run serially on this thread (no pool
        /// start-up), a batch on every core; with [`Stop::InsideBatches`] a
        /// batch gives no rows once cancelled.
        pub fn runner(&self) -> BatchRunner<'_> {
            Box::new(sosmc_batch::runner(
                sosmc_batch::default_threads(),
                self.progress,
            ))
        }
    }

    /// Starts `work` on a thread named `name`; `lost` is what
    /// [`JobEvent::Failed`] says if the thread ends without an answer (a
    /// panic). Err is the reason no thread started.
    pub fn on_thread<E, T>(
        name: &str,
        lost: &'static str,
        mode: Stop,
        work: impl FnOnce(&Ctx<'_, E, T>) -> Result<T, String> + Send + 'static,
    ) -> Result<JobHandle<E, T>, String>
    where
        E: Send + 'static,
        T: Send + 'static,
    {
        let stop = Arc::new(AtomicBool::new(false));
        let progress = Arc::new(sosmc_batch::Progress::new());
        let (tx, rx) = std::sync::mpsc::channel();
        let (s, p) = (stop.clone(), progress.clone());
        std::thread::Builder::new()
            .name(name.into())
            .spawn(move || {
                let ctx = Ctx {
                    tx: &tx,
                    stop: &s,
                    progress: &p,
                };
                let done = work(&ctx);
                // The view may be gone: then nobody wants the answer.
                let _ = tx.send(JobEvent::Done(done));
            })
            .map_err(|e| e.to_string())?;
        Ok(JobHandle {
            backend: Background::Threads,
            inner: Inner {
                rx,
                stop,
                progress,
                mode,
                lost,
                ended: std::cell::Cell::new(false),
            },
            pending: RefCell::new(VecDeque::new()),
        })
    }

    /// Natively there are no web workers: Err (the optimiser runs on a thread).
    pub fn optimise_on_worker(_problem: &Problem) -> Result<JobHandle<Eval, Found>, String> {
        Err("natively there are no web workers".into())
    }

    /// Natively there are no web workers: Err (the report builds on a thread).
    pub fn report_on_worker<T>(
        _answer: fn(String) -> T,
    ) -> Result<JobHandle<ReportEvent, T>, String> {
        Err("natively there are no web workers".into())
    }

    impl<E, T> JobHandle<E, T> {
        /// Moves what the thread sent into `pending`; a thread that ended
        /// without its `Done` ends the job with `Failed`.
        pub(super) fn fill(&self) {
            let inner = &self.inner;
            let mut pending = self.pending.borrow_mut();
            while !inner.ended.get() {
                match inner.rx.try_recv() {
                    Ok(e) => {
                        inner.ended.set(matches!(e, JobEvent::Done(_)));
                        pending.push_back(e);
                    }
                    Err(TryRecvError::Empty) => break,
                    Err(TryRecvError::Disconnected) => {
                        pending.push_back(JobEvent::Failed(inner.lost.into()));
                        inner.ended.set(true);
                    }
                }
            }
        }

        /// Asks the thread to stop: it ends later, with a `Done`.
        pub fn cancel(&mut self) -> Ended {
            if self.inner.mode == Stop::InsideBatches {
                self.inner.progress.cancel();
            }
            self.inner.stop.store(true, Ordering::Relaxed);
            Ended::Later
        }

        /// Simulations the job's batch runner flew so far (natively counted
        /// by the pool; None where the job counts them in its events).
        pub fn runs(&self) -> Option<usize> {
            Some(self.inner.progress.done())
        }

        /// Natively the report's batch is flown on its own thread: Err.
        pub fn send_rows(&self, _rows: &[Row]) -> Result<(), String> {
            Err("natively the report flies its own batch".into())
        }
    }
}

#[cfg(target_arch = "wasm32")]
mod imp {
    use super::*;
    use crate::platform::workers::SingleWorker;
    use std::rc::Rc;
    use wasm_bindgen::prelude::*;

    pub(super) struct Inner<E, T> {
        worker: SingleWorker,
        events: Rc<RefCell<VecDeque<JobEvent<E, T>>>>,
        /// A `Done` or `Failed` was passed on: nothing more is.
        ended: std::cell::Cell<bool>,
    }

    /// What a job's function is given on a thread: never made in the
    /// browser, which has no threads ([`on_thread`] answers Err).
    pub struct Ctx<'a, E, T> {
        never: std::convert::Infallible,
        _of: std::marker::PhantomData<&'a (E, T)>,
    }

    impl<E, T> Ctx<'_, E, T> {
        pub fn emit(&self, _e: E) -> bool {
            match self.never {}
        }

        pub fn stopped(&self) -> bool {
            match self.never {}
        }

        pub fn runner(&self) -> BatchRunner<'_> {
            match self.never {}
        }
    }

    /// The browser has no threads: Err (the study runs on a worker or in frames).
    pub fn on_thread<E, T>(
        _name: &str,
        _lost: &'static str,
        _mode: Stop,
        _work: impl FnOnce(&Ctx<'_, E, T>) -> Result<T, String> + Send + 'static,
    ) -> Result<JobHandle<E, T>, String> {
        Err("the browser has no threads".into())
    }

    /// Reads `sosmc_worker::encode_eval`'s text (a `null` cost is +∞).
    fn decode_eval(text: &str) -> Result<Eval, String> {
        let v: serde_json::Value = serde_json::from_str(text).map_err(|e| format!("eval: {e}"))?;
        let design =
            serde_json::from_value(v["design"].clone()).map_err(|e| format!("eval: {e}"))?;
        Ok(Eval {
            design,
            cost: v["cost"].as_f64().unwrap_or(f64::INFINITY),
            start: v["start"].as_u64().map(|s| s as usize),
        })
    }

    fn handle<E, T>(
        worker: SingleWorker,
        events: Rc<RefCell<VecDeque<JobEvent<E, T>>>>,
    ) -> JobHandle<E, T> {
        JobHandle {
            backend: Background::Workers,
            inner: Inner {
                worker,
                events,
                ended: std::cell::Cell::new(false),
            },
            pending: RefCell::new(VecDeque::new()),
        }
    }

    /// The optimiser's search of `problem` on a web worker: `{type:
    /// "optimise", problem}`; each `{type: "eval"}` is a `Progress`, `{type:
    /// "optimised", done}` the `Done` with the search's result. Err when no
    /// worker can start (the caller then searches in frames).
    pub fn optimise_on_worker(problem: &Problem) -> Result<JobHandle<Eval, Found>, String> {
        let text = serde_json::to_string(problem).map_err(|e| e.to_string())?;
        let events = Rc::new(RefCell::new(VecDeque::new()));
        let (ev, p) = (events.clone(), problem.clone());
        // Every evaluation so far: the path the result is made of.
        let mut path: Vec<Eval> = Vec::new();
        let first = [
            ("type", JsValue::from("optimise")),
            ("problem", text.into()),
        ];
        let worker = SingleWorker::start(
            "sosmc optimiser",
            "the optimiser's web worker",
            &first,
            move |kind, m| {
                match kind {
                    Some("eval") => match m.get("eval").as_string().map(|t| decode_eval(&t)) {
                        Some(Ok(e)) => {
                            path.push(e);
                            ev.borrow_mut().push_back(JobEvent::Progress(e));
                        }
                        Some(Err(e)) => return Err(format!("the optimiser's worker sent {e}")),
                        None => return Err("the optimiser's worker sent an empty eval".into()),
                    },
                    Some("optimised") => {
                        let runs = m
                            .get("done")
                            .as_string()
                            .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
                            .and_then(|v| v["runs"].as_u64())
                            .unwrap_or(0);
                        let found = found_of(&p, path.clone(), runs as usize, false);
                        ev.borrow_mut().push_back(JobEvent::Done(Ok(found)));
                    }
                    _ => {}
                }
                Ok(())
            },
        )?;
        Ok(handle(worker, events))
    }

    /// The report's build on a web worker: `{type: "report"}`; `{type:
    /// "progress"}` is a [`ReportEvent::Stage`], `{type: "report-spec"}` the
    /// robustness set's [`ReportEvent::Batch`], `{type: "report"}` the `Done`
    /// with `sosmc_worker::report_text`'s JSON, made the caller's answer by
    /// `answer`. Err when no worker can start (the caller then builds on the
    /// page's own thread).
    pub fn report_on_worker<T: 'static>(
        answer: fn(String) -> T,
    ) -> Result<JobHandle<ReportEvent, T>, String> {
        let events = Rc::new(RefCell::new(VecDeque::new()));
        let ev = events.clone();
        let worker = SingleWorker::start(
            "sosmc report",
            "the report's web worker",
            &[("type", JsValue::from("report"))],
            move |kind, m| {
                let mut ev = ev.borrow_mut();
                match kind {
                    Some("progress") => {
                        let fraction = m.get("fraction").as_f64().unwrap_or(0.0);
                        let what = m.get("what").as_string().unwrap_or_default();
                        let runs = m.get("runs").as_f64().unwrap_or(0.0).max(0.0) as usize;
                        ev.push_back(JobEvent::Progress(ReportEvent::Stage(Stage {
                            fraction,
                            what,
                            runs: Some(runs),
                        })));
                    }
                    Some("report-spec") => match m.get("spec").as_string() {
                        Some(t) => ev.push_back(JobEvent::Progress(ReportEvent::Batch(t))),
                        None => return Err("the worker sent a batch without its spec".into()),
                    },
                    Some("report") => match m.get("report").as_string() {
                        Some(t) => ev.push_back(JobEvent::Done(Ok(answer(t)))),
                        None => return Err("the worker sent a report without its text".into()),
                    },
                    _ => {}
                }
                Ok(())
            },
        )?;
        Ok(handle(worker, events))
    }

    impl<E, T> JobHandle<E, T> {
        /// Moves what the worker sent into `pending`; a worker's error ends
        /// the job with `Failed` (an answer that came with it is dropped).
        pub(super) fn fill(&self) {
            let inner = &self.inner;
            if inner.ended.get() {
                return;
            }
            let mut pending = self.pending.borrow_mut();
            pending.extend(inner.events.borrow_mut().drain(..));
            if let Some(e) = inner.worker.error() {
                pending.retain(|e| matches!(e, JobEvent::Progress(_)));
                pending.push_back(JobEvent::Failed(e));
                inner.ended.set(true);
            } else if pending.iter().any(|e| matches!(e, JobEvent::Done(_))) {
                inner.ended.set(true);
            }
        }

        /// Terminates the worker at once (the step under way is lost).
        pub fn cancel(&mut self) -> Ended {
            self.inner.worker.terminate();
            Ended::Now
        }

        /// A worker's job counts its runs in its events: None.
        pub fn runs(&self) -> Option<usize> {
            None
        }

        /// Hands the report's batch's rows back to its worker (`{type:
        /// "report-rows", rows}`, a JSON array of the rows' texts), which
        /// then writes the report.
        pub fn send_rows(&self, rows: &[Row]) -> Result<(), String> {
            let rows: Vec<serde_json::Value> = rows
                .iter()
                .map(crate::platform::workers::encode_row)
                .collect();
            self.inner.worker.post(&[
                ("type", JsValue::from("report-rows")),
                ("rows", serde_json::Value::Array(rows).to_string().into()),
            ])
        }
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    /// Polls until the job's last event (`Done` or `Failed`), all events in order.
    fn wait<E: Clone, T>(h: &mut JobHandle<E, T>) -> Vec<JobEvent<E, T>> {
        let mut all = Vec::new();
        loop {
            let got = h.poll();
            let end = got
                .iter()
                .any(|e| matches!(e, JobEvent::Done(_) | JobEvent::Failed(_)));
            all.extend(got);
            if end {
                return all;
            }
            std::thread::yield_now();
        }
    }

    #[test]
    fn a_thread_s_events_come_in_order_then_its_answer_and_nothing_after() {
        let mut h = on_thread("sosmc-test", "lost", Stop::BetweenSteps, |ctx| {
            for i in 0..3 {
                ctx.emit(i);
            }
            Ok("answer")
        })
        .expect("a thread starts");
        assert_eq!(h.backend(), Background::Threads);
        let events = wait(&mut h);
        assert_eq!(
            events,
            [0, 1, 2]
                .map(JobEvent::Progress)
                .into_iter()
                .chain([JobEvent::Done(Ok("answer"))])
                .collect::<Vec<_>>()
        );
        // The thread has ended since: no `Failed` follows its answer.
        assert!(h.poll().is_empty());
    }

    #[test]
    fn a_thread_that_ends_without_its_answer_fails_with_the_words_given() {
        let mut h = on_thread::<u8, u8>(
            "sosmc-test",
            "the test's thread stopped with an error",
            Stop::BetweenSteps,
            |_| panic!("no answer"),
        )
        .expect("a thread starts");
        assert_eq!(
            wait(&mut h),
            [JobEvent::Failed(
                "the test's thread stopped with an error".into()
            )]
        );
    }

    #[test]
    fn a_cancel_is_read_by_the_work_which_ends_with_its_answer() {
        for mode in [Stop::BetweenSteps, Stop::InsideBatches] {
            let mut h = on_thread("sosmc-test", "lost", mode, |ctx| {
                ctx.emit(1);
                while !ctx.stopped() {
                    std::thread::yield_now();
                }
                Ok(())
            })
            .expect("a thread starts");
            assert_eq!(h.cancel(), Ended::Later);
            let events = wait(&mut h);
            assert_eq!(events.last(), Some(&JobEvent::Done(Ok(()))), "{mode:?}");
            assert_eq!(h.runs(), Some(0));
        }
    }

    #[test]
    fn peek_leaves_the_events_for_poll() {
        let mut h = on_thread("sosmc-test", "lost", Stop::BetweenSteps, |ctx| {
            ctx.emit(5);
            Ok(())
        })
        .expect("a thread starts");
        let events = wait(&mut h);
        assert_eq!(events[0], JobEvent::Progress(5));
        assert!(h.peek().is_empty());
        // A second handle: peek before poll sees the step, poll still gets it.
        let mut h = on_thread("sosmc-test", "lost", Stop::BetweenSteps, |ctx| {
            ctx.emit(6);
            Ok(())
        })
        .expect("a thread starts");
        while h.peek().is_empty() {
            std::thread::yield_now();
        }
        assert_eq!(h.peek(), [6]);
        assert_eq!(h.poll().first(), Some(&JobEvent::Progress(6)));
    }

    #[test]
    fn natively_no_web_worker_starts() {
        assert!(report_on_worker(|t| t).is_err());
        let problem = Problem::new(sosmc::Scenario::default());
        assert!(optimise_on_worker(&problem).is_err());
    }
}
