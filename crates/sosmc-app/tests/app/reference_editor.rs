//! The reference editor driven headlessly, by accessible label: the waypoint
//! table, the switch to a circle, and CSV import through the editor's mailbox
//! (the path the native dialog and the browser upload take).
#![cfg(not(target_arch = "wasm32"))]

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use sosmc::path::Path;
use sosmc_app::ui::panels::reference::offer_csv;
use sosmc_app::{Side, SosmcApp};

fn harness() -> Harness<'static, SosmcApp> {
    crate::support::harness(800.0)
}

fn click(h: &mut Harness<'_, SosmcApp>, label: &str) {
    h.get_by_label(label).scroll_to_me();
    h.run();
    h.get_by_label(label).click();
    h.run();
}

#[test]
fn adding_a_waypoint_reruns_and_the_reference_flies_it() {
    let mut h = harness();
    let version = h.state().lab.version;
    click(&mut h, "+ waypoint");
    let lab = &h.state().lab;
    assert!(lab.version > version, "re-run");
    for side in Side::BOTH {
        let wps = &lab.scenario(side).reference.waypoints;
        assert_eq!(wps.len(), 6, "{side:?}");
        assert_eq!(wps[5].t, 45.0);
    }
    // The new row's z, typed through its cell, is the setpoint after t = 45 s.
    let version = h.state().lab.version;
    h.get_by_label("waypoint 6 z").set_value_accesskit(0.9);
    h.run();
    let lab = &h.state().lab;
    assert!(lab.version > version, "re-run");
    let r = lab.result(Side::A).expect("a run");
    let after: Vec<_> = r.samples.iter().filter(|s| s.t >= 45.0).collect();
    assert!(!after.is_empty());
    assert!(after.iter().all(|s| s.r[2] == 0.9), "z setpoint after 45 s");
    assert!(
        r.samples
            .iter()
            .filter(|s| s.t < 45.0)
            .all(|s| s.r[2] == 0.5)
    );
}

#[test]
fn a_time_edit_that_breaks_the_order_is_refused_and_changes_nothing() {
    let mut h = harness();
    let before = h.state().lab.scenario(Side::A).clone();
    let version = h.state().lab.version;
    // Waypoint 2 at t = 25 would come after waypoint 3's 20.
    h.get_by_label("waypoint 2 t").set_value_accesskit(25.0);
    h.run();
    assert_eq!(h.state().lab.scenario(Side::A), &before);
    assert_eq!(h.state().lab.version, version);
    assert!(
        h.query_by_label_contains("refused t of waypoint 2")
            .is_some(),
        "a hint says why"
    );
    assert!(h.query_by_label_contains("before waypoint 3").is_some());
    // A time between its neighbours is taken.
    h.get_by_label("waypoint 2 t").set_value_accesskit(15.0);
    h.run();
    assert_eq!(
        h.state().lab.scenario(Side::B).reference.waypoints[1].t,
        15.0
    );
    assert!(
        h.query_by_label_contains("refused t of waypoint 2")
            .is_none()
    );
}

#[test]
fn switching_to_a_circle_reruns_and_the_reference_moves_on_it() {
    let mut h = harness();
    let version = h.state().lab.version;
    click(&mut h, "circle");
    let lab = &h.state().lab;
    assert!(lab.version > version, "re-run");
    let Some(Path::Circle(o)) = lab.scenario(Side::A).reference.path else {
        panic!("a circle: {:?}", lab.scenario(Side::A).reference.path);
    };
    assert_eq!(lab.scenario(Side::B).reference.path, Some(Path::Circle(o)));
    for side in Side::BOTH {
        let r = lab.result(side).expect("a run");
        assert!(r.samples.len() > 100);
        let mut angles = Vec::new();
        for s in r.samples.iter().step_by(37) {
            let (dx, dy) = (s.r[0] - o.center[0], s.r[1] - o.center[1]);
            let radius = dx.hypot(dy);
            assert!((radius - o.radius).abs() < 1e-9, "t {}: {radius}", s.t);
            assert_eq!(s.r[2], o.center[2]);
            angles.push(dy.atan2(dx));
        }
        // It moves around the circle, not just sits on it.
        let spread = angles.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
            - angles.iter().cloned().fold(f64::INFINITY, f64::min);
        assert!(spread > 3.0, "{spread}");
    }
    // A radius typed ≤ 0 is refused at the field.
    let version = h.state().lab.version;
    h.get_by_label("orbit radius value").focus();
    h.run();
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    h.get_by_label("orbit radius value").type_text("0");
    h.run();
    h.key_press(egui::Key::Enter);
    h.run();
    assert_eq!(h.state().lab.version, version);
    assert!(h.query_by_label_contains("refused radius").is_some());
    // Back to waypoints flies the waypoints again.
    click(&mut h, "waypoints");
    assert_eq!(h.state().lab.scenario(Side::A).reference.path, None);
}

#[test]
fn a_bad_csv_is_refused_naming_its_line_and_changes_nothing() {
    let mut h = harness();
    click(&mut h, "CSV");
    let before = h.state().lab.scenario(Side::A).clone();
    let version = h.state().lab.version;
    let bad = "t,x,y,z,psi\n0,0.5,0.5,0.5,0\n1,0.5,oops,0.5,0\n";
    offer_csv(&h.ctx, bad.into());
    h.run();
    assert_eq!(h.state().lab.scenario(Side::A), &before);
    assert_eq!(h.state().lab.version, version);
    assert!(
        h.query_by_label_contains("Refused, nothing changed: reference CSV line 3:")
            .is_some(),
        "the core's message, naming the line"
    );
}

#[test]
fn a_good_csv_flies() {
    let mut h = harness();
    click(&mut h, "CSV");
    let mut csv = String::from("t,x,y,z,psi\n");
    for k in 0..=50 {
        let t = f64::from(k);
        csv += &format!("{t},{},0.4,{},0\n", 0.4 + 0.004 * t, 0.5 + 0.002 * t);
    }
    let version = h.state().lab.version;
    offer_csv(&h.ctx, csv);
    h.run();
    let lab = &h.state().lab;
    assert!(lab.version > version, "re-run");
    let Some(Path::Samples(s)) = &lab.scenario(Side::A).reference.path else {
        panic!("samples");
    };
    assert_eq!(s.len(), 51);
    assert!(
        h.query_by_label_contains("51 samples, t 0 … 50 s")
            .is_some()
    );
    for side in Side::BOTH {
        let r = lab.result(side).expect("a run");
        assert!(!r.outcome.is_diverged(), "{side:?}");
        // The recorded reference is the file's line at a sample time.
        let s = r
            .samples
            .iter()
            .find(|s| (s.t - 20.0).abs() < 1e-9)
            .expect("a sample at 20 s");
        assert!((s.r[0] - 0.48).abs() < 1e-6 && (s.r[2] - 0.54).abs() < 1e-6);
        // And the quadrotor follows it.
        let last = r.samples.last().expect("samples");
        let x = last.x[sosmc::state::idx::X];
        assert!((x - last.r[0]).abs() < 0.05, "x {x}");
    }
}
