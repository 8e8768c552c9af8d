//! A change of several parts through the browser hook's `set()` is checked
//! whole before any of it is stored: refused in its last part (the report's
//! folder), it leaves the scenarios, the studies and the tab as they were;
//! without that part the same change applies every step.

use egui_kittest::Harness;
use serde_json::{Value, json};
use sosmc::Preset;
use sosmc_app::study::CentreTab;
use sosmc_app::{Side, SosmcApp};

fn harness() -> Harness<'static, SosmcApp> {
    crate::support::harness(800.0)
}

/// Everything a refused change must leave as it was.
fn snapshot(h: &Harness<'_, SosmcApp>) -> Value {
    let app = h.state();
    let s = app.hook_state((0.0, 0.0));
    json!({
        "params": s["params"],
        "version": s["version"],
        "tab": s["study"]["tab"],
        "study": {
            "running": s["study"]["running"],
            "total": s["study"]["total"],
            "spec": s["study"]["spec"],
            "settings": s["study"]["settings"],
            "viewing": s["study"]["viewing"],
        },
        "sweep": {
            "running": s["study"]["sweep"]["running"],
            "total": s["study"]["sweep"]["total"],
            "spec": s["study"]["sweep"]["spec"],
            "settings": s["study"]["sweep"]["settings"],
        },
        "optimise": {
            "running": s["study"]["optimise"]["running"],
            "evals": s["study"]["optimise"]["evals"],
            "settings": format!("{:?}", app.optimiser.settings),
        },
        "reproduce_running": s["study"]["reproduce"]["running"],
    })
}

#[test]
fn a_combined_change_refused_in_its_last_part_changes_nothing() {
    let mut h = harness();
    let reply = h
        .state_mut()
        .hook_set(&json!({"both": {"duration": 2}}).to_string());
    assert_eq!(reply["ok"], json!(true), "{reply}");
    h.run();
    let before = snapshot(&h);
    // A file is not a folder: the report refuses, after every other part
    // would have been applied.
    let file = std::env::temp_dir().join(format!(
        "sosmc-app-combined-change-{}.txt",
        std::process::id()
    ));
    std::fs::write(&file, "not a folder").expect("temp file");
    let study = json!({
        "draws": 2, "run": true, "frames": true, "tab": "robustness",
        "sweep": {"x": "real=-0.5:-2:2", "y": "re=-1:-2:2", "run": true, "frames": true},
        "optimise": {"max_evals": 20, "min_zeta": 0.6},
    });
    let mut refused = study.clone();
    refused["reproduce"] = json!({"dir": file, "force": true});
    let change = json!({"b": {"preset": "eq19"}, "study": refused});
    let reply = h.state_mut().hook_set(&change.to_string());
    let _ = std::fs::remove_file(&file);
    assert_eq!(reply["ok"], json!(false), "{reply}");
    assert!(
        reply["error"]
            .as_str()
            .is_some_and(|e| e.contains("not a folder")),
        "{reply}"
    );
    h.step();
    assert_eq!(snapshot(&h), before, "a refused change moved something");
    assert_eq!(h.state().lab.preset(Side::B), Some(Preset::S33));
    assert_eq!(h.state().centre_tab, CentreTab::View3d);
    assert!(h.state().study.ran.is_none() && h.state().sweep.ran.is_none());

    // The same change without the report's part applies every step.
    let reply = h
        .state_mut()
        .hook_set(&json!({"b": {"preset": "eq19"}, "study": study}).to_string());
    assert_eq!(reply["ok"], json!(true), "{reply}");
    assert_eq!(reply["rerun"], json!(["b"]));
    assert_eq!(reply["study"], json!({"started": 4, "cells": 4}));
    assert_eq!(h.state().lab.preset(Side::B), Some(Preset::Eq19));
    assert_eq!(h.state().centre_tab, CentreTab::Robustness);
    assert_ne!(snapshot(&h)["optimise"], before["optimise"]);
    h.state_mut()
        .hook_set(r#"{"study": {"cancel": true, "sweep": {"cancel": true}}}"#);
}

#[test]
fn a_busy_report_folder_asks_and_the_rest_of_the_change_waits() {
    let dir = std::env::temp_dir().join(format!("sosmc-app-combined-busy-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    std::fs::write(dir.join("keep.txt"), "mine").expect("file");
    let mut h = harness();
    let before = snapshot(&h);
    let change =
        json!({"b": {"preset": "eq19"}, "study": {"tab": "sweep", "reproduce": {"dir": dir}}});
    let reply = h.state_mut().hook_set(&change.to_string());
    assert_eq!(reply["ok"], json!(false), "{reply}");
    assert!(
        reply["error"]
            .as_str()
            .is_some_and(|e| e.contains("not empty")),
        "{reply}"
    );
    h.step();
    // The report's window asks about the folder; nothing else moved.
    assert_eq!(h.state().reproduce.confirm.as_deref(), Some(dir.as_path()));
    assert_eq!(snapshot(&h), before);
    assert_eq!(h.state().lab.preset(Side::B), Some(Preset::S33));
    assert_eq!(h.state().centre_tab, CentreTab::View3d);
    assert_eq!(
        std::fs::read_to_string(dir.join("keep.txt"))
            .ok()
            .as_deref(),
        Some("mine")
    );
    let _ = std::fs::remove_dir_all(&dir);
}
