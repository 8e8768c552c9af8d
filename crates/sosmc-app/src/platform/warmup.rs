//! Warms the simulation's code up in the browser (wasm32 only), so that the
//! first re-run a user asks for is as fast as the later ones.
//!
//! A browser's engine first compiles wasm with a quick baseline compiler and
//! recompiles a function with its optimising compiler only once that function
//! has run for a while; a function already running keeps its baseline code
//! until its next call. So the lab's two runs at start-up are several times
//! slower than the steady ones, and the first re-run after them is still
//! often slower (headless Chromium 156 on a shared 2-core machine, 41 page
//! loads: median 12.1 ms, a fifth over 15 ms, against ~9 ms steady; with this
//! warm-up, 27 loads: median 10.0 ms, 7 % over 15 ms). The tiers
//! are per module instance, so the warm-up must run in the page's own
//! instance: this module runs short simulations of the paper's scenario (the
//! same code as a full run: one step is the same whatever the duration) and
//! the realised-pole analysis, in slices of a few milliseconds after the first
//! frames are on screen, until their time per simulated second stops falling,
//! then one whole run (the memory of a whole trajectory, as a re-run needs).
//!
//! Progress is published as `window.sosmcWarmup` (`{state, runs, sim_s,
//! slices, cpu_ms, first_ms_per_s, last_ms_per_s, started_ms, finished_ms}`,
//! times from `performance.now()`), for the browser tests. A page address
//! whose query has `nowarmup` skips it (to measure what it changes).

use sosmc::Scenario;
use std::cell::RefCell;
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;
use web_time::Instant;

/// Simulated seconds of one warm-up run (a 50th of the paper run).
const RUN_S: f64 = 1.0;
/// Stop a slice once it has taken this long, ms.
const SLICE_MS: f64 = 6.0;
/// Simulated seconds before the warm-up may stop (four paper runs).
const MIN_SIM_S: f64 = 200.0;
/// It stops at the latest after this many simulated seconds.
const MAX_SIM_S: f64 = 600.0;
/// Steady: the last slices' rates are within this factor of the fastest.
const STEADY: f64 = 1.2;
/// Slices that must be steady in a row.
const STEADY_SLICES: usize = 4;
/// Animation frames to wait for the app to show before the first slice at the latest.
const MAX_WAIT_FRAMES: u32 = 1800;
/// Frames after the app has started (its first frame painted) before the first slice.
const FRAMES_AFTER_START: u32 = 3;

struct Warmup {
    sosmc: Scenario,
    pid: Scenario,
    runs: usize,
    sim_s: f64,
    slices: usize,
    cpu_ms: f64,
    /// ms per simulated second of the SOSMC runs of each slice so far (a
    /// slice's worth of runs: the page's clock may be as coarse as 0.1 ms).
    rates: Vec<f64>,
    frames_waited: u32,
    frames_since_start: u32,
    started_ms: f64,
}

thread_local! {
    static STATE: RefCell<Option<Warmup>> = const { RefCell::new(None) };
}

/// Starts the warm-up (once; from `web::start`). It waits until the app has
/// shown its first frames, then runs in short slices between frames.
pub fn start() {
    let skip = web_sys::window()
        .and_then(|w| w.location().search().ok())
        .is_some_and(|q| q.contains("nowarmup"));
    if skip {
        publish("skipped", None);
        return;
    }
    // The lab's own sampling (`record_every`), so that recording the
    // trajectory warms up too.
    let short = |mut sc: Scenario| {
        sc.duration = RUN_S;
        sc
    };
    let sosmc = short(Scenario::default());
    let mut pid = sosmc.clone();
    pid.controller.kind = sosmc::ControllerKind::Pid;
    let fresh = STATE.with(|s| {
        let mut s = s.borrow_mut();
        if s.is_some() {
            return false;
        }
        *s = Some(Warmup {
            sosmc,
            pid,
            runs: 0,
            sim_s: 0.0,
            slices: 0,
            cpu_ms: 0.0,
            rates: Vec::new(),
            frames_waited: 0,
            frames_since_start: 0,
            started_ms: 0.0,
        });
        true
    });
    if fresh {
        publish("waiting", None);
        on_next_frame(wait_for_app);
    }
}

/// One animation frame of waiting: the app has started once the page's
/// loading text is hidden (`web::start` hides it when eframe is running).
fn wait_for_app() {
    let started = web_sys::window()
        .and_then(|w| w.document())
        .and_then(|d| d.get_element_by_id("loading_text"))
        .and_then(|e| e.dyn_into::<web_sys::HtmlElement>().ok())
        .is_none_or(|e| e.style().get_property_value("display").ok().as_deref() == Some("none"));
    let go = with_state(|w| {
        w.frames_waited += 1;
        if started {
            w.frames_since_start += 1;
        }
        w.frames_since_start >= FRAMES_AFTER_START || w.frames_waited >= MAX_WAIT_FRAMES
    });
    match go {
        Some(true) => {
            with_state(|w| w.started_ms = now_ms());
            publish("running", None);
            after_timeout(slice);
        }
        Some(false) => on_next_frame(wait_for_app),
        None => {}
    }
}

/// One slice: short runs until [`SLICE_MS`] has passed, then the next slice
/// after the browser has had its turn (a frame, input).
fn slice() {
    let t0 = Instant::now();
    let finished = with_state(|w| {
        w.slices += 1;
        let (mut sosmc_ms, mut sosmc_s) = (0.0, 0.0);
        while t0.elapsed().as_secs_f64() * 1e3 < SLICE_MS {
            let r0 = Instant::now();
            // The paper's SOSMC run is what the lab flies by default; the PID
            // baseline's runs get one in eight.
            let pid = w.runs % 8 == 7;
            let sc = if pid { &w.pid } else { &w.sosmc };
            let ok = std::hint::black_box(sosmc::run(std::hint::black_box(sc))).is_ok();
            let ms = r0.elapsed().as_secs_f64() * 1e3;
            if w.runs % 4 == 0 {
                let pose = sc.reference.waypoints.last().map_or([0.0; 4], |p| p.pose());
                let _ = std::hint::black_box(sosmc::realised_poles(sc, pose));
            }
            w.runs += 1;
            w.sim_s += sc.duration;
            if !ok {
                return true;
            }
            if !pid {
                sosmc_ms += ms;
                sosmc_s += sc.duration;
            }
        }
        if sosmc_s > 0.0 {
            w.rates.push(sosmc_ms / sosmc_s);
        }
        w.cpu_ms += t0.elapsed().as_secs_f64() * 1e3;
        w.sim_s >= MAX_SIM_S || (w.sim_s >= MIN_SIM_S && steady(&w.rates))
    });
    match finished {
        Some(true) => after_timeout(last_slice),
        Some(false) => {
            publish("running", None);
            after_timeout(slice);
        }
        None => {}
    }
}

/// One whole paper run, as the lab's re-run does it: the same work, and the
/// same memory (the trajectory of a whole run), so that the first re-run
/// neither grows the wasm memory nor touches fresh pages.
fn last_slice() {
    let t0 = Instant::now();
    let done = with_state(|w| {
        let mut sc = w.sosmc.clone();
        sc.duration = Scenario::default().duration;
        let _ = std::hint::black_box(sosmc::run(std::hint::black_box(&sc)));
        w.runs += 1;
        w.sim_s += sc.duration;
        w.slices += 1;
        w.cpu_ms += t0.elapsed().as_secs_f64() * 1e3;
    });
    if done.is_some() {
        publish("done", Some(now_ms()));
    }
}

/// The last [`STEADY_SLICES`] rates are all within [`STEADY`] of the best.
fn steady(rates: &[f64]) -> bool {
    let best = rates.iter().copied().fold(f64::INFINITY, f64::min);
    rates.len() >= STEADY_SLICES
        && rates[rates.len() - STEADY_SLICES..]
            .iter()
            .all(|&r| r <= best * STEADY)
}

fn with_state<R>(f: impl FnOnce(&mut Warmup) -> R) -> Option<R> {
    STATE.with(|s| s.borrow_mut().as_mut().map(f))
}

fn now_ms() -> f64 {
    web_sys::window()
        .and_then(|w| js_sys::Reflect::get(&w, &"performance".into()).ok())
        .and_then(|p| {
            let now = js_sys::Reflect::get(&p, &"now".into()).ok()?;
            now.dyn_ref::<js_sys::Function>()?.call0(&p).ok()?.as_f64()
        })
        .unwrap_or(0.0)
}

/// Writes `window.sosmcWarmup`.
fn publish(state: &str, finished_ms: Option<f64>) {
    let v = STATE.with(|s| {
        let s = s.borrow();
        let w = s.as_ref();
        serde_json::json!({
            "state": state,
            "runs": w.map_or(0, |w| w.runs),
            "sim_s": w.map_or(0.0, |w| w.sim_s),
            "slices": w.map_or(0, |w| w.slices),
            "cpu_ms": w.map_or(0.0, |w| w.cpu_ms),
            "first_ms_per_s": w.and_then(|w| w.rates.first().copied()),
            "last_ms_per_s": w.and_then(|w| w.rates.last().copied()),
            "started_ms": w.map(|w| w.started_ms),
            "finished_ms": finished_ms,
        })
    });
    let Some(window) = web_sys::window() else {
        return;
    };
    if let Ok(obj) = js_sys::JSON::parse(&v.to_string()) {
        let _ = js_sys::Reflect::set(&window, &"sosmcWarmup".into(), &obj);
    }
}

fn on_next_frame(f: fn()) {
    if let Some(w) = web_sys::window() {
        let cb = Closure::once_into_js(f);
        let _ = w.request_animation_frame(cb.unchecked_ref());
    }
}

fn after_timeout(f: fn()) {
    if let Some(w) = web_sys::window() {
        let cb = Closure::once_into_js(f);
        let _ = w.set_timeout_with_callback_and_timeout_and_arguments_0(cb.unchecked_ref(), 0);
    }
}
