//! The Sweep tab and the optimiser, driven natively through the browser hook's
//! methods (`hook_set`, `hook_state`, what the page calls) and by label: a
//! small grid agrees with the core's serial batch of the same `Spec::Sweep`,
//! its non-Hurwitz column is marked so, a click (a pick) gives B a cell's
//! design, bad settings are refused with the core's words and change nothing,
//! and a short optimisation beats every preset, is the same in frames as on
//! its thread, and applies to B.

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use serde_json::{Value, json};
use sosmc::batch::{Row, Spec, run_serial};
use sosmc::optimize::{Problem, optimize};
use sosmc::sweep::{Axis, Param, Sweep};
use sosmc::{Design, Scenario};
use sosmc_app::study::sweep::Measure;
use sosmc_app::{Side, SosmcApp};
use std::time::{Duration, Instant};

fn harness() -> Harness<'static, SosmcApp> {
    crate::support::harness(900.0)
}

use crate::support::set;

fn refused(h: &mut Harness<'_, SosmcApp>, change: Value) -> String {
    let reply = h.state_mut().hook_set(&change.to_string());
    assert_eq!(
        reply["ok"],
        json!(false),
        "{change} was not refused: {reply}"
    );
    reply["error"].as_str().unwrap_or_default().to_string()
}

fn study(h: &Harness<'_, SosmcApp>) -> Value {
    h.state().hook_state((0.0, 0.0))["study"].clone()
}

/// Steps frames until `part` of the study (sweep or optimise) stops running.
fn run_to_end(h: &mut Harness<'_, SosmcApp>, part: &str) -> Value {
    let t0 = Instant::now();
    while study(h)[part]["running"] == json!(true) {
        assert!(
            t0.elapsed() < Duration::from_secs(240),
            "the {part} did not end: {}",
            study(h)[part]
        );
        h.step();
    }
    h.step();
    study(h)[part].clone()
}

/// B on a 4 s flight: grids and searches in tests stay quick.
fn short(h: &mut Harness<'_, SosmcApp>) -> Scenario {
    set(h, json!({"both": {"duration": 4}}));
    h.state().lab.scenario(Side::B).clone()
}

/// The 3×2 grid of these tests: its first column (real = 0.5) is not Hurwitz.
const X: &str = "real=0.5:-1.5:3";
const Y: &str = "re=-2:-3:2";

fn core_sweep(b: &Scenario) -> Sweep {
    Sweep {
        base: b.clone(),
        x: Axis::parse(X).expect("axis"),
        y: Axis::parse(Y).expect("axis"),
        hold: vec![(Param::Im, 2.0)],
    }
}

fn start_small(h: &mut Harness<'_, SosmcApp>, frames: bool) -> Value {
    let reply = set(
        h,
        json!({"study": {"tab": "sweep", "sweep": {"x": X, "y": Y, "hold": "im=2", "metric": "rmse.x", "run": true, "frames": frames}}}),
    );
    assert_eq!(reply["study"]["cells"], json!(6));
    run_to_end(h, "sweep")
}

#[test]
fn a_small_sweep_through_the_hook_matches_the_serial_batch() {
    let mut h = harness();
    let b = short(&mut h);
    let s = start_small(&mut h, false);
    assert_eq!(s["backend"], json!("threads"));
    assert_eq!((s["done"].clone(), s["rows"].clone()), (json!(6), json!(6)));
    let spec = Spec::Sweep(Box::new(core_sweep(&b)));
    let want: Vec<Row> = run_serial(&spec, 0..6);
    assert_eq!(h.state().sweep.runner.rows(), &want[..]);
    // The real = 0.5 column (ix = 0) is unstable and marked so; the rest flew.
    assert_eq!(
        s["cells"],
        json!(["unstable", "ok", "ok", "unstable", "ok", "ok"])
    );
    assert_eq!(
        s["counts"],
        json!({"ok": 4, "unstable": 2, "diverged": 0, "no_pair": 0, "pending": 0})
    );
    // The best cell is the lowest RMSE x of the rows.
    let keys = sosmc::batch::metric_keys();
    let col = keys.iter().position(|k| k == "rmse.x").expect("key");
    let best = want
        .iter()
        .filter_map(|r| match r.metrics[col] {
            sosmc::batch::Cell::Value(v) if r.status == sosmc::batch::Status::Ok => {
                Some((r.run, v))
            }
            _ => None,
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .expect("a cell flew");
    assert_eq!(s["best"]["cell"], json!(best.0));
    assert_eq!(s["best"]["value"], json!(best.1));
    // The tab shows the counts and the refusal-free controls.
    assert!(h.query_by_label_contains("2 not Hurwitz").is_some());
    assert!(h.query_by_label_contains("Refused").is_none());
}

#[test]
fn the_frame_backend_gives_the_same_grid() {
    let mut h = harness();
    let b = short(&mut h);
    let s = start_small(&mut h, true);
    assert_eq!(s["backend"], json!("frames"));
    let spec = Spec::Sweep(Box::new(core_sweep(&b)));
    assert_eq!(h.state().sweep.runner.rows(), &run_serial(&spec, 0..6)[..]);
}

#[test]
fn a_pick_gives_b_the_cells_design_and_reruns_it() {
    let mut h = harness();
    let b = short(&mut h);
    start_small(&mut h, false);
    let version = h.state().lab.version;
    let reply = set(&mut h, json!({"study": {"sweep_pick": 4}}));
    assert_eq!(reply["ok"], json!(true));
    let want: Design = core_sweep(&b).cell(4).design.expect("a pair");
    let pl = h.state().lab.scenario(Side::B).controller.placement;
    assert_eq!(pl.x_theta, want);
    assert_eq!(pl.y_phi, None, "y–φ linked");
    assert!(h.state().lab.version > version, "B re-ran");
    assert_eq!(study(&h)["sweep"]["picked"], json!(4));
    // The run of B is that cell's run: the same RMSE x as the cell's row.
    let row = h.state().sweep.row(4).cloned().expect("row");
    let keys = sosmc::batch::metric_keys();
    let col = keys.iter().position(|k| k == "rmse.x").expect("key");
    let rmse = h.state().lab.result(Side::B).expect("run").metrics.rmse.x;
    assert_eq!(row.metrics[col], sosmc::batch::Cell::Value(rmse));
    // Past the end: refused, B unchanged.
    let e = refused(&mut h, json!({"study": {"sweep_pick": 6}}));
    assert!(e.contains("cell 6 is not in the sweep"), "{e}");
    assert_eq!(h.state().lab.scenario(Side::B).controller.placement, pl);
}

#[test]
fn bad_settings_are_refused_with_the_cores_words_and_change_nothing() {
    let mut h = harness();
    short(&mut h);
    let before = h.state().sweep.settings.clone();
    for (sweep, words) in [
        (json!({"x": "real=-1:-1:3", "run": true}), "FROM = TO"),
        (json!({"x": "real=-1:-2:0"}), "the count must be 1..=200"),
        (json!({"y": "re=-1:-2:201"}), "the count must be 1..=200"),
        (
            json!({"x": "re=-1:-2:3", "y": "re=-1:-3:3"}),
            "on both axes",
        ),
        (
            json!({"x": "re=-1:-2:3", "y": "im=1:3:3", "hold": "zeta=0.7"}),
            "more than two of re, im, zeta, wn",
        ),
        (
            json!({"metric": "cost", "weights": {"chattering": -0.5}}),
            "the weight must be a finite number ≥ 0",
        ),
        (json!({"metric": "nope"}), "unknown metric `nope`"),
        (json!({"x": "speed=1:2:3"}), "unknown axis `speed`"),
        (json!({"hold": "real=NaN"}), "not a finite number"),
    ] {
        let e = refused(&mut h, json!({"study": {"sweep": sweep}}));
        assert!(e.contains(words), "{sweep}: {e}");
        assert_eq!(
            h.state().sweep.settings,
            before,
            "{sweep} changed the settings"
        );
        assert!(h.state().sweep.ran.is_none());
    }
    for (opt, words) in [
        (json!({"weights": {"tilt": -1}, "run": true}), "≥ 0"),
        (
            json!({"max_evals": 3, "run": true}),
            "max-evals: must be at least 9",
        ),
        (json!({"apply": true}), "no optimisation has run yet"),
    ] {
        let e = refused(&mut h, json!({"study": {"optimise": opt}}));
        assert!(e.contains(words), "{opt}: {e}");
    }
    let e = refused(&mut h, json!({"study": {"sweep_pick": 0}}));
    assert!(e.contains("no sweep has run yet"), "{e}");
    // Typed into the controls, a bad setting shows the core's refusal and
    // disables Run; nothing panics.
    set(&mut h, json!({"study": {"tab": "sweep"}}));
    h.state_mut().sweep.settings.x.count = 0;
    h.state_mut().sweep.settings.measure = Measure::Cost;
    h.state_mut().sweep.settings.weights.rmse_x = -1.0;
    h.run();
    assert!(
        h.query_by_label_contains("Refused: x: the count must be 1..=200, got 0")
            .is_some()
    );
    h.state_mut().sweep.settings.x.count = 3;
    h.run();
    assert!(
        h.query_by_label_contains("the weight must be a finite number ≥ 0")
            .is_some()
    );
    h.state_mut().sweep.settings = before;
    h.run();
    assert!(h.query_by_label_contains("Refused").is_none());
}

/// The rows of a spec, one run serially, a set on one thread (what the frames
/// and the thread's single runs use).
fn serial(spec: &Spec) -> Vec<Row> {
    run_serial(spec, 0..spec.len())
}

#[test]
fn a_short_optimisation_beats_every_preset_and_applies_to_b() {
    let mut h = harness();
    let b = short(&mut h);
    set(
        &mut h,
        json!({"study": {"optimise": {"max_evals": 12, "weights": {"chattering": 0.01}, "run": true}}}),
    );
    let o = run_to_end(&mut h, "optimise");
    assert_eq!(o["backend"], json!("threads"));
    assert_eq!(o["done"], json!(true));
    assert_eq!(o["stopped"], json!(false));
    assert_eq!(o["evals"], json!(12));
    let best = o["best_cost"].as_f64().expect("a finite best");
    let presets = o["presets"].as_object().expect("presets");
    assert_eq!(presets.len(), 5);
    for (name, p) in presets {
        if let Some(c) = p["cost"].as_f64() {
            assert!(best <= c, "best {best} > {name}'s {c}");
        }
    }
    // The core's search of the same problem finds the same design.
    let mut problem = Problem::new(b.clone());
    // The hook set chattering's weight; the lab's default tilt weight stays.
    problem.cost = sosmc::cost::Cost::parse(
        "rmse.x + rmse.y + 0.01*chattering.u2 + 0.01*chattering.u3 \
         + peak_tilt.phi + peak_tilt.theta",
    )
    .expect("cost");
    problem.max_evals = 12;
    let found = optimize(&problem, &serial, &mut |_| true);
    assert_eq!(o["best_design"], json!(found.best.design));
    assert_eq!(best, found.best.cost);
    // Inside the region: every Re p ≤ −α, the pair's ζ ≥ ζmin.
    assert!(problem.admits(&found.best.design));
    assert!(
        found
            .best
            .design
            .poles()
            .iter()
            .all(|p| p.re <= -problem.min_decay)
    );
    assert_eq!(o["region"]["min_zeta"], json!(problem.min_zeta));
    assert!(o["best_limits"].is_array());
    // The search path is drawn on the s-plane: the app hands it over.
    assert_eq!(h.state().optimiser.path.len(), 12);
    // Apply to B.
    let reply = set(&mut h, json!({"study": {"optimise": {"apply": true}}}));
    assert_eq!(reply["rerun"], json!([]));
    let pl = h.state().lab.scenario(Side::B).controller.placement;
    assert_eq!(pl.x_theta, found.best.design);
    assert_eq!(pl.y_phi, None);
    assert_eq!(study(&h)["optimise"]["applied"], json!(true));
    h.run();
    assert!(
        h.query_by_label_contains("B flies this design").is_some() || {
            // The label is in the Sweep tab.
            set(&mut h, json!({"study": {"tab": "sweep"}}));
            h.run();
            h.query_by_label_contains("B flies this design").is_some()
        }
    );
}

#[test]
fn in_frames_the_search_is_the_threads_search() {
    let mut h = harness();
    short(&mut h);
    let go = |h: &mut Harness<'_, SosmcApp>, frames: bool| {
        set(
            h,
            json!({"study": {"optimise": {"max_evals": 14, "robust": 2, "spread_pct": 10, "seed": 4, "run": true, "frames": frames}}}),
        );
        run_to_end(h, "optimise");
        h.state().optimiser.found.clone().expect("found")
    };
    let thread = go(&mut h, false);
    let frames = go(&mut h, true);
    assert_eq!(study(&h)["optimise"]["backend"], json!("frames"));
    assert_eq!(frames.path, thread.path);
    assert_eq!(frames.best, thread.best);
    assert_eq!(frames.presets, thread.presets);
    assert_eq!(frames.runs, thread.runs);
}

#[test]
fn stop_ends_the_search_and_keeps_its_best() {
    let mut h = harness();
    short(&mut h);
    for frames in [false, true] {
        set(
            &mut h,
            json!({"study": {"optimise": {"max_evals": 400, "run": true, "frames": frames}}}),
        );
        let t0 = Instant::now();
        while study(&h)["optimise"]["evals"].as_u64().unwrap_or(0) < 7 {
            assert!(t0.elapsed() < Duration::from_secs(120));
            h.step();
        }
        set(&mut h, json!({"study": {"optimise": {"stop": true}}}));
        let o = run_to_end(&mut h, "optimise");
        assert_eq!(o["stopped"], json!(true), "{o}");
        let n = o["evals"].as_u64().unwrap_or(0);
        assert!((7..400).contains(&n), "{o}");
        assert!(o["best_cost"].as_f64().is_some(), "{o}");
        set(&mut h, json!({"study": {"optimise": {"apply": true}}}));
        assert_eq!(study(&h)["optimise"]["applied"], json!(true));
    }
}

#[test]
fn the_sweep_tab_by_hand() {
    let mut h = harness();
    short(&mut h);
    h.get_by_label("Sweep & optimise").click();
    h.run();
    assert!(h.query_by_label_contains("Press Run").is_some());
    h.state_mut().sweep.settings.x = Axis::parse("real=-0.5:-2:4").expect("axis");
    h.state_mut().sweep.settings.y = Axis::parse("re=-1.5:-3:3").expect("axis");
    h.run();
    h.get_by_label("Run").click();
    // The click is read in the next frame, which starts the sweep.
    h.step();
    h.step();
    assert_eq!(study(&h)["sweep"]["total"], json!(12));
    let s = run_to_end(&mut h, "sweep");
    assert_eq!(s["counts"]["ok"], json!(12), "{s}");
    assert!(h.query_by_label_contains("12 flew").is_some());
    assert!(h.query_by_label_contains("best RMSE x").is_some());
}

#[test]
fn the_labs_default_weights_are_the_cores_default_cost() {
    use sosmc_app::study::sweep::Weights;
    assert_eq!(
        Weights::default().cost().expect("valid"),
        sosmc::cost::Cost::default()
    );
}

#[test]
fn the_optimisers_region_is_set_and_refused_through_the_hook() {
    let mut h = harness();
    short(&mut h);
    let err = refused(&mut h, json!({"study": {"optimise": {"min_zeta": 1.2}}}));
    assert!(err.contains("min-zeta"), "{err}");
    let err = refused(
        &mut h,
        json!({"study": {"optimise": {"min_decay": "fast"}}}),
    );
    assert!(err.contains("study.optimise.min_decay"), "{err}");
    set(
        &mut h,
        json!({"study": {"optimise": {"min_zeta": 0.8, "min_decay": 0.6, "max_evals": 10, "run": true}}}),
    );
    let o = run_to_end(&mut h, "optimise");
    assert_eq!(o["region"]["min_zeta"], json!(0.8));
    assert_eq!(o["region"]["min_decay"], json!(0.6));
    let d: Design = serde_json::from_value(o["best_design"].clone()).expect("design");
    for p in d.poles() {
        assert!(p.re <= -0.6, "{p:?}");
        if p.im != 0.0 {
            assert!(-p.re / p.abs() >= 0.8 - 1e-12, "{p:?}");
        }
    }
}

#[test]
fn a_grid_is_stale_once_bs_scenario_changes_but_not_when_a_cell_is_picked() {
    let mut h = harness();
    short(&mut h);
    let s = start_small(&mut h, false);
    assert_eq!(s["stale"], json!(false));
    // Picking a cell changes only B's x–θ design: the grid still stands.
    set(&mut h, json!({"study": {"sweep_pick": 4}}));
    assert_eq!(study(&h)["sweep"]["stale"], json!(false));
    // A new boundary layer on B makes it a grid of another scenario.
    set(
        &mut h,
        json!({"b": {"controller": {"gains": {"boundary_layer": 0.2}}}}),
    );
    assert_eq!(study(&h)["sweep"]["stale"], json!(true));
    set(&mut h, json!({"study": {"tab": "sweep"}}));
    h.run();
    assert!(
        h.query_by_label_contains("B's scenario changed since this grid ran")
            .is_some()
    );
}

#[test]
fn a_grid_holding_bs_own_value_is_stale_once_bs_design_moves() {
    let mut h = harness();
    short(&mut h);
    // Held at im = 2 given: B's design feeds nothing, a new preset leaves it.
    start_small(&mut h, false);
    set(&mut h, json!({"b": {"preset": "table1"}}));
    assert_eq!(study(&h)["sweep"]["stale"], json!(false));
    // Held at B's own im: a preset with another im makes Run fly another grid.
    set(
        &mut h,
        json!({"study": {"sweep": {"hold": "im", "run": true}}}),
    );
    let s = run_to_end(&mut h, "sweep");
    assert_eq!(s["stale"], json!(false), "{s}");
    set(&mut h, json!({"b": {"preset": "s33"}}));
    assert_eq!(study(&h)["sweep"]["stale"], json!(true));
    // PID gains are no part of an SOSMC grid.
    set(&mut h, json!({"study": {"sweep": {"run": true}}}));
    run_to_end(&mut h, "sweep");
    set(
        &mut h,
        json!({"b": {"controller": {"pid": {"kp_xy": 1.5}}}}),
    );
    assert_eq!(study(&h)["sweep"]["stale"], json!(false));
}

/// A loop grid (delay × control rate) around B's own design: the core's
/// batch of the same sweep, and a pick gives B the cell's loop (not its
/// poles) without making the grid stale.
#[test]
fn a_loop_sweep_flies_bs_design_and_a_pick_gives_b_the_cells_loop() {
    let mut h = harness();
    let b = short(&mut h);
    let (x, y) = ("delay=0:0.004:2", "control_rate=1000:250:2");
    let reply = set(
        &mut h,
        json!({"study": {"tab": "sweep", "sweep": {"x": x, "y": y, "hold": null, "metric": "rmse.x", "run": true}}}),
    );
    assert_eq!(reply["study"]["cells"], json!(4));
    let s = run_to_end(&mut h, "sweep");
    assert_eq!(s["cells"], json!(["ok", "ok", "ok", "ok"]), "{s}");
    let mut base = b.clone();
    base.controller.kind = sosmc::ControllerKind::Sosmc;
    let spec = Spec::Sweep(Box::new(Sweep {
        base,
        x: Axis::parse(x).expect("axis"),
        y: Axis::parse(y).expect("axis"),
        hold: vec![],
    }));
    assert_eq!(h.state().sweep.runner.rows(), &run_serial(&spec, 0..4)[..]);
    let design = b.controller.placement;
    set(&mut h, json!({"study": {"sweep_pick": 3}}));
    let now = h.state().lab.scenario(Side::B).clone();
    assert_eq!(now.mixer.delay, 0.004);
    assert_eq!(now.mixer.control_period, Some(1.0 / 250.0));
    assert_eq!(now.controller.placement, design, "the poles stay B's");
    assert!(
        !h.state().sweep.stale(&h.state().lab),
        "a pick is not a change of context"
    );
    let row = h.state().sweep.row(3).cloned().expect("row");
    let col = sosmc::batch::metric_keys()
        .iter()
        .position(|k| k == "rmse.x")
        .expect("key");
    let rmse = h.state().lab.result(Side::B).expect("run").metrics.rmse.x;
    assert_eq!(row.metrics[col], sosmc::batch::Cell::Value(rmse));
    // A change of B elsewhere does make it stale.
    set(&mut h, json!({"both": {"duration": 3}}));
    assert!(h.state().sweep.stale(&h.state().lab));
}
