//! The Robustness tab, driven natively through the browser hook's methods
//! (`hook_set`, `hook_state`, the same the page calls) and by label: a study
//! runs to the end and agrees with the core's serial batch, a cancel keeps the
//! rows that finished, a run loads into the 3D view and back, and the tabs
//! leave the 3D view's layout as it was.

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use serde_json::{Value, json};
use sosmc::batch::{Spec, Variant, metric_keys, run_one, run_serial, summarise};
use sosmc::{MonteCarlo, Scenario};
use sosmc_app::study::CentreTab;
use sosmc_app::{Side, SosmcApp};
use std::time::{Duration, Instant};

fn harness() -> Harness<'static, SosmcApp> {
    crate::support::harness(800.0)
}

use crate::support::set;

fn study(h: &Harness<'_, SosmcApp>) -> Value {
    h.state().hook_state((0.0, 0.0))["study"].clone()
}

/// Steps frames until the study stops (a study's frames keep asking for the
/// next one, so `Harness::run` would never settle while it runs).
fn run_to_end(h: &mut Harness<'_, SosmcApp>) -> Value {
    let t0 = Instant::now();
    while study(h)["running"] == json!(true) {
        assert!(
            t0.elapsed() < Duration::from_secs(120),
            "the study did not end: {}",
            study(h)
        );
        h.step();
    }
    // One more frame draws the finished study.
    h.step();
    study(h)
}

/// The lab's A and B on a 5 s flight: studies in tests stay quick.
fn short(h: &mut Harness<'_, SosmcApp>) -> [Scenario; 2] {
    set(h, json!({"both": {"duration": 5}}));
    let lab = &h.state().lab;
    [lab.scenario(Side::A).clone(), lab.scenario(Side::B).clone()]
}

/// The study the hook's settings stand for, built here from the core alone.
fn spec(pair: &[Scenario; 2], draws: usize, spread: f64, seed: u64) -> Spec {
    let variants = ["A", "B"]
        .iter()
        .zip(pair)
        .map(|(n, sc)| Variant {
            name: n.to_string(),
            scenario: sc.clone(),
        })
        .collect();
    Spec::MonteCarlo(MonteCarlo::new(draws, spread, seed, variants))
}

fn serial_summary(spec: &Spec) -> Value {
    let rows = run_serial(spec, 0..spec.len());
    serde_json::to_value(summarise(&rows, &metric_keys())).expect("JSON")
}

#[test]
fn a_study_through_the_hook_matches_the_serial_batch() {
    let mut h = harness();
    let pair = short(&mut h);
    let reply = set(
        &mut h,
        json!({"study": {"tab": "robustness", "draws": 6, "spread_pct": 20, "seed": 3, "run": true}}),
    );
    assert_eq!(reply["study"]["started"], json!(12));
    let s = study(&h);
    assert_eq!(s["tab"], json!("robustness"));
    assert_eq!(s["total"], json!(12));
    assert_eq!(s["backend"], json!("threads"));
    let s = run_to_end(&mut h);
    assert_eq!(
        (s["done"].clone(), s["rows"].clone()),
        (json!(12), json!(12))
    );
    assert_eq!(s["cancelled"], json!(false));
    assert_eq!(s["stale"], json!(false));
    assert_eq!(
        s["spec"],
        json!({"draws": 6, "spread_pct": 20.0, "seed": 3, "wind": 0.0})
    );
    assert!(s["elapsed_ms"].as_f64().is_some_and(|ms| ms > 0.0), "{s}");
    let want = serial_summary(&spec(&pair, 6, 20.0, 3));
    assert_eq!(s["summary"], want);
    for g in want.as_array().into_iter().flatten() {
        assert_eq!(g["runs"], json!(6), "{g}");
    }
    // The view shows the counts and the table.
    assert!(h.query_by_label_contains("Per metric").is_some());
    assert!(
        h.query_all_by_label("RMSE x (m)").count() >= 2,
        "a box and a table row"
    );
    // An edit of B makes the study stale, and says so.
    set(&mut h, json!({"b": {"preset": "eq19"}}));
    h.step();
    assert_eq!(study(&h)["stale"], json!(true));
    assert!(
        h.query_by_label_contains("changed since this study ran")
            .is_some()
    );
}

#[test]
fn the_frame_backend_gives_the_same_rows() {
    let mut h = harness();
    let pair = short(&mut h);
    set(
        &mut h,
        json!({"study": {"draws": 4, "spread_pct": 40, "seed": 9, "wind": 0.5, "run": true, "frames": true}}),
    );
    assert_eq!(study(&h)["backend"], json!("frames"));
    let s = run_to_end(&mut h);
    assert_eq!(s["done"], json!(8));
    let mut sp = spec(&pair, 4, 40.0, 9);
    if let Spec::MonteCarlo(mc) = &mut sp {
        mc.wind = 0.5;
    }
    assert_eq!(s["summary"], serial_summary(&sp));
    let rows = h.state().study.runner.rows().to_vec();
    assert_eq!(rows, run_serial(&sp, 0..8));
}

#[test]
fn cancel_stops_midway_and_keeps_the_rows_that_finished() {
    let mut h = harness();
    set(
        &mut h,
        json!({"study": {"tab": "robustness", "draws": 2000, "spread_pct": 30, "seed": 5, "run": true}}),
    );
    let t0 = Instant::now();
    while study(&h)["done"].as_u64().unwrap_or(0) < 4 {
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "no progress: {}",
            study(&h)
        );
        h.step();
    }
    let reply = set(&mut h, json!({"study": {"cancel": true}}));
    assert_eq!(reply["study"]["started"], Value::Null);
    let s = run_to_end(&mut h);
    let (done, total) = (
        s["done"].as_u64().unwrap_or(0),
        s["total"].as_u64().unwrap_or(0),
    );
    assert_eq!(total, 4000);
    assert!(done >= 4 && done < total, "{s}");
    assert_eq!(s["rows"], json!(done), "every finished run is kept");
    assert_eq!(s["cancelled"], json!(true));
    assert!(h.query_by_label_contains("Cancelled:").is_some());
    // The rows kept are those runs' own rows, in index order.
    let app = h.state();
    let rows = app.study.runner.rows();
    let sp = app
        .study
        .ran
        .as_ref()
        .map(|r| r.spec.clone())
        .expect("a study");
    assert!(rows.windows(2).all(|w| w[0].run < w[1].run));
    for r in rows.iter().step_by((rows.len() / 5).max(1)) {
        assert_eq!(Some(r), run_one(&sp, r.run).as_ref());
    }
    let groups: u64 = s["summary"]
        .as_array()
        .into_iter()
        .flatten()
        .map(|g| g["runs"].as_u64().unwrap_or(0))
        .sum();
    assert_eq!(groups, done);
}

#[test]
fn loading_a_run_shows_it_in_the_3d_view_and_back_restores_nominal() {
    let mut h = harness();
    let pair = short(&mut h);
    set(
        &mut h,
        json!({"study": {"tab": "robustness", "draws": 3, "spread_pct": 50, "seed": 2, "run": true}}),
    );
    run_to_end(&mut h);
    let sp = spec(&pair, 3, 50.0, 2);
    // Run 3: B on draw 1; A is shown on the same draw (run 2).
    set(&mut h, json!({"study": {"load": 3}}));
    h.run();
    let s = study(&h);
    assert_eq!(s["tab"], json!("view3d"));
    assert_eq!(
        s["viewing"],
        json!({"run": 3, "side": "b", "draw": 1, "edited": false})
    );
    assert_eq!(s["stale"], json!(false), "a loaded run is not an edit");
    let job = |k: usize| sp.job(k).and_then(|j| j.scenario.ok()).expect("a job");
    let lab = &h.state().lab;
    assert_eq!(lab.scenario(Side::B), &job(3));
    assert_eq!(lab.scenario(Side::A), &job(2));
    assert_ne!(lab.scenario(Side::B).plant.m, pair[1].plant.m);
    // The 3D view and plots show that run: its metrics are the study's row.
    let row = run_one(&sp, 3).expect("a row");
    let rmse = lab.result(Side::B).expect("a run").metrics.rmse.x;
    assert_eq!(row.metric("rmse.x"), Some(sosmc::batch::Cell::Value(rmse)));
    assert!(h.query_by_label_contains("Viewing run 3").is_some());
    assert!(h.state().widgets.0.contains_key("canvas3d"));
    // Back to nominal, by the banner's button.
    h.get_by_label("back to nominal").click();
    h.run();
    let lab = &h.state().lab;
    assert_eq!(lab.scenario(Side::A), &pair[0]);
    assert_eq!(lab.scenario(Side::B), &pair[1]);
    assert_eq!(study(&h)["viewing"], Value::Null);
    assert!(h.query_by_label_contains("Viewing run").is_none());
}

#[test]
fn the_tabs_leave_the_3d_views_layout_as_it_was() {
    let mut h = harness();
    let before = h.state().widgets.0.clone();
    assert!(before.contains_key("canvas3d") && before.contains_key("plots"));
    h.get_by_label("Robustness").click();
    h.run();
    assert_eq!(h.state().centre_tab, CentreTab::Robustness);
    let w = &h.state().widgets.0;
    assert!(!w.contains_key("canvas3d") && !w.contains_key("plots"));
    assert!(w.contains_key("study_run"));
    // The side panels did not move.
    assert_eq!(w.get("phi"), before.get("phi"));
    assert_eq!(w.get("metrics"), before.get("metrics"));
    h.get_by_label("3D view").click();
    h.run();
    assert_eq!(h.state().centre_tab, CentreTab::View3d);
    let after = &h.state().widgets.0;
    for name in ["canvas3d", "plots", "phi", "metrics", "timeline"] {
        assert_eq!(after.get(name), before.get(name), "{name}");
    }
}

#[test]
fn the_run_button_and_a_runs_view_button_work_by_hand() {
    let mut h = harness();
    short(&mut h);
    h.get_by_label("Robustness").click();
    h.run();
    assert!(h.query_by_label_contains("Press Run").is_some());
    h.state_mut().study.settings.draws = 2;
    h.get_by_label("Run").click();
    h.step();
    let s = run_to_end(&mut h);
    assert_eq!(
        (s["done"].clone(), s["total"].clone()),
        (json!(4), json!(4))
    );
    // The list's first "view" is the worst run of RMSE x.
    let order = {
        let app = h.state_mut();
        let col = metric_keys()
            .iter()
            .position(|k| k == "rmse.x")
            .expect("rmse.x");
        app.study.order(col)
    };
    let worst = h.state().study.runner.rows()[order[0]].run;
    // The list is below the fold: press its first button as a screen reader would.
    h.get_all_by_label("view")
        .next()
        .expect("a view button")
        .click_accesskit();
    h.run();
    assert_eq!(study(&h)["viewing"]["run"], json!(worst));
    assert_eq!(h.state().centre_tab, CentreTab::View3d);
}

#[test]
fn bad_study_commands_are_refused_and_change_nothing() {
    let mut h = harness();
    let before = h.state().hook_state((0.0, 0.0));
    for (change, says) in [
        (json!({"study": {"draws": 0}}), "study.draws"),
        (json!({"study": {"draws": 5001}}), "study.draws"),
        (json!({"study": {"spread_pct": 91}}), "study.spread_pct"),
        (json!({"study": {"spread_pct": "lots"}}), "study.spread_pct"),
        (json!({"study": {"seed": -1}}), "study.seed"),
        (json!({"study": {"wind": -0.1}}), "study.wind"),
        (json!({"study": {"tab": "heatmap"}}), "study.tab"),
        (json!({"study": {"bogus": 1}}), "study.bogus"),
        (json!({"study": {"run": "yes"}}), "study.run"),
        (json!({"study": {"load": 0}}), "no study has run"),
        (json!({"study": 3}), "study: expected an object"),
        (json!({"study": {"run": true}, "b": {"dt": -1}}), "dt"),
    ] {
        let reply = h.state_mut().hook_set(&change.to_string());
        assert_eq!(reply["ok"], json!(false), "{change}");
        let e = reply["error"].as_str().unwrap_or_default();
        assert!(e.contains(says), "{change}: {e}");
    }
    h.step();
    let after = h.state().hook_state((0.0, 0.0));
    assert_eq!(before["study"], after["study"]);
    assert_eq!(before["params"], after["params"]);
    assert_eq!(after["study"]["running"], json!(false));
    // A load past the end of a study that ran is refused too.
    short(&mut h);
    set(&mut h, json!({"study": {"draws": 1, "run": true}}));
    run_to_end(&mut h);
    let reply = h.state_mut().hook_set(r#"{"study": {"load": 2}}"#);
    assert!(
        reply["error"]
            .as_str()
            .is_some_and(|e| e.contains("run 2 is not in the study")),
        "{reply}"
    );
}
