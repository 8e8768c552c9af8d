//! The optimiser on a web worker (wasm32 only): the page never freezes while
//! argmin's blocking search runs.
//!
//! One `batch-worker.js` ([`crate::platform::workers::WORKER_SCRIPT`]) is given
//! `{type: "optimise", problem}`; it runs the core's `optimize` with one run
//! after another and posts every evaluation as it happens (`{type: "eval"}`,
//! `sosmc_worker::encode_eval`'s text), then `{type: "optimised", done}`.
//! Stop terminates the worker: the evaluations received are the search so far.

use sosmc::optimize::Eval;
use std::cell::RefCell;
use std::rc::Rc;
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;

type MessageHandler = Closure<dyn FnMut(web_sys::MessageEvent)>;
type ErrorHandler = Closure<dyn FnMut(web_sys::Event)>;

#[derive(Default)]
struct Shared {
    evals: Vec<Eval>,
    /// Simulations flown, once the search ended.
    done: Option<usize>,
    error: Option<String>,
}

/// A search running on a web worker. Dropping it terminates the worker.
pub struct OptimiseWorker {
    shared: Rc<RefCell<Shared>>,
    worker: web_sys::Worker,
    _handlers: (MessageHandler, ErrorHandler),
}

/// Reads `encode_eval`'s text (a `null` cost is +∞).
fn decode_eval(text: &str) -> Result<Eval, String> {
    let v: serde_json::Value = serde_json::from_str(text).map_err(|e| format!("eval: {e}"))?;
    let design = serde_json::from_value(v["design"].clone()).map_err(|e| format!("eval: {e}"))?;
    Ok(Eval {
        design,
        cost: v["cost"].as_f64().unwrap_or(f64::INFINITY),
        start: v["start"].as_u64().map(|s| s as usize),
    })
}

impl OptimiseWorker {
    /// Starts the search of `problem_json` (serde JSON of
    /// `sosmc::optimize::Problem`); Err when no worker can start (the caller
    /// then searches in frames).
    pub fn start(problem_json: &str) -> Result<OptimiseWorker, String> {
        let worker = crate::platform::workers::spawn("sosmc optimiser")
            .map_err(|e| format!("could not start the optimiser's web worker: {e}"))?;
        let shared = Rc::new(RefCell::new(Shared::default()));
        let on_message = {
            let shared = shared.clone();
            Closure::<dyn FnMut(_)>::new(move |ev: web_sys::MessageEvent| {
                let data = ev.data();
                let get =
                    |k: &str| js_sys::Reflect::get(&data, &k.into()).unwrap_or(JsValue::UNDEFINED);
                let mut s = shared.borrow_mut();
                match get("type").as_string().as_deref() {
                    Some("eval") => match get("eval").as_string().map(|t| decode_eval(&t)) {
                        Some(Ok(e)) => s.evals.push(e),
                        Some(Err(e)) => s.error = Some(format!("the optimiser's worker sent {e}")),
                        None => s.error = Some("the optimiser's worker sent an empty eval".into()),
                    },
                    Some("optimised") => {
                        let runs = get("done")
                            .as_string()
                            .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
                            .and_then(|v| v["runs"].as_u64())
                            .unwrap_or(0);
                        s.done = Some(runs as usize);
                    }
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
        let set = |k: &str, v: &JsValue| js_sys::Reflect::set(&msg, &k.into(), v).map(|_| ());
        set("type", &"optimise".into())
            .and_then(|()| set("problem", &problem_json.into()))
            .and_then(|()| worker.post_message(&msg))
            .map_err(|e| {
                worker.terminate();
                format!(
                    "could not reach the optimiser's web worker: {}",
                    crate::platform::workers::js_text(&e)
                )
            })?;
        Ok(OptimiseWorker {
            shared,
            worker,
            _handlers: (on_message, on_error),
        })
    }

    /// Evaluations received since the last call, in order.
    pub fn take_evals(&mut self) -> Vec<Eval> {
        std::mem::take(&mut self.shared.borrow_mut().evals)
    }

    /// The evaluations [`OptimiseWorker::take_evals`] would give now, left in place.
    pub fn peek_evals(&self) -> Vec<Eval> {
        self.shared.borrow().evals.clone()
    }

    /// Simulations flown, once the search ended.
    pub fn done(&self) -> Option<usize> {
        self.shared.borrow().done
    }

    /// Why the worker failed, if it did.
    pub fn error(&self) -> Option<String> {
        self.shared.borrow().error.clone()
    }

    /// Terminates the worker at once (the evaluation under way is lost).
    pub fn stop(&mut self) {
        self.worker.terminate();
    }
}

impl Drop for OptimiseWorker {
    fn drop(&mut self) {
        self.worker.set_onmessage(None);
        self.worker.set_onerror(None);
        self.worker.terminate();
    }
}
