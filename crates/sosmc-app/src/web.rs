//! The browser side (wasm32 only): start-up, panic message, URL hash,
//! download/upload, and the page's handle on the running lab, `window.sosmcLab`.
//!
//! `window.sosmcLab` is a [`LabHandle`]: a typed handle over eframe's
//! [`eframe::WebRunner`] that reaches the running [`SosmcApp`] through
//! `WebRunner::app_mut` between frames, so there is no second copy of the
//! lab's state to keep in step:
//!
//! - `state()` returns the app's [`SosmcApp::hook_state`] as JSON text: the
//!   last frame's figures and widget rectangles, both runs and their parameters;
//! - `set(json)` applies a `{"a"|"b"|"both": merge patch}` change at once,
//!   through [`SosmcApp::hook_set`] (the same path as the native tests), and
//!   asks egui to repaint. It returns `{"ok": true, …}` or `{"ok": false, "error": "…"}`.
//!
//! The Robustness tab (a Monte Carlo study of A and B, [`crate::study`]) is in
//! both: `state()` has `"study": {tab, running, done, total, rows, cancelled,
//! backend ("threads" | "workers" | "frames"), workers, elapsed_ms, stale,
//! summary (the core's per-side `GroupSummary` list), spec {draws, spread_pct,
//! seed, wind} of the study shown (null before one ran), settings (the
//! controls' values), viewing ({run, side, draw, edited} while a run is loaded,
//! else null), note}`, and `set()` takes a `"study"` member beside or instead of
//! `a`/`b`/`both` (applied after them; a refused part changes nothing):
//!
//! - `{"study": {"tab": "robustness" | "view3d"}}` picks the centre tab;
//! - `{"study": {"draws": 50, "spread_pct": 20, "seed": 3, "wind": 0, "run": true}}`
//!   sets the controls (each optional) and starts a study of A and B
//!   (`"frames": true` forces the frame backend); the reply has
//!   `"study": {"started": runs}`; poll `state()` for the progress;
//! - `{"study": {"cancel": true}}` stops it (the finished rows stay);
//! - `{"study": {"load": k}}` loads run k into the 3D view and plots (and
//!   shows that tab); `{"study": {"back": true}}` returns to the nominal scenarios.
//!
//! The Sweep tab ([`crate::study::sweep`], [`crate::study::optimise`]) is in
//! both too: `state().study.sweep` is `{running, done, total, rows, cancelled,
//! backend, workers, elapsed_ms, note, settings {x, y, hold, metric, weights},
//! refused, spec, counts {ok, unstable, diverged, no_pair, pending}, best {cell,
//! ix, iy, value, coords, design}, picked, cells, values}` and
//! `state().study.optimise` is `{running, backend ("threads" | "workers" |
//! "frames"), evals, max_evals, cost, robust, best_cost, best_design,
//! best_limits, region {max_pole, min_zeta, min_decay}, presets, done, stopped,
//! runs, applied, elapsed_ms, note, refused}`:
//!
//! - `{"study": {"sweep": {"x": "real=-0.3:-3:30", "y": "re=-1:-4:30", "hold":
//!   "im=2", "metric": "rmse.x", "weights": {…}, "run": true}}}` sets the grid
//!   (each optional; `hold` null holds nothing more, `"im"` holds B's value)
//!   and starts it (reply `"study": {"cells": n}`); `"cancel": true` stops it;
//! - `{"study": {"sweep_pick": k}}` gives B cell k's poles (y–φ linked) and re-runs it;
//! - `{"study": {"optimise": {"max_evals": 60, "weights": {"chattering": 0.01},
//!   "robust": 0, "spread_pct": 20, "seed": 1, "min_zeta": 0.7, "min_decay": 0.4,
//!   "run": true}}}` starts the
//!   optimiser (on a web worker; in frames without one), `{"optimise": {"stop":
//!   true}}` stops it and `{"optimise": {"apply": true}}` gives B its best design.
//!
//! The menu bar's "Reproduce the paper" ([`crate::study::reproduce`]) is in both
//! too: `state().study.reproduce` is `{open, running, fraction, stage, runs,
//! backend ("threads" | "workers" | "frames": every study names where it runs
//! alike, `platform::background`), elapsed_ms, note, confirm,
//! outcome}`, `outcome` null or `{kind: "built", place, verdicts, claims,
//! figures, html_bytes, seconds}`, `{kind: "failed", message}` or `{kind:
//! "cancelled"}`:
//!
//! - `{"study": {"reproduce": {"run": true}}}` builds the report in web workers
//!   and offers it as a download (`"main_thread": true`: on the page's own
//!   thread, the fallback where no worker starts); `{"reproduce": {"cancel":
//!   true}}` stops it;
//! - natively `{"study": {"reproduce": {"dir": "PATH", "force": false}}}` builds
//!   it into a folder instead of asking with the dialog (a folder with
//!   something in it is refused, and asked about in the window, unless `force`).

use crate::app::SosmcApp;
use serde_json::json;
use std::cell::{OnceCell, RefCell};
use std::rc::Rc;
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;

/// The page's handle on the running lab (`window.sosmcLab`). Cheap to clone:
/// the runner and the context cell are shared.
#[wasm_bindgen]
#[derive(Clone)]
pub struct LabHandle {
    runner: eframe::WebRunner,
    /// The app's egui context, once the app exists: a change made between
    /// frames must ask for the frame that shows it.
    ctx: Rc<RefCell<Option<egui::Context>>>,
}

#[wasm_bindgen]
impl LabHandle {
    /// The app's state as JSON text, or `{"ready": false, "frames": 0}`
    /// while the app is starting (or after it stopped).
    pub fn state(&self) -> String {
        let offset = canvas_offset();
        self.with_app(|app| app.hook_state(offset))
            .unwrap_or_else(|| json!({"ready": false, "frames": 0}))
            .to_string()
    }

    /// Applies a change (JSON text) to the running lab; see the module's documentation.
    pub fn set(&self, change: String) -> String {
        let reply = self
            .with_app(|app| app.hook_set(&change))
            .unwrap_or_else(|| json!({"ok": false, "error": "the app is not running"}));
        self.repaint();
        reply.to_string()
    }
}

impl LabHandle {
    /// Runs `f` on the app between frames; `None` before the app exists,
    /// after a panic, or (never from page scripts) during a frame.
    fn with_app<R>(&self, f: impl FnOnce(&mut SosmcApp) -> R) -> Option<R> {
        let mut app = self.runner.app_mut::<SosmcApp>()?;
        Some(f(&mut app))
    }

    fn repaint(&self) {
        if let Some(ctx) = self.ctx.borrow().as_ref() {
            ctx.request_repaint();
        }
    }
}

thread_local! {
    /// The one running lab (kept for the page's lifetime).
    static LAB: OnceCell<LabHandle> = const { OnceCell::new() };
}

use crate::platform::document;

fn page_element(id: &str) -> Option<web_sys::HtmlElement> {
    document()?.get_element_by_id(id)?.dyn_into().ok()
}

/// Shows `msg` in the page's `#panic_message` element instead of a frozen canvas.
fn show_message(msg: &str) {
    if let Some(el) = page_element("panic_message") {
        el.set_text_content(Some(msg));
        el.set_hidden(false);
        let _ = el.style().set_property("display", "block");
    }
    hide_loading();
}

fn hide_loading() {
    if let Some(el) = page_element("loading_text") {
        let _ = el.style().set_property("display", "none");
    }
}

/// Runs when the wasm module is initialised (`init()` in the page).
#[wasm_bindgen(start)]
pub fn start() {
    console_error_panic_hook::set_once();
    let prev = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        prev(info);
        show_message(&format!(
            "The lab stopped because of an internal error. Reload the page to start again.\n\n{info}"
        ));
    }));
    let _ = eframe::WebLogger::init(log::LevelFilter::Warn);
    let handle = LabHandle {
        runner: eframe::WebRunner::new(),
        ctx: Rc::default(),
    };
    // Published before the app starts: `state()` says `ready: false` until then.
    let published = web_sys::window()
        .ok_or_else(|| JsValue::from("no window"))
        .and_then(|w| js_sys::Reflect::set(&w, &"sosmcLab".into(), &JsValue::from(handle.clone())));
    if let Err(e) = published {
        log::error!("could not publish window.sosmcLab: {e:?}");
    }
    LAB.with(|l| {
        let _ = l.set(handle.clone());
    });
    wasm_bindgen_futures::spawn_local(async move {
        let Some(canvas) = document()
            .and_then(|d| d.get_element_by_id("the_canvas_id"))
            .and_then(|e| e.dyn_into::<web_sys::HtmlCanvasElement>().ok())
        else {
            show_message("The page has no <canvas id=\"the_canvas_id\">.");
            return;
        };
        let ctx = handle.ctx.clone();
        let started = handle
            .runner
            .start(
                canvas,
                eframe::WebOptions::default(),
                Box::new(move |cc| {
                    *ctx.borrow_mut() = Some(cc.egui_ctx.clone());
                    Ok(Box::new(SosmcApp::new(cc)))
                }),
            )
            .await;
        match started {
            Ok(()) => hide_loading(),
            Err(e) => show_message(&format!("The lab could not start: {e:?}")),
        }
    });
    crate::platform::warmup::start();
}

/// The canvas's top-left corner in the page, CSS px (widget rectangles are
/// relative to the canvas; page scripts move the mouse in page coordinates).
fn canvas_offset() -> (f64, f64) {
    document()
        .and_then(|d| d.get_element_by_id("the_canvas_id"))
        .map(|c| {
            let r = c.get_bounding_client_rect();
            (r.left(), r.top())
        })
        .unwrap_or((0.0, 0.0))
}
