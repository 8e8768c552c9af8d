//! Helpers the lab's test modules share.

use egui::{Key, Modifiers};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use sosmc_app::SosmcApp;

/// Replaces the text of the field `name` and presses Enter.
pub fn type_into(h: &mut Harness<'_, SosmcApp>, name: &str, text: &str) {
    h.get_by_label(name).focus();
    h.run();
    h.key_press_modifiers(Modifiers::COMMAND, Key::A);
    h.get_by_label(name).type_text(text);
    h.run();
    h.key_press(Key::Enter);
    h.run();
}
