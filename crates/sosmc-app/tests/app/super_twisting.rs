//! The super-twisting law in the lab: the controller switch's third entry
//! flies it on B's surfaces (B's poles kept), re-running B only, and the
//! firmware's build stays the SOSMC's.

use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable};
use sosmc::ControllerKind;
use sosmc_app::{Side, SosmcApp};

fn harness() -> Harness<'static, SosmcApp> {
    crate::support::harness(800.0)
}

#[test]
fn the_switch_flies_b_with_super_twisting_on_its_surfaces() {
    let mut h = harness();
    let a_before = h
        .state()
        .lab
        .result(Side::A)
        .expect("a run")
        .metrics
        .clone();
    let poles = h.state().lab.scenario(Side::B).controller.placement;
    let version = h.state().lab.version;
    h.get_by_label("controller B: super-twisting").click();
    h.run();
    let lab = &h.state().lab;
    assert_eq!(lab.kind(Side::B), ControllerKind::SuperTwisting);
    assert_eq!(lab.kind(Side::A), ControllerKind::Sosmc);
    assert_eq!(lab.version, version + 1, "one run: B's");
    assert_eq!(lab.result(Side::A).expect("a run").metrics, a_before);
    assert_eq!(lab.scenario(Side::B).controller.placement, poles);
    let b = lab.result(Side::B).expect("a run");
    assert!(!b.outcome.is_diverged(), "{:?}", b.outcome);
    // Its own run, on surfaces that it drives (s is not identically 0).
    let direct = sosmc::run(lab.scenario(Side::B)).expect("a valid scenario");
    assert_eq!(b.metrics, direct.metrics);
    assert!(b.samples.iter().any(|s| s.s != [0.0; 4]));
    assert_ne!(b.metrics.chattering.u2, a_before.chattering.u2);
    // The presets still place its poles, and the row says what flies.
    assert!(!h.get_by_label("preset B").accesskit_node().is_disabled());
    assert!(
        h.query_by_label_contains("B flies super-twisting")
            .is_some()
    );
    // Its k1, k2 rows are there (for B only), beside the surfaces' editors.
    assert!(h.query_by_label("super-twisting k1[2]").is_some());
    assert!(h.query_by_label("super-twisting k2[3]").is_some());
    assert!(
        h.query_by_label_contains("super-twisting gains (B)")
            .is_some()
    );
    // And back: the SOSMC again, the same run as before the switch.
    h.get_by_label("controller B: SOSMC").click();
    h.run();
    assert_eq!(h.state().lab.kind(Side::B), ControllerKind::Sosmc);
    assert!(h.query_by_label("super-twisting k1[2]").is_none());
}

/// A super-twisting side's editor shows its own reaching law's k1, k2 and its
/// surfaces' cz, cψ, not the SOSMC's ε, n, Φ (which do nothing for it); an
/// edit of k1 re-runs that side with it, a refused value changes nothing.
#[test]
fn the_super_twisting_editor_shows_its_own_gains_and_edits_rerun() {
    use egui::{Key, Modifiers};
    let mut h = harness();
    h.get_by_label("controller B: super-twisting").click();
    h.run();
    assert_eq!(h.state().editing, Side::B, "the editor edits B");
    for gone in ["ε1 value", "n1 value", "Φ boundary layer value"] {
        assert!(h.query_by_label(gone).is_none(), "{gone} is shown");
    }
    assert!(h.query_by_label_contains("Surfaces (B)").is_some());
    assert!(h.query_by_label("cz value").is_some() && h.query_by_label("cψ value").is_some());
    let type_into = |h: &mut Harness<'_, SosmcApp>, field: &str, text: &str| {
        let name = format!("super-twisting {field} value");
        h.get_by_label(&name).focus();
        h.run();
        h.key_press_modifiers(Modifiers::COMMAND, Key::A);
        h.get_by_label(&name).type_text(text);
        h.run();
        h.key_press(Key::Enter);
        h.run();
    };
    let version = h.state().lab.version;
    type_into(&mut h, "k1[2]", "3.5");
    let lab = &h.state().lab;
    assert_eq!(lab.scenario(Side::B).controller.super_twisting.k1[2], 3.5);
    assert!(lab.version > version, "B re-ran");
    let direct = sosmc::run(lab.scenario(Side::B)).expect("a valid scenario");
    assert_eq!(lab.result(Side::B).expect("a run").metrics, direct.metrics);
    // Zero is outside the core's k > 0: refused, the gain stays.
    let version = h.state().lab.version;
    type_into(&mut h, "k2[0]", "0");
    let lab = &h.state().lab;
    assert!(lab.scenario(Side::B).controller.super_twisting.k2[0] > 0.0);
    assert_eq!(lab.version, version, "no run for a refused value");
    // Back to the SOSMC: its gains are there again.
    h.get_by_label("controller B: SOSMC").click();
    h.run();
    assert!(h.query_by_label("ε1 value").is_some());
    assert!(h.query_by_label_contains("Surfaces (B)").is_none());
}
