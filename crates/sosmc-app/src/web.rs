//! The browser side (wasm32 only): start-up, panic message, URL hash,
//! download/upload, and the test hook `window.sosmcLab`.
//!
//! `window.sosmcLab.state()` returns a JSON string with a per-frame snapshot
//! (kept in a `thread_local`, written at the end of each frame);
//! `window.sosmcLab.set(json)` checks a `{"a"|"b"|"both": merge patch}` change
//! against the current scenarios, queues it for the next frame (as if the user
//! made it) and asks egui to repaint. It returns `{"ok": true}` or
//! `{"ok": false, "error": "..."}`.

use crate::app::SosmcApp;
use crate::lab::{Lab, Side};
use serde_json::{Value, json};
use sosmc::Scenario;
use std::cell::RefCell;
use std::collections::VecDeque;
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;

/// Something to apply at the start of the next frame.
enum Queued {
    Change(String),
    Import(Side, String),
}

#[derive(Default)]
struct Hook {
    /// The last frame's `state()` JSON.
    snapshot: String,
    queue: VecDeque<Queued>,
    ctx: Option<egui::Context>,
    /// Copies of the current scenarios, to check a `set()` before queueing it.
    scenarios: Option<[Scenario; 2]>,
    /// The per-run part of the snapshot, rebuilt when the lab's version changes.
    cached: Option<(u64, String, String)>,
    /// The hash last written to the address bar.
    written_hash: String,
}

thread_local! {
    static HOOK: RefCell<Hook> = RefCell::new(Hook::default());
    static RUNNER: RefCell<Option<eframe::WebRunner>> = const { RefCell::new(None) };
}

fn document() -> Option<web_sys::Document> {
    web_sys::window()?.document()
}

/// Shows `msg` in the page's `#panic_message` element instead of a frozen canvas.
fn show_message(msg: &str) {
    if let Some(el) = document()
        .and_then(|d| d.get_element_by_id("panic_message"))
        .and_then(|e| e.dyn_into::<web_sys::HtmlElement>().ok())
    {
        el.set_text_content(Some(msg));
        let _ = el.style().set_property("display", "block");
    }
    if let Some(el) = document()
        .and_then(|d| d.get_element_by_id("loading_text"))
        .and_then(|e| e.dyn_into::<web_sys::HtmlElement>().ok())
    {
        let _ = el.style().set_property("display", "none");
    }
}

fn hide_loading() {
    if let Some(el) = document()
        .and_then(|d| d.get_element_by_id("loading_text"))
        .and_then(|e| e.dyn_into::<web_sys::HtmlElement>().ok())
    {
        let _ = el.style().set_property("display", "none");
    }
}

fn ok_json() -> String {
    json!({"ok": true}).to_string()
}

fn err_json(e: &str) -> String {
    json!({"ok": false, "error": e}).to_string()
}

/// `window.sosmcLab.state()`.
fn state() -> String {
    HOOK.with(|h| {
        let h = h.borrow();
        if h.snapshot.is_empty() {
            json!({"ready": false, "frames": 0}).to_string()
        } else {
            h.snapshot.clone()
        }
    })
}

/// `window.sosmcLab.set(json)`.
fn set(change: String) -> String {
    let (result, ctx) = HOOK.with(|h| {
        let mut h = h.borrow_mut();
        let Some([a, b]) = &h.scenarios else {
            return (err_json("the app is not running yet"), None);
        };
        match crate::patch::propose_on(a, b, &change) {
            Ok(_) => {
                h.queue.push_back(Queued::Change(change));
                (ok_json(), h.ctx.clone())
            }
            Err(e) => (err_json(&e), None),
        }
    });
    if let Some(ctx) = ctx {
        ctx.request_repaint();
    }
    result
}

fn install_test_hook() -> Result<(), JsValue> {
    let window = web_sys::window().ok_or("no window")?;
    let obj = js_sys::Object::new();
    let state_fn = Closure::<dyn Fn() -> String>::new(state);
    let set_fn = Closure::<dyn Fn(String) -> String>::new(set);
    js_sys::Reflect::set(&obj, &"state".into(), state_fn.as_ref())?;
    js_sys::Reflect::set(&obj, &"set".into(), set_fn.as_ref())?;
    // The page keeps these for its whole life.
    state_fn.forget();
    set_fn.forget();
    js_sys::Reflect::set(&window, &"sosmcLab".into(), &obj)?;
    Ok(())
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
    if let Err(e) = install_test_hook() {
        log::error!("could not install window.sosmcLab: {e:?}");
    }
    wasm_bindgen_futures::spawn_local(async {
        let Some(canvas) = document()
            .and_then(|d| d.get_element_by_id("the_canvas_id"))
            .and_then(|e| e.dyn_into::<web_sys::HtmlCanvasElement>().ok())
        else {
            show_message("The page has no <canvas id=\"the_canvas_id\">.");
            return;
        };
        let runner = eframe::WebRunner::new();
        let started = runner
            .start(
                canvas,
                eframe::WebOptions::default(),
                Box::new(|cc| Ok(Box::new(SosmcApp::new(cc)))),
            )
            .await;
        match started {
            Ok(()) => hide_loading(),
            Err(e) => show_message(&format!("The lab could not start: {e:?}")),
        }
        RUNNER.with(|r| *r.borrow_mut() = Some(runner));
    });
}

/// Applies what `set()` and uploads queued since the last frame.
pub fn drain(app: &mut SosmcApp) {
    let queued = HOOK.with(|h| std::mem::take(&mut h.borrow_mut().queue));
    for q in queued {
        match q {
            Queued::Change(c) => {
                if let Err(e) = app.apply_change(&c) {
                    app.notice = Some((format!("Change refused: {e}"), true));
                }
            }
            Queued::Import(side, text) => app.import_text(side, &text),
        }
    }
}

fn canvas_offset() -> (f64, f64) {
    document()
        .and_then(|d| d.get_element_by_id("the_canvas_id"))
        .map(|c| {
            let r = c.get_bounding_client_rect();
            (r.left(), r.top())
        })
        .unwrap_or((0.0, 0.0))
}

fn metrics_json(lab: &Lab, side: Side) -> Value {
    lab.result(side)
        .and_then(|r| serde_json::to_value(&r.metrics).ok())
        .unwrap_or(Value::Null)
}

/// The per-run part of the snapshot (`"key": value, ...` without braces), and the hash.
fn run_fragment(lab: &Lab) -> (String, String) {
    let hash = crate::hash::encode(lab);
    let div = |s: Side| lab.result(s).is_none_or(|r| r.outcome.is_diverged());
    let ms = |s: Side| lab.run(s).map_or(0.0, |r| r.sim_ms);
    let preset = |s: Side| lab.preset(s).map(|p| p.name());
    let v = json!({
        "sim_ms": lab.last_sim_ms,
        "sim_ms_a": ms(Side::A),
        "sim_ms_b": ms(Side::B),
        "diverged": {"a": div(Side::A), "b": div(Side::B)},
        "outcome": {
            "a": lab.result(Side::A).map(|r| &r.outcome),
            "b": lab.result(Side::B).map(|r| &r.outcome),
        },
        "metrics": {"a": metrics_json(lab, Side::A), "b": metrics_json(lab, Side::B)},
        "params": {"a": lab.scenario(Side::A), "b": lab.scenario(Side::B)},
        "presets": {"a": preset(Side::A), "b": preset(Side::B)},
        "hash": hash,
        "version": lab.version,
    });
    let s = v.to_string();
    // Strip the outer braces: the per-frame fields are spliced in front.
    let inner = s
        .strip_prefix('{')
        .and_then(|t| t.strip_suffix('}'))
        .unwrap_or("")
        .to_string();
    (inner, hash)
}

/// Writes this frame's snapshot for `state()` and keeps the URL hash current.
pub fn publish(app: &SosmcApp, ctx: &egui::Context) {
    let (ox, oy) = canvas_offset();
    let mut widgets = serde_json::Map::new();
    for (name, r) in &app.widgets.0 {
        widgets.insert(
            (*name).to_string(),
            json!({
                "x": f64::from(r.min.x) + ox,
                "y": f64::from(r.min.y) + oy,
                "w": f64::from(r.width()),
                "h": f64::from(r.height()),
            }),
        );
    }
    let pointer_down = ctx.input(|i| i.pointer.any_down());
    let version = app.lab.version;
    HOOK.with(|h| {
        let mut h = h.borrow_mut();
        if h.ctx.is_none() {
            h.ctx = Some(ctx.clone());
        }
        if h.cached.as_ref().is_none_or(|c| c.0 != version) {
            let (frag, hash) = run_fragment(&app.lab);
            h.cached = Some((version, frag, hash));
            h.scenarios = Some([
                app.lab.scenario(Side::A).clone(),
                app.lab.scenario(Side::B).clone(),
            ]);
        }
        let (frag, hash) = match &h.cached {
            Some((_, f, hs)) => (f.clone(), hs.clone()),
            None => (String::new(), String::new()),
        };
        // Writing the address bar on every drag frame would hit the browser's
        // rate limit on history updates: wait until the pointer is released.
        if !pointer_down && hash != h.written_hash && set_location_hash(&hash).is_ok() {
            h.written_hash = hash;
        }
        let head = json!({
            "ready": app.frames > 0,
            "frames": app.frames,
            "frame_ms": app.frame_ms,
            "editing": app.editing.key(),
            "playback": {"t": app.playback.t, "playing": app.playback.playing},
            "widgets": Value::Object(widgets),
        })
        .to_string();
        let head = head.strip_suffix('}').unwrap_or(&head);
        h.snapshot = if frag.is_empty() {
            format!("{head}}}")
        } else {
            format!("{head},{frag}}}")
        };
    });
}

fn set_location_hash(hash: &str) -> Result<(), JsValue> {
    let w = web_sys::window().ok_or("no window")?;
    let url = format!("#{hash}");
    w.history()?
        .replace_state_with_url(&JsValue::NULL, "", Some(&url))
}

/// The page's address with `hash` as its fragment.
pub fn page_url_with_hash(hash: &str) -> String {
    let href = web_sys::window()
        .and_then(|w| w.location().href().ok())
        .unwrap_or_default();
    let base = href.split('#').next().unwrap_or("");
    format!("{base}#{hash}")
}

/// At start-up: the experiment in the URL hash, or the defaults with a notice.
pub fn restore_from_hash(app: &mut SosmcApp, _ctx: &egui::Context) {
    let hash = web_sys::window()
        .and_then(|w| w.location().hash().ok())
        .unwrap_or_default();
    let h = hash.trim_start_matches('#');
    if h.is_empty() {
        return;
    }
    match crate::hash::decode(h) {
        Ok([a, b]) => app.lab = Lab::new(a, b),
        Err(e) => {
            app.notice = Some((
                format!("The link's experiment could not be read ({e}); showing the defaults."),
                true,
            ));
        }
    }
}

/// Offers a download of `text` as a file named `name`.
pub fn download(name: &str, mime: &str, text: &str) -> Result<(), String> {
    let f = || -> Result<(), JsValue> {
        let doc = document().ok_or("no document")?;
        let parts = js_sys::Array::of1(&JsValue::from_str(text));
        let opts = web_sys::BlobPropertyBag::new();
        opts.set_type(mime);
        let blob = web_sys::Blob::new_with_str_sequence_and_options(&parts, &opts)?;
        let url = web_sys::Url::create_object_url_with_blob(&blob)?;
        let a: web_sys::HtmlAnchorElement = doc.create_element("a")?.dyn_into()?;
        a.set_href(&url);
        a.set_download(name);
        a.click();
        web_sys::Url::revoke_object_url(&url)?;
        Ok(())
    };
    f().map_err(|e| format!("{e:?}"))
}

/// Opens the browser's file picker; the chosen file is imported into `side` on a later frame.
pub fn upload(side: Side) {
    let f = || -> Result<(), JsValue> {
        let doc = document().ok_or("no document")?;
        let input: web_sys::HtmlInputElement = doc.create_element("input")?.dyn_into()?;
        input.set_type("file");
        input.set_accept(".json,application/json");
        let inp = input.clone();
        let on_change = Closure::once_into_js(move || {
            let Some(file) = inp.files().and_then(|l| l.get(0)) else {
                return;
            };
            wasm_bindgen_futures::spawn_local(async move {
                let text = wasm_bindgen_futures::JsFuture::from(file.text()).await;
                let ctx = HOOK.with(|h| {
                    let mut h = h.borrow_mut();
                    match text.ok().and_then(|t| t.as_string()) {
                        Some(t) => h.queue.push_back(Queued::Import(side, t)),
                        None => h.queue.push_back(Queued::Import(side, String::new())),
                    }
                    h.ctx.clone()
                });
                if let Some(ctx) = ctx {
                    ctx.request_repaint();
                }
            });
        });
        input.set_onchange(Some(on_change.unchecked_ref()));
        input.click();
        Ok(())
    };
    if let Err(e) = f() {
        log::error!("upload failed: {e:?}");
    }
}
