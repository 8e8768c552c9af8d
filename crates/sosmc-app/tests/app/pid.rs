//! The PID baseline in the lab, driven headlessly through egui_kittest as a
//! user would: the controller-kind switch, the PID's gain rows and their
//! refusals, control per RK4 stage, the s-plane's realised poles of a PID and
//! away from an equilibrium, and the same change through the browser hook's
//! path and a link.

use crate::support::type_into;
use base64::Engine;
use base64::engine::general_purpose::URL_SAFE_NO_PAD;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable};
use serde_json::json;
use sosmc::{ControlUpdate, ControllerKind, Preset};
use sosmc_app::{Side, SosmcApp};

fn harness() -> Harness<'static, SosmcApp> {
    crate::support::harness(800.0)
}

/// How many accessible nodes have a label containing `text`.
fn count(h: &Harness<'_, SosmcApp>, text: &str) -> usize {
    h.query_all_by_label_contains(text).count()
}

/// Picks `item` of the combo box `picker` through accesskit (the box may be
/// scrolled out of view). An accesskit click on an item does not close the
/// popup, so it is opened only when the item is not already shown.
fn choose(h: &mut Harness<'_, SosmcApp>, picker: &str, item: &str) {
    if h.query_by_label(item).is_none() {
        h.get_by_label(picker).click_accesskit();
        h.run();
    }
    h.get_by_label(item).click_accesskit();
    h.run();
}

fn switch_b_to_pid(h: &mut Harness<'_, SosmcApp>) {
    h.get_by_label("controller B: PID").click();
    h.run();
    assert_eq!(h.state().lab.kind(Side::B), ControllerKind::Pid);
}

#[test]
fn switching_b_to_pid_reruns_only_b_and_b_flies_the_pid() {
    let mut h = harness();
    let a_before = h
        .state()
        .lab
        .result(Side::A)
        .expect("a run")
        .metrics
        .clone();
    let version = h.state().lab.version;
    switch_b_to_pid(&mut h);
    let lab = &h.state().lab;
    assert_eq!(lab.kind(Side::A), ControllerKind::Sosmc);
    assert_eq!(lab.version, version + 1, "one run: B's");
    assert_eq!(lab.result(Side::A).expect("a run").metrics, a_before);
    let b = lab.result(Side::B).expect("a run");
    assert!(!b.outcome.is_diverged(), "{:?}", b.outcome);
    // A PID has no sliding surfaces, and its run is the core's run of B's scenario.
    assert!(b.samples.iter().all(|s| s.s == [0.0; 4]));
    let direct = sosmc::run(lab.scenario(Side::B)).expect("a valid scenario");
    assert_eq!(b.metrics, direct.metrics);
    assert_ne!(b.metrics.rmse.x, a_before.rmse.x);

    // B's SOSMC editors are gone, its PID's gains are there, its preset is greyed.
    for sosmc_only in ["x–θ pole 1", "Φ boundary layer", "cz", "ε1"] {
        assert!(h.query_by_label(sosmc_only).is_none(), "{sosmc_only}");
    }
    for (field, _) in sosmc::PidGains::default().named() {
        assert!(
            h.query_by_label(&format!("PID {field}")).is_some(),
            "{field}"
        );
    }
    assert!(h.query_by_label_contains("PID gains (B)").is_some());
    assert!(
        h.query_by_label_contains("B flies the PID: its SOSMC poles and gains are kept")
            .is_some()
    );
    assert!(h.get_by_label("preset B").accesskit_node().is_disabled());
    assert!(!h.get_by_label("preset A").accesskit_node().is_disabled());
    // The metrics table and the s-plane say which law B is; the s-plane
    // gives B's realised poles, and its title says that is all there is.
    assert!(h.query_by_label("B PID").is_some());
    assert!(h.query_by_label("A SOSMC").is_some());
    assert_eq!(count(&h, "B (PID) realised (×): slowest"), 1);
    assert!(
        h.query_by_label_contains("B flies the PID: realised poles only")
            .is_some()
    );

    // Back to the SOSMC: its poles were kept, and only B re-runs.
    let version = h.state().lab.version;
    h.get_by_label("controller B: SOSMC").click();
    h.run();
    let lab = &h.state().lab;
    assert_eq!(lab.kind(Side::B), ControllerKind::Sosmc);
    assert_eq!(lab.preset(Side::B), Some(Preset::S33));
    assert_eq!(lab.version, version + 1);
    assert!(h.query_by_label("x–θ pole 1").is_some());
    assert!(h.query_by_label("PID kp_xy").is_none());
}

#[test]
fn a_pid_gain_typed_out_of_range_is_refused_and_changes_nothing() {
    let mut h = harness();
    switch_b_to_pid(&mut h);
    let before = h.state().lab.scenario(Side::B).clone();
    let version = h.state().lab.version;
    for (field, text, hint) in [
        ("PID max_tilt value", "1.4", "must be in [0.001, 1.399]"),
        ("PID max_tilt value", "0", "must be in [0.001, 1.399]"),
        ("PID kp_xy value", "-1", "must be in [0, 10000]"),
        ("PID kd_att value", "inf", "not a finite number"),
    ] {
        type_into(&mut h, field, text);
        assert_eq!(h.state().lab.scenario(Side::B), &before, "{field} {text}");
        assert_eq!(h.state().lab.version, version, "nothing re-ran for {text}");
        assert!(
            h.query_by_label_contains(hint).is_some(),
            "{field} {text}: hint {hint}"
        );
    }
    // A gain in range is taken: B re-runs, A does not.
    let a_before = h
        .state()
        .lab
        .result(Side::A)
        .expect("a run")
        .metrics
        .clone();
    type_into(&mut h, "PID kp_xy value", "2.5");
    let lab = &h.state().lab;
    assert_eq!(lab.scenario(Side::B).controller.pid.kp_xy, 2.5);
    assert_eq!(lab.scenario(Side::A).controller.pid.kp_xy, 1.5, "A's own");
    assert_eq!(lab.version, version + 1);
    assert_eq!(lab.result(Side::A).expect("a run").metrics, a_before);
}

#[test]
fn a_model_mass_error_says_the_realised_poles_are_not_at_an_equilibrium() {
    let mut h = harness();
    switch_b_to_pid(&mut h);
    assert_eq!(count(&h, "not an equilibrium"), 0);
    assert_eq!(count(&h, "realised (×): slowest"), 2);
    type_into(&mut h, "mass error value", "0.1");
    for side in Side::BOTH {
        let rp = h.state().lab.run(side).and_then(|r| r.realised.clone());
        let rp = rp.expect("realised poles");
        assert!(!rp.at_equilibrium && rp.residual > 1e-3, "{side:?}: {rp:?}");
    }
    // Both lines say so instead of giving the poles' numbers.
    assert_eq!(count(&h, "the poles do not describe the loop"), 2);
    assert!(
        h.query_by_label_contains("A realised (×): not an equilibrium: residual")
            .is_some()
    );
    assert!(
        h.query_by_label_contains("B (PID) realised (×): not an equilibrium: residual")
            .is_some()
    );
    assert_eq!(count(&h, "realised (×): slowest"), 0);
    // Without the error the numbers are back.
    type_into(&mut h, "mass error value", "0");
    assert_eq!(count(&h, "not an equilibrium"), 0);
    assert_eq!(count(&h, "realised (×): slowest"), 2);
}

#[test]
fn control_per_rk4_stage_is_shared_and_refused_with_rk45() {
    // These controls sit at the foot of the scrolled panel: clicked through
    // accesskit, which reaches a widget scrolled out of view.
    let mut h = harness();
    let version = h.state().lab.version;
    h.get_by_label("control per RK4 stage").click_accesskit();
    h.run();
    for side in Side::BOTH {
        assert_eq!(
            h.state().lab.scenario(side).control_update,
            ControlUpdate::Stage,
            "{side:?}"
        );
    }
    assert_eq!(h.state().lab.version, version + 2, "both sides re-ran");
    h.get_by_label("control per RK4 stage").click_accesskit();
    h.run();
    assert_eq!(
        h.state().lab.scenario(Side::A).control_update,
        ControlUpdate::Held
    );

    // RK45, then per-stage control: the core refuses it and its message shows.
    choose(&mut h, "integrator", "RK45 (adaptive)");
    assert_eq!(
        h.state().lab.scenario(Side::B).integrator,
        sosmc::integrate::Method::Rk45
    );
    let before = h.state().lab.scenario(Side::B).clone();
    let version = h.state().lab.version;
    h.get_by_label("control per RK4 stage").click_accesskit();
    h.run();
    assert_eq!(h.state().lab.scenario(Side::B), &before);
    assert_eq!(h.state().lab.version, version);
    let mut core = before.clone();
    core.control_update = ControlUpdate::Stage;
    let message = core
        .validate()
        .expect_err("the core refuses it")
        .to_string();
    assert!(message.starts_with("control_update: "), "{message}");
    assert!(
        h.query_by_label(&format!("refused: {message}")).is_some(),
        "{message}"
    );
    // Back on RK4 the refusal goes and per-stage control is taken.
    choose(&mut h, "integrator", "RK4 (fixed dt)");
    assert!(
        h.query_by_label_contains("refused: control_update")
            .is_none()
    );
    h.get_by_label("control per RK4 stage").click_accesskit();
    h.run();
    assert_eq!(
        h.state().lab.scenario(Side::B).control_update,
        ControlUpdate::Stage
    );
}

#[test]
fn the_hook_change_to_pid_reruns_b_and_round_trips_through_the_link() {
    let mut h = harness();
    let a_before = h
        .state()
        .lab
        .result(Side::A)
        .expect("a run")
        .metrics
        .clone();
    let reply = h
        .state_mut()
        .hook_set(r#"{"b": {"controller": {"kind": "pid"}}}"#);
    assert_eq!(reply, json!({"ok": true, "rerun": ["b"]}));
    h.run();
    let s = h.state().hook_state((0.0, 0.0));
    assert_eq!(s["params"]["b"]["controller"]["kind"], json!("pid"));
    assert_eq!(s["params"]["a"]["controller"]["kind"], json!("sosmc"));
    assert_eq!(
        h.state().lab.result(Side::A).expect("a run").metrics,
        a_before
    );
    assert!(h.query_by_label("PID kp_xy").is_some(), "the panel follows");
    // A PID gain through the same path, then the link.
    let reply = h
        .state_mut()
        .hook_set(r#"{"b": {"controller": {"pid": {"max_tilt": 0.25}}}}"#);
    assert_eq!(reply["ok"], json!(true), "{reply}");
    let refused = h
        .state_mut()
        .hook_set(r#"{"b": {"controller": {"pid": {"max_tilt": 2}}}}"#);
    assert_eq!(refused["ok"], json!(false));
    assert!(
        refused["error"]
            .as_str()
            .is_some_and(|e| e.contains("controller.pid.max_tilt")),
        "{refused}"
    );
    let s = h.state().hook_state((0.0, 0.0));
    let hash = s["hash"].as_str().unwrap_or_default().to_string();
    let mut h2 = harness();
    h2.state_mut().restore_from_hash(&format!("#{hash}"));
    h2.run();
    let s2 = h2.state().hook_state((0.0, 0.0));
    assert!(h2.state().unread_link.is_none());
    assert_eq!(s["params"], s2["params"]);
    assert_eq!(s["metrics"], s2["metrics"]);
    assert_eq!(h2.state().lab.kind(Side::B), ControllerKind::Pid);
    assert_eq!(
        h2.state().lab.scenario(Side::B).controller.pid.max_tilt,
        0.25
    );
    assert_eq!(h2.state().lab.kind(Side::A), ControllerKind::Sosmc);
    // A hand-written link of only that change opens the same experiment.
    let link = json!({"b": {"controller": {"kind": "pid"}}}).to_string();
    let mut h3 = harness();
    h3.state_mut()
        .restore_from_hash(&format!("#s={}", URL_SAFE_NO_PAD.encode(link)));
    h3.run();
    assert_eq!(h3.state().lab.kind(Side::B), ControllerKind::Pid);
    assert!(h3.state().unread_link.is_none());
}

#[test]
fn a_diverged_pid_side_claims_no_designed_polynomial() {
    let mut h = harness();
    // An unstable SOSMC design kept on B while B flies a PID whose attitude
    // derivative gain is far too high for dt = 1 ms: the PID diverges, and the
    // banner must not blame the (unused) poles.
    let reply = h.state_mut().hook_set(
        r#"{"b": {"controller": {"kind": "pid", "pid": {"kd_att": 5000},
            "placement": {"x_theta": {"real_poles": [0.5, -2, -2]}}}}}"#,
    );
    assert_eq!(reply["ok"], json!(true), "{reply}");
    h.run();
    let b = h.state().lab.result(Side::B).expect("a run");
    assert!(b.outcome.is_diverged(), "{:?}", b.outcome);
    assert!(
        h.query_by_label_contains("Controller B (PID) diverged")
            .is_some()
    );
    assert!(h.query_by_label_contains("designed polynomial").is_none());
    // The same design on a SOSMC side does say so.
    h.state_mut()
        .hook_set(r#"{"b": {"controller": {"kind": "sosmc"}}}"#);
    h.run();
    assert!(
        h.query_by_label_contains("designed polynomial is unstable")
            .is_some()
    );
}
