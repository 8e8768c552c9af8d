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

use std::cell::RefCell;
use std::rc::Rc;
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;

type MessageHandler = Closure<dyn FnMut(web_sys::MessageEvent)>;
type ErrorHandler = Closure<dyn FnMut(web_sys::Event)>;

#[derive(Default)]
struct Shared {
    /// The latest (fraction, stage, runs), until taken.
    progress: Option<(f64, String, usize)>,
    /// The robustness set's batch (serde JSON of `sosmc::batch::Spec`), until taken.
    spec: Option<String>,
    /// `sosmc_worker::report_text`'s JSON, once built.
    report: Option<String>,
    error: Option<String>,
}

/// A report being built on a web worker. Dropping it terminates the worker.
pub struct ReportWorker {
    shared: Rc<RefCell<Shared>>,
    worker: web_sys::Worker,
    _handlers: (MessageHandler, ErrorHandler),
}

impl ReportWorker {
    /// Starts the build; Err when no worker can start (the caller then
    /// builds on the page's own thread).
    pub fn start() -> Result<ReportWorker, String> {
        let worker = crate::platform::workers::spawn("sosmc report")
            .map_err(|e| format!("could not start the report's web worker: {e}"))?;
        let shared = Rc::new(RefCell::new(Shared::default()));
        let on_message = {
            let shared = shared.clone();
            Closure::<dyn FnMut(_)>::new(move |ev: web_sys::MessageEvent| {
                let data = ev.data();
                let get =
                    |k: &str| js_sys::Reflect::get(&data, &k.into()).unwrap_or(JsValue::UNDEFINED);
                let mut s = shared.borrow_mut();
                match get("type").as_string().as_deref() {
                    Some("progress") => {
                        let f = get("fraction").as_f64().unwrap_or(0.0);
                        let what = get("what").as_string().unwrap_or_default();
                        let runs = get("runs").as_f64().unwrap_or(0.0).max(0.0) as usize;
                        s.progress = Some((f, what, runs));
                    }
                    Some("report-spec") => match get("spec").as_string() {
                        Some(t) => s.spec = Some(t),
                        None => s.error = Some("the worker sent a batch without its spec".into()),
                    },
                    Some("report") => match get("report").as_string() {
                        Some(t) => s.report = Some(t),
                        None => s.error = Some("the worker sent a report without its text".into()),
                    },
                    Some("error") => {
                        s.error = Some(get("message").as_string().unwrap_or_default());
                    }
                    _ => {}
                }
            })
        };
        let on_error = {
            let shared = shared.clone();
            Closure::<dyn FnMut(_)>::new(move |ev: web_sys::Event| {
                shared.borrow_mut().error = Some(crate::platform::workers::error_text(&ev));
            })
        };
        worker.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
        worker.set_onerror(Some(on_error.as_ref().unchecked_ref()));
        let msg = js_sys::Object::new();
        js_sys::Reflect::set(&msg, &"type".into(), &"report".into())
            .and_then(|_| worker.post_message(&msg))
            .map_err(|e| {
                worker.terminate();
                format!(
                    "could not reach the report's web worker: {}",
                    crate::platform::workers::js_text(&e)
                )
            })?;
        Ok(ReportWorker {
            shared,
            worker,
            _handlers: (on_message, on_error),
        })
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
        let msg = js_sys::Object::new();
        let set = |k: &str, v: &JsValue| js_sys::Reflect::set(&msg, &k.into(), v).map(|_| ());
        set("type", &"report-rows".into())
            .and_then(|()| set("rows", &rows_json.into()))
            .and_then(|()| self.worker.post_message(&msg))
            .map_err(|e| {
                format!(
                    "could not reach the report's web worker: {}",
                    crate::platform::workers::js_text(&e)
                )
            })
    }

    /// The report's JSON text (`sosmc_worker::report_text`), once built.
    pub fn take_report(&mut self) -> Option<String> {
        self.shared.borrow_mut().report.take()
    }

    /// Why the worker failed, if it did.
    pub fn error(&self) -> Option<String> {
        self.shared.borrow().error.clone()
    }
}

impl Drop for ReportWorker {
    fn drop(&mut self) {
        self.worker.set_onmessage(None);
        self.worker.set_onerror(None);
        self.worker.terminate();
    }
}
