//! A number entered by slider and by typing, with typed input checked at the field.
//!
//! A typed value that is not a number, is NaN/∞, or lies outside the allowed
//! range is refused: the old value stays and a hint says why, next to the field.

use super::{fmt_num, warn_color};
use egui::{Id, Response, RichText, Slider, SliderClamping, TextEdit, Ui};
use std::ops::RangeInclusive;

/// What the text field keeps between frames.
#[derive(Clone, Debug, Default)]
struct FieldState {
    /// Text being typed while the field has focus.
    buf: String,
    /// The field had focus last frame: its text is the user's, not the value's.
    editing: bool,
    /// Why the last typed value was refused.
    error: Option<String>,
}

/// Parses a typed number and checks it against `valid`.
pub fn parse_in_range(text: &str, valid: &RangeInclusive<f64>) -> Result<f64, String> {
    let t = text.trim();
    let v: f64 = t.parse().map_err(|_| format!("`{t}` is not a number"))?;
    if !v.is_finite() {
        return Err(format!("`{t}` is not a finite number"));
    }
    if !valid.contains(&v) {
        return Err(format!(
            "must be in [{}, {}]",
            fmt_num(*valid.start(), 4),
            fmt_num(*valid.end(), 4)
        ));
    }
    Ok(v)
}

/// A text field for a number. `name` is its accessible name and memory key.
/// Returns true when a valid typed value replaced `value`.
pub fn num_field(
    ui: &mut Ui,
    name: &str,
    value: &mut f64,
    valid: RangeInclusive<f64>,
    digits: usize,
) -> (bool, Response) {
    let id = Id::unique(("sosmc_num_field", name));
    let text_id = id.with("text");
    let mut st: FieldState = ui.data(|d| d.get_temp(id)).unwrap_or_default();
    if !st.editing {
        st.buf = fmt_num(*value, digits);
    }
    let resp = ui
        .add(
            TextEdit::singleline(&mut st.buf)
                .id(text_id)
                .desired_width(54.0),
        )
        .accessible_name(format!("{name} value"));
    let mut changed = false;
    // Typing ends when the field loses focus (Enter, Tab, a click elsewhere):
    // only then is the text checked, so a half-typed "-0." is never refused.
    if st.editing && !resp.has_focus() {
        match parse_in_range(&st.buf, &valid) {
            Ok(v) => {
                st.error = None;
                if v != *value {
                    *value = v;
                    changed = true;
                }
            }
            Err(e) => st.error = Some(e),
        }
        st.buf = fmt_num(*value, digits);
    }
    st.editing = resp.has_focus();
    let resp = if let Some(e) = &st.error {
        resp.on_hover_text(e.clone())
    } else {
        resp
    };
    ui.data_mut(|d| d.insert_temp(id, st));
    (changed, resp)
}

/// The hint shown under a field whose last typed value was refused, if any.
pub fn field_error(ui: &Ui, name: &str) -> Option<String> {
    let id = Id::unique(("sosmc_num_field", name));
    ui.data(|d| d.get_temp::<FieldState>(id))
        .and_then(|s| s.error)
}

/// Clears a field's refusal hint (when the value is changed another way).
fn clear_error(ui: &Ui, name: &str) {
    let id = Id::unique(("sosmc_num_field", name));
    ui.data_mut(|d| d.get_temp_mut_or_default::<FieldState>(id).error = None);
}

/// One row: visible label, slider over `slider`, typed field accepting `valid`,
/// and the refusal hint below when there is one. `name` must be unique; it is
/// the slider's accessible name (the text field's is "`name` value").
/// Returns (changed, slider response).
#[allow(clippy::too_many_arguments)]
pub fn slider_field(
    ui: &mut Ui,
    name: &str,
    label: &str,
    value: &mut f64,
    slider: RangeInclusive<f64>,
    valid: RangeInclusive<f64>,
    digits: usize,
    tooltip: &str,
) -> (bool, Response) {
    let mut changed = false;
    let inner = ui.horizontal(|ui| {
        let l = ui.add_sized([58.0, 18.0], egui::Label::new(label).truncate());
        if !tooltip.is_empty() {
            l.on_hover_text(tooltip);
        }
        let mut v = *value;
        let s = ui
            .add(
                Slider::new(&mut v, slider)
                    .show_value(false)
                    .clamping(SliderClamping::Edits),
            )
            .accessible_name(name);
        if s.changed() && v.is_finite() && v != *value {
            *value = v;
            changed = true;
            clear_error(ui, name);
        }
        let (typed, _) = num_field(ui, name, value, valid, digits);
        changed |= typed;
        s
    });
    if let Some(e) = field_error(ui, name) {
        ui.label(
            RichText::new(format!(
                "refused {label}: {e} (kept {})",
                fmt_num(*value, digits)
            ))
            .small()
            .color(warn_color(ui)),
        );
    }
    (changed, inner.inner)
}
