//! Helpers the lab's test modules share.

use egui::{Key, Modifiers};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use serde_json::{Value, json};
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

/// The lab in a 1280-wide window of the given height, after its first frames.
pub fn harness(height: f32) -> Harness<'static, SosmcApp> {
    let mut h = Harness::builder()
        .with_size([1280.0, height])
        .build_eframe(|cc| SosmcApp::new(cc));
    h.run();
    h
}

/// A change through the hook's `set`, asserted accepted; its reply.
pub fn set(h: &mut Harness<'_, SosmcApp>, change: Value) -> Value {
    let reply = h.state_mut().hook_set(&change.to_string());
    assert_eq!(reply["ok"], json!(true), "{change} → {reply}");
    reply
}
