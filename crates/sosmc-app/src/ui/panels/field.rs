//! A number entered by slider and by typing, with typed input checked at the field.
//!
//! A typed value that is not a number, is NaN/∞, or lies outside the allowed
//! range is refused: the old value stays and a hint says why, next to the field.
//!
//! Every numeric setting of the lab is one [`NumRow`], so a panel is a list of
//! rows, each naming its value, its ranges and its unit:
//!
//! ```no_run
//! # use sosmc_app::ui::panels::field::NumRow;
//! # fn gains_ui(ui: &mut egui::Ui, g: &mut sosmc::Gains) -> bool {
//! ui.add(NumRow::new("cz", &mut g.cz).range(0.0..=5.0).accept(0.0..=100.0).tip("s1 = cz·e_z + ė_z"))
//!     .changed()
//! # }
//! ```

use super::{fmt_num, warn_color};
use egui::response::Flags;
use egui::{Id, Response, RichText, Slider, SliderClamping, TextEdit, Ui, Widget};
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

/// The memory key of a field's [`FieldState`]: rows are told apart by their
/// accessible name, which is unique in the lab.
fn state_id(name: &str) -> Id {
    Id::unique(("sosmc_num_field", name))
}

/// `resp` with its `changed()` saying exactly `changed`: the slider and the
/// text field report a change on every drag step or keystroke, even when the
/// value they produce is refused or equal to the old one.
fn with_changed(mut resp: Response, changed: bool) -> Response {
    resp.flags.set(Flags::CHANGED, changed);
    resp
}

/// A text field for a number. `name` is its accessible name and memory key.
/// The response's `changed()` is true when a valid typed value replaced `value`.
fn num_field(
    ui: &mut Ui,
    name: &str,
    value: &mut f64,
    valid: &RangeInclusive<f64>,
    digits: usize,
) -> Response {
    let id = state_id(name);
    let mut st: FieldState = ui.data(|d| d.get_temp(id)).unwrap_or_default();
    if !st.editing {
        st.buf = fmt_num(*value, digits);
    }
    let resp = ui
        .add(
            TextEdit::singleline(&mut st.buf)
                .id(id.with("text"))
                .desired_width(54.0),
        )
        .accessible_name(format!("{name} value"));
    let mut changed = false;
    // Typing ends when the field loses focus (Enter, Tab, a click elsewhere):
    // only then is the text checked, so a half-typed "-0." is never refused.
    if st.editing && !resp.has_focus() {
        match parse_in_range(&st.buf, valid) {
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
    let resp = match &st.error {
        Some(e) => resp.on_hover_text(e.clone()),
        None => resp,
    };
    ui.data_mut(|d| d.insert_temp(id, st));
    with_changed(resp, changed)
}

/// The hint shown under a field whose last typed value was refused, if any.
pub fn field_error(ui: &Ui, name: &str) -> Option<String> {
    ui.data(|d| d.get_temp::<FieldState>(state_id(name)))
        .and_then(|s| s.error)
}

/// Clears a field's refusal hint (when the value is changed another way).
fn clear_error(ui: &Ui, name: &str) {
    ui.data_mut(|d| {
        d.get_temp_mut_or_default::<FieldState>(state_id(name))
            .error = None;
    });
}

/// One numeric row: visible label, slider, typed field, and the refusal hint
/// below it when a typed value was refused.
///
/// Add it with `ui.add(row)`. The response is the slider's (its rectangle is
/// what the browser tests drag), and its `changed()` is true exactly when the
/// value changed, by slider or by typing.
#[must_use = "a row does nothing until it is added with `ui.add(row)`"]
pub struct NumRow<'a> {
    name: &'a str,
    label: &'a str,
    value: &'a mut f64,
    slider: RangeInclusive<f64>,
    valid: Option<RangeInclusive<f64>>,
    digits: usize,
    tip: &'a str,
    record: Option<&'static str>,
}

impl<'a> NumRow<'a> {
    /// A row editing `value`. `name` must be unique in the lab: it is the
    /// slider's accessible name (the text field's is "`name` value") and the
    /// key of the field's memory. The visible label is `name` unless
    /// [`Self::label`] gives a shorter one.
    pub fn new(name: &'a str, value: &'a mut f64) -> Self {
        Self {
            name,
            label: name,
            value,
            slider: 0.0..=1.0,
            valid: None,
            digits: 3,
            tip: "",
            record: None,
        }
    }

    /// The visible label (kept short: the column is 58 points wide).
    pub fn label(mut self, label: &'a str) -> Self {
        self.label = label;
        self
    }

    /// The slider's range (the values worth exploring).
    pub fn range(mut self, slider: RangeInclusive<f64>) -> Self {
        self.slider = slider;
        self
    }

    /// The range a typed value must lie in (wider than the slider's, so a
    /// study can go further by typing). Defaults to the slider's range.
    pub fn accept(mut self, valid: RangeInclusive<f64>) -> Self {
        self.valid = Some(valid);
        self
    }

    /// Decimals shown in the typed field (trailing zeros dropped).
    pub fn digits(mut self, digits: usize) -> Self {
        self.digits = digits;
        self
    }

    /// Hover text on the label: what the value is, and its unit.
    pub fn tip(mut self, tip: &'a str) -> Self {
        self.tip = tip;
        self
    }

    /// Records the slider's rectangle under `widget` for the browser hook.
    pub fn record(mut self, widget: &'static str) -> Self {
        self.record = Some(widget);
        self
    }
}

impl Widget for NumRow<'_> {
    fn ui(self, ui: &mut Ui) -> Response {
        let Self {
            name,
            label,
            value,
            slider,
            valid,
            digits,
            tip,
            record,
        } = self;
        let valid = valid.unwrap_or_else(|| slider.clone());
        let mut changed = false;
        let slider_resp = ui
            .horizontal(|ui| {
                let l = ui.add_sized([58.0, 18.0], egui::Label::new(label).truncate());
                if !tip.is_empty() {
                    l.on_hover_text(tip);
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
                changed |= num_field(ui, name, value, &valid, digits).changed();
                s
            })
            .inner;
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
        if let Some(widget) = record {
            crate::ui::widgets::record(ui, widget, slider_resp.rect);
        }
        with_changed(slider_resp, changed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn typed_values_are_checked() {
        let r = 0.0..=10.0;
        assert_eq!(parse_in_range(" 2.5 ", &r), Ok(2.5));
        assert!(
            parse_in_range("abc", &r)
                .unwrap_err()
                .contains("not a number")
        );
        assert!(parse_in_range("inf", &r).unwrap_err().contains("finite"));
        assert!(parse_in_range("NaN", &r).unwrap_err().contains("finite"));
        assert!(
            parse_in_range("11", &r)
                .unwrap_err()
                .contains("must be in [0, 10]")
        );
    }
}
