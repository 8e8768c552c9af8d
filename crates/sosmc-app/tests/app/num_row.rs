//! The numeric row widget on its own: `changed()` says exactly whether the
//! value changed, typed values are checked, and the hint names the refusal.

use egui::{Key, Modifiers};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use sosmc_app::ui::panels::field::NumRow;

/// The edited value, and `changed()` of every frame since the last clear.
type State = (f64, Vec<bool>);

fn harness(start: f64) -> Harness<'static, State> {
    let mut h = Harness::new_ui_state(
        |ui, (v, log): &mut State| {
            let r = ui.add(
                NumRow::new("gain k", v)
                    .label("k")
                    .range(0.0..=2.0)
                    .accept(0.0..=5.0)
                    .digits(2),
            );
            log.push(r.changed());
        },
        (start, Vec::new()),
    );
    h.run();
    h
}

fn type_into(h: &mut Harness<'_, State>, text: &str) {
    h.state_mut().1.clear();
    h.get_by_label("gain k value").focus();
    h.run();
    h.key_press_modifiers(Modifiers::COMMAND, Key::A);
    h.get_by_label("gain k value").type_text(text);
    h.run();
    h.key_press(Key::Enter);
    h.run();
}

#[test]
fn no_input_no_change() {
    let mut h = harness(1.0);
    h.run_steps(3);
    assert_eq!(h.state().0, 1.0);
    assert!(h.state().1.iter().all(|c| !c), "{:?}", h.state().1);
}

#[test]
fn the_slider_changes_the_value_and_says_so() {
    let mut h = harness(1.0);
    h.state_mut().1.clear();
    h.get_by_label("gain k").set_value_accesskit(1.5);
    h.run();
    assert_eq!(h.state().0, 1.5);
    assert_eq!(h.state().1.iter().filter(|c| **c).count(), 1);
}

#[test]
fn a_typed_value_beyond_the_slider_is_taken_within_the_accepted_range() {
    let mut h = harness(1.0);
    type_into(&mut h, "4.25");
    assert_eq!(h.state().0, 4.25);
    assert_eq!(h.state().1.iter().filter(|c| **c).count(), 1);
    assert!(h.query_by_label_contains("refused").is_none());
}

#[test]
fn a_refused_typed_value_keeps_the_old_one_reports_no_change_and_says_why() {
    let mut h = harness(1.0);
    for (text, hint) in [
        ("9", "must be in [0, 5]"),
        ("abc", "not a number"),
        ("inf", "not a finite number"),
    ] {
        type_into(&mut h, text);
        assert_eq!(h.state().0, 1.0, "{text}");
        assert!(h.state().1.iter().all(|c| !c), "{text}: {:?}", h.state().1);
        assert!(
            h.query_by_label_contains(hint).is_some(),
            "{text}: hint {hint}"
        );
        assert!(h.query_by_label_contains("refused k: ").is_some(), "{text}");
        assert!(h.query_by_label_contains("(kept 1)").is_some(), "{text}");
    }
    // Moving the slider clears the hint.
    h.get_by_label("gain k").set_value_accesskit(0.5);
    h.run();
    assert!(h.query_by_label_contains("refused").is_none());
}

#[test]
fn typing_the_same_value_is_not_a_change() {
    let mut h = harness(1.0);
    type_into(&mut h, "1.00");
    assert_eq!(h.state().0, 1.0);
    assert!(h.state().1.iter().all(|c| !c));
}
