//! The optimiser on a web worker (wasm32 only): the page never freezes while
//! argmin's blocking search runs.
//!
//! One `batch-worker.js` ([`crate::platform::workers::WORKER_SCRIPT`]) is given
//! `{type: "optimise", problem}`; it runs the core's `optimize` with one run
//! after another and posts every evaluation as it happens (`{type: "eval"}`,
//! `sosmc_worker::encode_eval`'s text), then `{type: "optimised", done}`.
//! Stop terminates the worker: the evaluations received are the search so far.

use crate::platform::workers::SingleWorker;
use sosmc::optimize::Eval;
use std::cell::RefCell;
use std::rc::Rc;
use wasm_bindgen::prelude::*;

#[derive(Default)]
struct Shared {
    evals: Vec<Eval>,
    /// Simulations flown, once the search ended.
    done: Option<usize>,
}

/// A search running on a web worker. Dropping it terminates the worker.
pub struct OptimiseWorker {
    shared: Rc<RefCell<Shared>>,
    worker: SingleWorker,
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
        let shared = Rc::new(RefCell::new(Shared::default()));
        let s = shared.clone();
        let first = [
            ("type", JsValue::from("optimise")),
            ("problem", problem_json.into()),
        ];
        let worker = SingleWorker::start(
            "sosmc optimiser",
            "the optimiser's web worker",
            &first,
            move |kind, m| {
                let mut s = s.borrow_mut();
                match kind {
                    Some("eval") => match m.get("eval").as_string().map(|t| decode_eval(&t)) {
                        Some(Ok(e)) => s.evals.push(e),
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
                        s.done = Some(runs as usize);
                    }
                    _ => {}
                }
                Ok(())
            },
        )?;
        Ok(OptimiseWorker { shared, worker })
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
        self.worker.error()
    }

    /// Terminates the worker at once (the evaluation under way is lost).
    pub fn stop(&mut self) {
        self.worker.terminate();
    }
}
