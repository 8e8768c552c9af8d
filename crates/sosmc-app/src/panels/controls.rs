//! The left panel: which controller is edited, the preset pickers, the edited
//! controller's poles and gains, and the shared scenario.

use super::poles::{Channel, channel_ui};
use super::{gains::gains_ui, scenario::scenario_ui, side_color};
use crate::lab::{Lab, Side};
use egui::{CollapsingHeader, RichText, Ui};
use sosmc::{Preset, Scenario};

/// What the user asked for in this frame.
#[derive(Clone, Debug, PartialEq)]
pub enum Edit {
    /// Set a side's poles to a preset.
    Preset(Side, Preset),
    /// Replace a side's scenario (controller or shared part).
    Set(Side, Box<Scenario>),
}

/// A preset picker for one side; `widget` names its rectangle.
fn preset_picker(ui: &mut Ui, lab: &Lab, side: Side, edits: &mut Vec<Edit>) {
    let current = lab.preset(side);
    ui.horizontal(|ui| {
        let label =
            ui.label(RichText::new(format!("preset {}", side.name())).color(side_color(side)));
        let text = current.map_or("custom", |p| p.name());
        let resp = egui::ComboBox::from_id_salt(("preset", side.key()))
            .selected_text(text)
            .width(120.0)
            .show_ui(ui, |ui| {
                for p in Preset::ALL {
                    let r = ui
                        .selectable_label(current == Some(p), p.name())
                        .on_hover_text(p.description());
                    if r.clicked() {
                        edits.push(Edit::Preset(side, p));
                    }
                }
            });
        // The visible label names the picker (tests and screen readers find it by it).
        let resp = resp.response.labelled_by(label.id);
        crate::widgets::record(
            ui,
            match side {
                Side::A => "preset_a",
                Side::B => "preset_b",
            },
            resp.rect,
        );
        if let Some(p) = current {
            ui.label(RichText::new(p.description()).small().weak());
        }
    });
}

/// The controls. `editing` is the controller the pole and gain editors act on.
pub fn controls_ui(ui: &mut Ui, lab: &Lab, editing: &mut Side) -> Vec<Edit> {
    let mut edits = Vec::new();
    ui.horizontal(|ui| {
        ui.label("edit controller");
        for side in Side::BOTH {
            ui.selectable_value(
                editing,
                side,
                RichText::new(side.name()).strong().color(side_color(side)),
            );
        }
    });
    preset_picker(ui, lab, Side::A, &mut edits);
    preset_picker(ui, lab, Side::B, &mut edits);
    ui.separator();

    let side = *editing;
    let mut draft = lab.scenario(side).clone();
    let mut changed = false;
    CollapsingHeader::new(RichText::new(format!("Poles ({})", side.name())).strong())
        .id_salt("poles")
        .default_open(true)
        .show(ui, |ui| {
            let pl = &mut draft.controller.placement;
            changed |= channel_ui(ui, Channel::XTheta, &mut pl.x_theta);
            let mut linked = pl.y_phi.is_none();
            if ui.checkbox(&mut linked, "y–φ linked to x–θ").changed() {
                pl.y_phi = if linked { None } else { Some(pl.x_theta) };
                changed = true;
            }
            if let Some(y) = pl.y_phi.as_mut() {
                changed |= channel_ui(ui, Channel::YPhi, y);
            }
            ui.horizontal(|ui| {
                changed |= ui
                    .checkbox(&mut pl.drag_aware, "drag-aware")
                    .on_hover_text("place c4 = p2 + a9, c1 = (p1 + a9·p2 + a9²)/gx so drag does not move the poles")
                    .changed();
                changed |= ui
                    .checkbox(&mut pl.yaw_frame, "yaw frame")
                    .on_hover_text("position errors in the yaw-aligned frame (decouples x and y at ψ ≠ 0)")
                    .changed();
            });
        });
    CollapsingHeader::new(RichText::new(format!("Gains ({})", side.name())).strong())
        .id_salt("gains")
        .default_open(true)
        .show(ui, |ui| {
            changed |= gains_ui(ui, &mut draft.controller.gains);
        });
    CollapsingHeader::new(RichText::new("Scenario (A and B)").strong())
        .id_salt("scenario")
        .default_open(true)
        .show(ui, |ui| {
            changed |= scenario_ui(ui, &mut draft);
        });
    if changed && &draft != lab.scenario(side) {
        edits.push(Edit::Set(side, Box::new(draft)));
    }
    edits
}
