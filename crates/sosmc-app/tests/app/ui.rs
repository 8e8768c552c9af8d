//! The lab's UI driven headlessly through egui_kittest, by accessible label,
//! as a user would: sliders, typed values, the preset picker, the banner.

use crate::support::type_into;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use sosmc::Preset;
use sosmc_app::{Side, SosmcApp};

fn harness() -> Harness<'static, SosmcApp> {
    crate::support::harness(800.0)
}

fn rmse_x(h: &Harness<'_, SosmcApp>, side: Side) -> f64 {
    h.state().lab.result(side).expect("a run").metrics.rmse.x
}

#[test]
fn starts_on_the_papers_comparison() {
    let h = harness();
    let lab = &h.state().lab;
    assert_eq!(lab.preset(Side::A), Some(Preset::Reference));
    assert_eq!(lab.preset(Side::B), Some(Preset::S33));
    assert!(lab.result(Side::A).is_some() && lab.result(Side::B).is_some());
    // The status line shows the app's own timer.
    assert!(h.query_by_label_contains("sim ").is_some());
}

#[test]
fn the_browser_hooks_widgets_are_on_screen() {
    let h = harness();
    let screen = egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(1280.0, 800.0));
    let w = &h.state().widgets.0;
    for name in [
        "phi",
        "preset_a",
        "preset_b",
        "pole_xtheta_1",
        "pole_xtheta_2",
        "pole_xtheta_3",
        "play",
        "timeline",
        "canvas3d",
        "plots",
        "metrics",
    ] {
        let r = w
            .get(name)
            .unwrap_or_else(|| panic!("widget {name} not recorded"));
        assert!(r.is_positive() && screen.contains_rect(*r), "{name}: {r:?}");
    }
    // The Φ rectangle really is the Φ slider.
    let phi = h.get_by_label("Φ boundary layer").rect();
    assert!(w["phi"].contains(phi.center()), "{phi:?} vs {:?}", w["phi"]);
}

#[test]
fn moving_a_pole_slider_changes_bs_metrics_only() {
    let mut h = harness();
    let (a0, b0) = (rmse_x(&h, Side::A), rmse_x(&h, Side::B));
    let version = h.state().lab.version;
    h.get_by_label("x–θ pole 1").set_value_accesskit(-3.5);
    h.run();
    assert!(h.state().lab.version > version, "B was re-run");
    assert_ne!(rmse_x(&h, Side::B), b0);
    assert_eq!(rmse_x(&h, Side::A), a0, "A is untouched");
    // B is no longer a preset: its poles were edited.
    assert_eq!(h.state().lab.preset(Side::B), None);
}

#[test]
fn switching_a_preset_reruns() {
    let mut h = harness();
    let b0 = rmse_x(&h, Side::B);
    let version = h.state().lab.version;
    h.get_by_label("preset B").click();
    h.run();
    h.get_by_label("eq19").click();
    h.run();
    let lab = &h.state().lab;
    assert_eq!(lab.preset(Side::B), Some(Preset::Eq19));
    assert!(lab.version > version);
    assert_ne!(rmse_x(&h, Side::B), b0);
}

#[test]
fn invalid_typed_values_are_refused_at_the_field() {
    let mut h = harness();
    let phi = |h: &Harness<'_, SosmcApp>| {
        h.state()
            .lab
            .scenario(Side::B)
            .controller
            .gains
            .boundary_layer
    };
    let before = phi(&h);
    let version = h.state().lab.version;
    for (text, hint) in [
        ("abc", "not a number"),
        ("NaN", "not a finite number"),
        ("500", "must be in"),
    ] {
        type_into(&mut h, "Φ boundary layer value", text);
        assert_eq!(phi(&h), before, "{text} was refused");
        assert_eq!(h.state().lab.version, version, "nothing re-ran for {text}");
        assert!(h.query_by_label_contains(hint).is_some(), "hint for {text}");
    }
    // A valid value is taken, and the hint goes away.
    type_into(&mut h, "Φ boundary layer value", "0.2");
    assert_eq!(phi(&h), 0.2);
    assert!(h.state().lab.version > version);
    assert!(h.query_by_label_contains("must be in").is_none());
}

#[test]
fn an_unstable_pole_shows_the_divergence_banner_and_the_ui_keeps_working() {
    let mut h = harness();
    assert!(h.query_by_label_contains("DIVERGED").is_none());
    // Three real poles, the first in the right half-plane.
    h.get_by_label("3 real").click();
    h.run();
    type_into(&mut h, "x–θ pole 1 value", "0.5");
    let lab = &h.state().lab;
    let b = lab.result(Side::B).expect("a run");
    assert!(b.outcome.is_diverged(), "{:?}", b.outcome);
    assert!(!b.design_stable());
    assert!(h.query_by_label_contains("DIVERGED").is_some());
    assert!(h.query_by_label_contains("not Hurwitz").is_some());
    assert!(
        !h.state()
            .lab
            .result(Side::A)
            .expect("a run")
            .outcome
            .is_diverged()
    );
    // Back to a preset: the banner goes.
    h.get_by_label("preset B").click();
    h.run();
    h.get_by_label("s33").click();
    h.run();
    assert!(h.query_by_label_contains("DIVERGED").is_none());
}

#[test]
fn a_model_mass_error_applies_to_both_controllers() {
    let mut h = harness();
    let (a0, b0) = (rmse_x(&h, Side::A), rmse_x(&h, Side::B));
    type_into(&mut h, "mass error value", "-0.9");
    assert_ne!(rmse_x(&h, Side::A), a0);
    assert_ne!(rmse_x(&h, Side::B), b0);
    let lab = &h.state().lab;
    assert!((lab.scenario(Side::A).controller.model.m - 0.11).abs() < 1e-9);
    assert_eq!(
        lab.scenario(Side::A).controller.model,
        lab.scenario(Side::B).controller.model
    );
}

#[test]
fn the_pole_panel_shows_each_designs_speed_and_shape() {
    let mut h = harness();
    // B starts on s33: λ³ + 5λ² + 12λ + 5, so ω0 = 5^(1/3) = 1.70998 and the
    // shape is (5/ω0, 12/ω0²) = (2.92401, 4.10394), at three decimals.
    let w = 5f64.cbrt();
    assert!((w - 1.70998).abs() < 1e-5 && (5.0 / w - 2.92401).abs() < 1e-5);
    let s33 = "ω0 1.71 rad/s · shape μ³ + 2.924 μ² + 4.104 μ + 1 (s33)";
    assert!(h.query_by_label(s33).is_some(), "{s33}");
    // The reference's shape is the binomial one, at ω0 = 2.
    h.state_mut().lab.set_preset(Side::B, Preset::Reference);
    h.run();
    let reference = "ω0 2 rad/s · shape μ³ + 3 μ² + 3 μ + 1 (binomial = reference)";
    assert!(h.query_by_label(reference).is_some(), "{reference}");
    assert!(h.query_by_label(s33).is_none());
}
