//! A batch's runs on web workers (wasm32 only).
//!
//! Each worker is `batch-worker.js` (served beside the page; `web/batch-worker.js`
//! in the repository), a module worker that loads the core's own small wasm
//! (`worker/sosmc_worker_bg.wasm`, the `sosmc-worker` crate: no UI), parses the
//! spec once and runs one index at a time. No shared memory: the spec goes to
//! each worker as JSON text, each row comes back as text and is parsed here, so
//! stable Rust and a page without cross-origin isolation do.
//!
//! Work queue: every worker starts with one chunk of indices and asks for the
//! next one while half of its last chunk is still queued, so a worker does not
//! wait for the page (which answers between frames, 100–300 ms apart in a slow
//! browser) between chunks, and a slow worker holds at most one small chunk at
//! the end. Chunks shrink as the queue empties (a quarter of a fair share,
//! 1…32 runs).
//!
//! [`SosmcWorkers`] is the same pool for page scripts (the browser test).
//! The lab starts the pool through `platform::pool` and the single worker
//! through `platform::job`, never directly.
//!
//! May import: the core's batch types, web-sys; nothing of the lab.

use serde_json::{Value, json};
use sosmc::batch::{Cell, Row};
use std::cell::RefCell;
use std::collections::VecDeque;
use std::rc::Rc;
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;

/// The worker script, relative to the page.
pub const WORKER_SCRIPT: &str = "./batch-worker.js";

/// The worker script's address with the page query's switches for it: `nosimd`
/// (the baseline wasm even where the browser has `simd128`: how the page is
/// tested without it) and `lanes=N` (runs flown at a time), read by
/// `web/batch-worker.js`; nothing else of the page's query is passed on.
fn worker_url(page_query: &str) -> String {
    let switches: Vec<&str> = page_query
        .trim_start_matches('?')
        .split('&')
        .filter(|p| *p == "nosimd" || p.starts_with("lanes="))
        .collect();
    if switches.is_empty() {
        WORKER_SCRIPT.to_string()
    } else {
        format!("{WORKER_SCRIPT}?{}", switches.join("&"))
    }
}
/// Largest chunk handed to one worker at a time.
const MAX_CHUNK: usize = 32;

type MessageHandler = Closure<dyn FnMut(web_sys::MessageEvent)>;
type ErrorHandler = Closure<dyn FnMut(web_sys::Event)>;

/// What the workers' handlers and the owner share.
struct Shared {
    /// Indices not yet handed to a worker.
    queue: VecDeque<usize>,
    rows: Vec<Row>,
    done: usize,
    total: usize,
    /// Runs done by each worker.
    per_worker: Vec<usize>,
    error: Option<String>,
    stopped: bool,
    workers: Vec<web_sys::Worker>,
}

impl Shared {
    /// The next chunk for one worker (empty when the queue is).
    fn next_chunk(&mut self) -> Vec<usize> {
        // The workers asked for (all of them, even while they are being started).
        let n = self.per_worker.len().max(1);
        let size = self.queue.len().div_ceil(4 * n).clamp(1, MAX_CHUNK);
        let size = size.min(self.queue.len());
        self.queue.drain(..size).collect()
    }

    fn fail(&mut self, msg: String) {
        if self.error.is_none() && !self.stopped {
            self.error = Some(msg);
        }
        self.stop();
    }

    fn stop(&mut self) {
        self.stopped = true;
        self.queue.clear();
        for w in &self.workers {
            w.terminate();
        }
    }
}

/// A batch running on web workers. Dropping it stops the workers.
pub struct Workers {
    shared: Rc<RefCell<Shared>>,
    /// Kept alive as long as the workers may call them.
    handlers: Vec<(MessageHandler, ErrorHandler)>,
}

impl Workers {
    /// Starts `indices` of the batch whose JSON (serde_json of sosmc::batch::Spec) is `spec_json` on up to `count` web workers (0 = navigator.hardwareConcurrency). Err when workers cannot start (then the caller falls back to running chunks across frames on the main thread).
    pub fn start(spec_json: &str, indices: &[usize], count: usize) -> Result<Workers, String> {
        let window = web_sys::window().ok_or("no window: web workers need a page")?;
        let has_worker = js_sys::Reflect::has(&window, &"Worker".into()).unwrap_or(false);
        if !has_worker {
            return Err("this browser has no web workers".into());
        }
        let count = if count == 0 {
            let cores = window.navigator().hardware_concurrency();
            if cores.is_finite() && cores >= 1.0 {
                cores as usize
            } else {
                1
            }
        } else {
            count
        };
        let count = count.clamp(1, indices.len().max(1));
        let shared = Rc::new(RefCell::new(Shared {
            queue: indices.iter().copied().collect(),
            rows: Vec::new(),
            done: 0,
            total: indices.len(),
            per_worker: vec![0; count],
            error: None,
            stopped: false,
            workers: Vec::new(),
        }));
        let mut pool = Workers {
            shared: shared.clone(),
            handlers: Vec::new(),
        };
        if indices.is_empty() {
            return Ok(pool);
        }
        for i in 0..count {
            let worker = spawn(&format!("sosmc batch {i}"))
                .map_err(|e| format!("could not start web worker {i}: {e}"))?;
            // Terminated with the others (on drop) if a later one fails to start.
            shared.borrow_mut().workers.push(worker.clone());
            let on_message = {
                let shared = shared.clone();
                let worker = worker.clone();
                Closure::<dyn FnMut(_)>::new(move |ev: web_sys::MessageEvent| {
                    on_message(&shared, &worker, i, &ev.data());
                })
            };
            let on_error = {
                let shared = shared.clone();
                Closure::<dyn FnMut(_)>::new(move |ev: web_sys::Event| {
                    let what = error_text(&ev);
                    shared.borrow_mut().fail(format!("web worker {i}: {what}"));
                })
            };
            worker.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
            worker.set_onerror(Some(on_error.as_ref().unchecked_ref()));
            pool.handlers.push((on_message, on_error));
            let first = shared.borrow_mut().next_chunk();
            let sent = post_spec(&worker, spec_json).and_then(|()| post_runs(&worker, &first));
            if let Err(e) = sent {
                return Err(format!("could not reach web worker {i}: {e}"));
            }
        }
        Ok(pool)
    }

    /// Rows finished since the last call, in any order (each has its `run` index).
    pub fn take_rows(&mut self) -> Vec<Row> {
        std::mem::take(&mut self.shared.borrow_mut().rows)
    }

    pub fn done(&self) -> usize {
        self.shared.borrow().done
    }

    pub fn total(&self) -> usize {
        self.shared.borrow().total
    }

    /// Every run is done, or nothing more will come (cancelled, or a worker failed: see [`Workers::error`]).
    pub fn finished(&self) -> bool {
        let s = self.shared.borrow();
        s.done >= s.total || s.stopped
    }

    /// Stops the workers at once (the run each is in is lost); rows already
    /// received stay available to [`Workers::take_rows`].
    pub fn cancel(&mut self) {
        self.shared.borrow_mut().stop();
    }

    pub fn worker_count(&self) -> usize {
        self.shared.borrow().workers.len()
    }

    /// Why it failed after starting, if it did (a worker error).
    pub fn error(&self) -> Option<String> {
        self.shared.borrow().error.clone()
    }

    /// Runs done by each worker so far.
    pub fn per_worker(&self) -> Vec<usize> {
        self.shared.borrow().per_worker.clone()
    }
}

impl Drop for Workers {
    fn drop(&mut self) {
        let mut s = self.shared.borrow_mut();
        for w in &s.workers {
            w.set_onmessage(None);
            w.set_onerror(None);
        }
        s.stop();
    }
}

/// One message from worker `i`.
fn on_message(shared: &Rc<RefCell<Shared>>, worker: &web_sys::Worker, i: usize, data: &JsValue) {
    let get = |key: &str| js_sys::Reflect::get(data, &key.into()).unwrap_or(JsValue::UNDEFINED);
    let mut s = shared.borrow_mut();
    if s.stopped {
        return;
    }
    match get("type").as_string().as_deref() {
        Some("row") => match get("row").as_string().map(|t| decode_row(&t)) {
            Some(Ok(row)) => {
                s.done += 1;
                s.per_worker[i] += 1;
                s.rows.push(row);
            }
            Some(Err(e)) => s.fail(format!("web worker {i} sent a bad row: {e}")),
            None => s.fail(format!("web worker {i} sent a row without its text")),
        },
        Some("need") => {
            let chunk = s.next_chunk();
            drop(s);
            if let Err(e) = post_runs(worker, &chunk) {
                shared
                    .borrow_mut()
                    .fail(format!("could not reach web worker {i}: {e}"));
            }
        }
        Some("error") => {
            let msg = get("message").as_string().unwrap_or_default();
            s.fail(format!("web worker {i}: {msg}"));
        }
        Some("ready" | "cancelled") => {}
        other => s.fail(format!("web worker {i} sent an unknown message {other:?}")),
    }
}

/// Posts `{type: "spec", spec}` to a worker.
fn post_spec(worker: &web_sys::Worker, spec: &str) -> Result<(), String> {
    let obj = js_sys::Object::new();
    js_sys::Reflect::set(&obj, &"type".into(), &"spec".into()).map_err(|e| js_text(&e))?;
    js_sys::Reflect::set(&obj, &"spec".into(), &spec.into()).map_err(|e| js_text(&e))?;
    worker.post_message(&obj).map_err(|e| js_text(&e))
}

fn post_runs(worker: &web_sys::Worker, indices: &[usize]) -> Result<(), String> {
    let obj = js_sys::Object::new();
    let list: js_sys::Array = indices
        .iter()
        .map(|&k| JsValue::from_f64(k as f64))
        .collect();
    js_sys::Reflect::set(&obj, &"type".into(), &"runs".into()).map_err(|e| js_text(&e))?;
    js_sys::Reflect::set(&obj, &"indices".into(), &list).map_err(|e| js_text(&e))?;
    worker.post_message(&obj).map_err(|e| js_text(&e))
}

/// A module web worker running [`WORKER_SCRIPT`], named `name` (what the
/// browser's tools show); Err when the page has no workers or one cannot start.
/// The batch pool, the optimiser and the report each start theirs with it.
pub(crate) fn spawn(name: &str) -> Result<web_sys::Worker, String> {
    let window = web_sys::window().ok_or("no window: web workers need a page")?;
    if !js_sys::Reflect::has(&window, &"Worker".into()).unwrap_or(false) {
        return Err("this browser has no web workers".into());
    }
    let opts = web_sys::WorkerOptions::new();
    opts.set_type(web_sys::WorkerType::Module);
    opts.set_name(name);
    let query = window.location().search().unwrap_or_default();
    web_sys::Worker::new_with_options(&worker_url(&query), &opts).map_err(|e| js_text(&e))
}

/// One message from a [`SingleWorker`]: its fields.
pub(crate) struct Message(JsValue);

impl Message {
    /// The field `key` (`undefined` when absent).
    pub(crate) fn get(&self, key: &str) -> JsValue {
        js_sys::Reflect::get(&self.0, &key.into()).unwrap_or(JsValue::UNDEFINED)
    }
}

/// Posts an object of `fields` to `worker`; the error says which worker (`what`).
fn post_fields(
    worker: &web_sys::Worker,
    what: &str,
    fields: &[(&str, JsValue)],
) -> Result<(), String> {
    let msg = js_sys::Object::new();
    fields
        .iter()
        .try_for_each(|(k, v)| js_sys::Reflect::set(&msg, &(*k).into(), v).map(|_| ()))
        .and_then(|()| worker.post_message(&msg))
        .map_err(|e| format!("could not reach {what}: {}", js_text(&e)))
}

/// One web worker doing one job, the optimiser's search or the report's
/// build: every message but an `{type: "error"}` goes to the job's handler as
/// it arrives; an error message, a script that fails, or the handler's `Err`
/// is kept as the job's error. Dropping it terminates the worker.
pub(crate) struct SingleWorker {
    worker: web_sys::Worker,
    /// "the optimiser's web worker": how the errors name it.
    what: &'static str,
    error: Rc<RefCell<Option<String>>>,
    _handlers: (MessageHandler, ErrorHandler),
}

impl SingleWorker {
    /// Starts a worker named `name` (what the browser's tools show) and posts
    /// it `first`, the fields of its first message. `on_message(type, message)`
    /// sees each message after that. Err when no worker can start or the first
    /// message cannot reach it (the caller then works on the page).
    pub(crate) fn start(
        name: &str,
        what: &'static str,
        first: &[(&str, JsValue)],
        mut on_message: impl FnMut(Option<&str>, &Message) -> Result<(), String> + 'static,
    ) -> Result<SingleWorker, String> {
        let worker = spawn(name).map_err(|e| format!("could not start {what}: {e}"))?;
        let error = Rc::new(RefCell::new(None));
        let on_message = {
            let error = error.clone();
            Closure::<dyn FnMut(_)>::new(move |ev: web_sys::MessageEvent| {
                let m = Message(ev.data());
                let kind = m.get("type").as_string();
                let r = match kind.as_deref() {
                    Some("error") => Err(m.get("message").as_string().unwrap_or_default()),
                    k => on_message(k, &m),
                };
                if let Err(e) = r {
                    *error.borrow_mut() = Some(e);
                }
            })
        };
        let on_error = {
            let error = error.clone();
            Closure::<dyn FnMut(_)>::new(move |ev: web_sys::Event| {
                *error.borrow_mut() = Some(error_text(&ev));
            })
        };
        worker.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
        worker.set_onerror(Some(on_error.as_ref().unchecked_ref()));
        // From here on, a failure drops it: handlers off, worker terminated.
        let w = SingleWorker {
            worker,
            what,
            error,
            _handlers: (on_message, on_error),
        };
        w.post(first)?;
        Ok(w)
    }

    /// Posts an object of `fields` to the worker.
    pub(crate) fn post(&self, fields: &[(&str, JsValue)]) -> Result<(), String> {
        post_fields(&self.worker, self.what, fields)
    }

    /// Why the worker failed, if it did.
    pub(crate) fn error(&self) -> Option<String> {
        self.error.borrow().clone()
    }

    /// Terminates the worker at once (the work under way is lost).
    pub(crate) fn terminate(&self) {
        self.worker.terminate();
    }
}

impl Drop for SingleWorker {
    fn drop(&mut self) {
        self.worker.set_onmessage(None);
        self.worker.set_onerror(None);
        self.worker.terminate();
    }
}

/// What a worker's `error` event says, marked handled (the page's console
/// does not log it again). An uncaught exception in the worker is an
/// ErrorEvent with its message; a script that failed to load is a plain Event.
pub(crate) fn error_text(ev: &web_sys::Event) -> String {
    ev.prevent_default();
    match ev.dyn_ref::<web_sys::ErrorEvent>().map(|e| e.message()) {
        Some(m) if !m.is_empty() => m,
        _ => format!("{WORKER_SCRIPT} failed to load (or threw)"),
    }
}

/// A JS exception or value as text.
pub(crate) fn js_text(v: &JsValue) -> String {
    v.dyn_ref::<js_sys::Error>()
        .map(|e| String::from(e.message()))
        .or_else(|| v.as_string())
        .unwrap_or_else(|| format!("{v:?}"))
}

/// A row's text as the worker sends it (`sosmc_worker::encode_row`):
/// `{"row": …, "nonfinite": [[i, "inf"|"-inf"|"nan"], …]}`.
fn decode_row(text: &str) -> Result<Row, String> {
    let mut v: Value = serde_json::from_str(text).map_err(|e| e.to_string())?;
    let mut row: Row = serde_json::from_value(v["row"].take()).map_err(|e| e.to_string())?;
    for item in v["nonfinite"].as_array().into_iter().flatten() {
        let value = match item[1].as_str() {
            Some("inf") => f64::INFINITY,
            Some("-inf") => f64::NEG_INFINITY,
            Some("nan") => f64::NAN,
            _ => return Err(format!("bad non-finite entry {item}")),
        };
        let cell = item[0]
            .as_u64()
            .and_then(|i| row.metrics.get_mut(usize::try_from(i).ok()?))
            .ok_or_else(|| format!("non-finite entry {item} out of range"))?;
        *cell = Cell::Value(value);
    }
    Ok(row)
}

/// The inverse of [`decode_row`] (for [`SosmcWorkers::rows`], and the
/// report's rows handed back to its worker).
pub(crate) fn encode_row(row: &Row) -> Value {
    let nonfinite: Vec<Value> = row
        .metrics
        .iter()
        .enumerate()
        .filter_map(|(i, c)| match c {
            Cell::Value(v) if v.is_nan() => Some(json!([i, "nan"])),
            Cell::Value(v) if v.is_infinite() => {
                Some(json!([i, if *v > 0.0 { "inf" } else { "-inf" }]))
            }
            _ => None,
        })
        .collect();
    let mut v = json!({ "row": row });
    if !nonfinite.is_empty() {
        v["nonfinite"] = Value::Array(nonfinite);
    }
    v
}

/// [`Workers`] for page scripts: `SosmcWorkers.start(specJson, indices, count)`,
/// then `poll()` (e.g. once per animation frame, as the lab would) and `rows()`.
#[wasm_bindgen]
pub struct SosmcWorkers {
    pool: Workers,
    rows: Vec<Row>,
    polls: usize,
}

#[wasm_bindgen]
impl SosmcWorkers {
    /// [`Workers::start`]; throws its error.
    pub fn start(
        spec_json: &str,
        indices: Vec<u32>,
        count: usize,
    ) -> Result<SosmcWorkers, JsError> {
        let indices: Vec<usize> = indices.into_iter().map(|k| k as usize).collect();
        Workers::start(spec_json, &indices, count)
            .map(|pool| SosmcWorkers {
                pool,
                rows: Vec::new(),
                polls: 0,
            })
            .map_err(|e| JsError::new(&e))
    }

    /// Takes the rows that arrived; JSON text `{done, total, finished, workers,
    /// per_worker, error, new_rows}`.
    pub fn poll(&mut self) -> String {
        let new = self.pool.take_rows();
        let new_rows = new.len();
        self.rows.extend(new);
        self.polls += 1;
        json!({
            "done": self.pool.done(),
            "total": self.pool.total(),
            "finished": self.pool.finished(),
            "workers": self.pool.worker_count(),
            "per_worker": self.pool.per_worker(),
            "error": self.pool.error(),
            "new_rows": new_rows,
            "polls": self.polls,
        })
        .to_string()
    }

    /// Every row taken so far, in run order, as a JSON array of the worker's
    /// row texts (`{"row": …}` objects).
    pub fn rows(&self) -> String {
        let mut rows: Vec<&Row> = self.rows.iter().collect();
        rows.sort_by_key(|r| r.run);
        Value::Array(rows.into_iter().map(encode_row).collect()).to_string()
    }

    pub fn cancel(&mut self) {
        self.pool.cancel();
    }
}
