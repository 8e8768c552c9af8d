//! Save/load through the app (native paths) and playback, driven headlessly.
// File paths are native only; on wasm32 the same actions go through downloads.
#![cfg(not(target_arch = "wasm32"))]

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use sosmc_app::model::files::FileAction;
use sosmc_app::{Side, SosmcApp};

fn harness() -> Harness<'static, SosmcApp> {
    crate::support::harness(800.0)
}

fn temp_path(name: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("sosmc-app-test-{}-{name}", std::process::id()))
}

#[test]
fn a_file_that_does_not_parse_shows_the_cores_error_and_changes_nothing() {
    let mut h = harness();
    let before = h.state().lab.scenario(Side::A).clone();
    let version = h.state().lab.version;
    let path = temp_path("bad.json");
    std::fs::write(&path, "{\n  \"plant\": {\n    \"m\": \"heavy\"\n  }\n}\n").expect("temp file");
    h.state_mut()
        .file_action_at(FileAction::Import(Side::A), &path);
    h.run();
    let _ = std::fs::remove_file(&path);
    let (text, is_error) = h.state().notice.clone().expect("a notice");
    assert!(is_error);
    assert!(
        text.contains("plant.m") && text.contains("line 3"),
        "{text}"
    );
    assert_eq!(h.state().lab.scenario(Side::A), &before);
    assert_eq!(h.state().lab.version, version);
    assert!(h.query_by_label_contains("Import failed").is_some());
}

#[test]
fn export_then_import_round_trips_and_csv_has_the_header() {
    let mut h = harness();
    let mut sc = h.state().lab.scenario(Side::B).clone();
    sc.controller.gains.boundary_layer = 0.3;
    h.state_mut().lab.set(Side::B, sc).expect("valid");
    let json = temp_path("b.json");
    h.state_mut()
        .file_action_at(FileAction::ExportScenario(Side::B), &json);
    // Import B's file into A: A now has B's controller.
    h.state_mut()
        .file_action_at(FileAction::Import(Side::A), &json);
    h.run();
    let lab = &h.state().lab;
    assert_eq!(lab.scenario(Side::A), lab.scenario(Side::B));
    assert_eq!(
        lab.result(Side::A).expect("run").metrics,
        lab.result(Side::B).expect("run").metrics
    );
    let csv = temp_path("b.csv");
    h.state_mut()
        .file_action_at(FileAction::ExportCsv(Side::B), &csv);
    let text = std::fs::read_to_string(&csv).expect("csv written");
    let _ = (std::fs::remove_file(&json), std::fs::remove_file(&csv));
    assert_eq!(text.lines().next(), Some(sosmc::csv::header().as_str()));
    assert_eq!(
        text.lines().count() - 1,
        h.state().lab.result(Side::B).expect("run").samples.len()
    );
}

#[test]
fn play_advances_and_the_timeline_scrubs() {
    let mut h = harness();
    assert_eq!(h.state().playback.t, 0.0);
    h.get_by_label("play").click();
    h.run_steps(10);
    assert!(h.state().playback.playing);
    let t = h.state().playback.t;
    assert!(t > 0.0, "{t}");
    h.get_by_label("pause").click();
    h.run_steps(2);
    assert!(!h.state().playback.playing);
    h.get_by_label("timeline").set_value_accesskit(25.0);
    h.run();
    assert!((h.state().playback.t - 25.0).abs() < 1e-9);
}

#[test]
fn playback_at_x1_follows_the_wall_clock() {
    // Frames 100 ms apart (a slow renderer): ×1 playback must still move the
    // cursor by the wall time, not by egui's clamped dt.
    let mut h = harness();
    h.get_by_label("play").click();
    h.run_steps(2);
    let start = std::time::Instant::now();
    let t0 = h.state().playback.t;
    for _ in 0..8 {
        std::thread::sleep(std::time::Duration::from_millis(100));
        h.step();
    }
    let wall = start.elapsed().as_secs_f64();
    let moved = h.state().playback.t - t0;
    assert!(
        (moved - wall).abs() < 0.2 * wall,
        "cursor moved {moved:.3} s in {wall:.3} s of wall time"
    );
    assert!(
        h.state().frame_interval_ms > 90.0,
        "{}",
        h.state().frame_interval_ms
    );
}
