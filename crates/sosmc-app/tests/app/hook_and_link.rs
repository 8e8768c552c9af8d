//! The browser hook's answers (`state()`, `set()`) and opening a link, driven
//! natively: the wasm build calls these same methods of the app.

use base64::Engine;
use base64::engine::general_purpose::URL_SAFE_NO_PAD;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use serde_json::{Value, json};
use sosmc::{Preset, Scenario};
use sosmc_app::{Side, SosmcApp};

fn harness() -> Harness<'static, SosmcApp> {
    crate::support::harness(800.0)
}

fn link(v: &Value) -> String {
    format!("#s={}", URL_SAFE_NO_PAD.encode(v.to_string()))
}

#[test]
fn state_has_the_fields_the_browser_test_reads() {
    let h = harness();
    let s = h.state().hook_state((10.0, 20.0));
    assert_eq!(s["ready"], json!(true));
    assert!(s["frames"].as_u64().unwrap_or(0) > 0);
    assert_eq!(s["presets"], json!({"a": "reference", "b": "s33"}));
    assert_eq!(s["diverged"], json!({"a": false, "b": false}));
    for side in ["a", "b"] {
        assert!(s["metrics"][side]["rmse"]["x"].is_f64(), "{side}");
        assert!(s["params"][side]["controller"].is_object(), "{side}");
        assert!(s["sim_ms_".to_string() + side].is_f64());
    }
    assert!(s["hash"].as_str().is_some_and(|h| h.starts_with("s=")));
    assert!(s["unread_link"].is_null());
    // Widget rectangles are moved by the canvas offset.
    let phi = h.state().widgets.0["phi"];
    assert_eq!(s["widgets"]["phi"]["x"], json!(f64::from(phi.min.x) + 10.0));
    assert_eq!(s["widgets"]["phi"]["y"], json!(f64::from(phi.min.y) + 20.0));
    assert_eq!(s["widgets"]["phi"]["w"], json!(f64::from(phi.width())));
}

#[test]
fn set_applies_at_once_and_refuses_with_a_reason() {
    let mut h = harness();
    let reply = h.state_mut().hook_set(r#"{"b": {"preset": "eq19"}}"#);
    assert_eq!(reply, json!({"ok": true, "rerun": ["b"]}));
    assert_eq!(h.state().lab.preset(Side::B), Some(Preset::Eq19));
    let before = h.state().hook_state((0.0, 0.0));
    let reply = h.state_mut().hook_set(r#"{"b": {"dt": -1}}"#);
    assert_eq!(reply["ok"], json!(false));
    assert!(
        reply["error"].as_str().is_some_and(|e| e.contains("dt")),
        "{reply}"
    );
    let after = h.state().hook_state((0.0, 0.0));
    assert_eq!(before["params"], after["params"]);
    assert_eq!(before["version"], after["version"]);
}

#[test]
fn the_hash_in_state_reopens_the_same_experiment() {
    let mut h = harness();
    h.state_mut()
        .hook_set(r#"{"b": {"controller": {"gains": {"boundary_layer": 0.07}}}, "both": {"noise": {"sigma_angle": 0.001}}}"#);
    let s = h.state().hook_state((0.0, 0.0));
    let hash = s["hash"].as_str().unwrap_or_default().to_string();
    let mut h2 = harness();
    h2.state_mut().restore_from_hash(&format!("#{hash}"));
    h2.run();
    let s2 = h2.state().hook_state((0.0, 0.0));
    assert_eq!(s["params"], s2["params"]);
    assert_eq!(s["metrics"], s2["metrics"]);
    assert!(h2.state().unread_link.is_none());
}

#[test]
fn a_link_with_one_bad_setting_opens_the_rest_and_names_it() {
    let mut h = harness();
    h.state_mut().restore_from_hash(&link(&json!({
        "a": {"noise": {"sigma_angle": 0.003}, "plant": {"m": "heavy"}},
        "b": {"controller": {"gains": {"boundary_layer": 0.25}}},
    })));
    h.run();
    let app = h.state();
    assert_eq!(app.lab.scenario(Side::A).noise.sigma_angle, 0.003);
    assert_eq!(app.lab.scenario(Side::B).noise.sigma_angle, 0.003, "shared");
    assert_eq!(
        app.lab.scenario(Side::A).plant.m,
        Scenario::default().plant.m
    );
    assert_eq!(
        app.lab.scenario(Side::B).controller.gains.boundary_layer,
        0.25
    );
    let u = app.unread_link.clone().expect("a banner");
    assert!(u.partly_read);
    assert_eq!(u.problems.len(), 1, "{:?}", u.problems);
    assert_eq!(
        u.problems,
        ["a.plant.m: invalid type: string \"heavy\", expected f64"]
    );
    assert!(
        h.query_by_label_contains("could not be read in full")
            .is_some()
    );
    assert!(h.query_by_label_contains("a.plant.m").is_some());
    let s = h.state().hook_state((0.0, 0.0));
    assert_eq!(s["unread_link"]["partly_read"], json!(true));
    // Dismissed, it goes.
    h.get_by_label("dismiss").click();
    h.run();
    assert!(h.state().unread_link.is_none());
    assert!(h.query_by_label_contains("could not be read").is_none());
}

#[test]
fn a_broken_side_b_keeps_side_a() {
    let mut h = harness();
    h.state_mut().restore_from_hash(&link(&json!({
        "a": {"controller": {"gains": {"cz": 2.5}}},
        "b": [1, 2, 3],
    })));
    h.run();
    let app = h.state();
    assert_eq!(app.lab.scenario(Side::A).controller.gains.cz, 2.5);
    assert_eq!(app.lab.scenario(Side::B), &Scenario::default());
    let u = app.unread_link.clone().expect("a banner");
    assert!(
        u.problems[0].starts_with("b: expected an object"),
        "{:?}",
        u.problems
    );
}

#[test]
fn an_unreadable_link_keeps_the_defaults_and_says_so() {
    let mut h = harness();
    let before = h.state().lab.scenario(Side::B).clone();
    h.state_mut().restore_from_hash("#s=%%%not-base64");
    h.run();
    assert_eq!(h.state().lab.scenario(Side::B), &before);
    let u = h.state().unread_link.clone().expect("a banner");
    assert!(!u.partly_read);
    assert!(u.problems[0].contains("not base64"), "{:?}", u.problems);
    assert!(
        h.query_by_label_contains("could not be read; showing the paper's comparison")
            .is_some()
    );
}

#[test]
fn an_empty_hash_is_no_link() {
    let mut h = harness();
    for hash in ["", "#"] {
        h.state_mut().restore_from_hash(hash);
        assert!(h.state().unread_link.is_none(), "{hash:?}");
    }
}
