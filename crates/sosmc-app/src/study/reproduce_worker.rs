//! The paper's report built on a web worker (wasm32 only), as the optimiser's
//! search is ([`super::optimise_worker`]): the page never freezes while the
//! report's blocking build runs.
//!
//! One `batch-worker.js` ([`crate::platform::workers::WORKER_SCRIPT`]) is given
//! `{type: "report"}`; it builds everything but the robustness set
//! (`sosmc_worker::ReportBuild`), posting `{type: "progress", fraction, what,
//! runs}` as each stage starts (and every few runs), then `{type:
//! "report-spec", spec}`: the robustness set's batch, which the page runs on
//! its pool of workers (every core). The rows go back with `{type:
//! "report-rows", rows}` ([`ReportWorker::send_rows`]), and the worker
//! answers `{type: "report", report}` with the page and the verdicts. Cancel
//! terminates the worker.

use crate::platform::workers::SingleWorker;
use std::cell::RefCell;
use std::rc::Rc;
use wasm_bindgen::prelude::*;

#[derive(Default)]
struct Shared {
    /// The latest (fraction, stage, runs), until taken.
    progress: Option<(f64, String, usize)>,
    /// The robustness set's batch (serde JSON of `sosmc::batch::Spec`), until taken.
    spec: Option<String>,
    /// `sosmc_worker::report_text`'s JSON, once built.
    report: Option<String>,
}

/// A report being built on a web worker. Dropping it terminates the worker.
pub struct ReportWorker {
    shared: Rc<RefCell<Shared>>,
    worker: SingleWorker,
}

impl ReportWorker {
    /// Starts the build; Err when no worker can start (the caller then
    /// builds on the page's own thread).
    pub fn start() -> Result<ReportWorker, String> {
        let shared = Rc::new(RefCell::new(Shared::default()));
        let s = shared.clone();
        let worker = SingleWorker::start(
            "sosmc report",
            "the report's web worker",
            &[("type", JsValue::from("report"))],
            move |kind, m| {
                let mut s = s.borrow_mut();
                match kind {
                    Some("progress") => {
                        let f = m.get("fraction").as_f64().unwrap_or(0.0);
                        let what = m.get("what").as_string().unwrap_or_default();
                        let runs = m.get("runs").as_f64().unwrap_or(0.0).max(0.0) as usize;
                        s.progress = Some((f, what, runs));
                    }
                    Some("report-spec") => match m.get("spec").as_string() {
                        Some(t) => s.spec = Some(t),
                        None => return Err("the worker sent a batch without its spec".into()),
                    },
                    Some("report") => match m.get("report").as_string() {
                        Some(t) => s.report = Some(t),
                        None => return Err("the worker sent a report without its text".into()),
                    },
                    _ => {}
                }
                Ok(())
            },
        )?;
        Ok(ReportWorker { shared, worker })
    }

    /// The latest progress since the last call: (fraction, stage, runs).
    pub fn take_progress(&mut self) -> Option<(f64, String, usize)> {
        self.shared.borrow_mut().progress.take()
    }

    /// The robustness set's batch to run, once (serde JSON of `sosmc::batch::Spec`).
    pub fn take_spec(&mut self) -> Option<String> {
        self.shared.borrow_mut().spec.take()
    }

    /// Hands the batch's rows (a JSON array of the workers' row objects) back
    /// to the worker, which then writes the report.
    pub fn send_rows(&self, rows_json: &str) -> Result<(), String> {
        self.worker.post(&[
            ("type", JsValue::from("report-rows")),
            ("rows", rows_json.into()),
        ])
    }

    /// The report's JSON text (`sosmc_worker::report_text`), once built.
    pub fn take_report(&mut self) -> Option<String> {
        self.shared.borrow_mut().report.take()
    }

    /// Why the worker failed, if it did.
    pub fn error(&self) -> Option<String> {
        self.worker.error()
    }
}
