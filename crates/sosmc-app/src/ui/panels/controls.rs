//! The left panel: which controller is edited, each controller's law (SOSMC
//! or PID) and preset, the edited controller's poles and gains (or its PID
//! gains), and the shared scenario.

use super::gains::{gains_ui, surface_gains_ui};
use super::pid::pid_ui;
use super::poles::{Channel, channel_ui};
use super::super_twisting::super_twisting_ui;
use super::{shared::shared_ui, side_color};
use crate::model::firmware::SOSMC_FIRMWARE_LABEL;
use crate::model::lab::{Lab, Side, kind_label};
use crate::ui::action::Edit;
use egui::{CollapsingHeader, RichText, Ui};
use sosmc::{ControllerKind, Preset, Scenario};

/// The accessible name of the switch that makes `side` fly `kind`
/// ("controller B: PID"): the visible text ("PID") is the same on both rows.
pub fn kind_switch_name(side: Side, kind: ControllerKind) -> String {
    format!("controller {}: {}", side.name(), kind_label(kind))
}

/// The accessible name of the switch that makes `side` fly its SOSMC as the
/// firmware builds it ("controller B: SOSMC (firmware f32)").
pub fn firmware_switch_name(side: Side) -> String {
    format!("controller {}: {SOSMC_FIRMWARE_LABEL}", side.name())
}

/// One side's row: its law (SOSMC / PID / the SOSMC's firmware build) and its
/// preset picker, which only a SOSMC side uses (a PID side keeps its poles for
/// switching back, greyed); below it, what the preset is or what the side flies.
fn side_row(ui: &mut Ui, lab: &Lab, side: Side, edits: &mut Vec<Edit>) {
    let kind = lab.kind(side);
    let firmware = lab.firmware(side);
    let current = lab.preset(side);
    ui.horizontal_wrapped(|ui| {
        ui.label(RichText::new(side.name()).strong().color(side_color(side)));
        for k in ControllerKind::ALL {
            let r = ui
                .selectable_label(kind == k && !firmware, kind_label(k))
                .accessible_name(kind_switch_name(side, k))
                .on_hover_text(match k {
                    ControllerKind::Sosmc => "the paper's second-order sliding-mode controller",
                    ControllerKind::Pid => "the cascaded PID baseline (position → tilt → attitude)",
                    ControllerKind::SuperTwisting => {
                        "super-twisting on the SOSMC's surfaces and poles: the literature's second-order sliding mode, continuous control"
                    }
                });
            if r.clicked() && (k != kind || firmware) {
                edits.push(Edit::Kind(side, k));
            }
        }
        let on = firmware && kind == ControllerKind::Sosmc;
        let r = ui
            .selectable_label(on, SOSMC_FIRMWARE_LABEL)
            .accessible_name(firmware_switch_name(side))
            .on_hover_text(
                "this side's SOSMC as a flight controller runs it: sosmc-fw in f32 (the code `sosmc export` configures), once per simulation step",
            );
        if r.clicked() && !on {
            edits.push(Edit::FirmwareSosmc(side));
        }
        ui.add_space(6.0);
        // Presets place the surfaces' poles, which the super-twisting shares.
        let sosmc = kind.has_surfaces();
        ui.add_enabled_ui(sosmc, |ui| {
            let label = ui.label(format!("preset {}", side.name()));
            let text = current.map_or("custom", |p| p.name());
            let resp = egui::ComboBox::from_id_salt(("preset", side.key()))
                .selected_text(text)
                .width(110.0)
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
            let resp = resp.response.labelled_by(label.id).on_disabled_hover_text(
                "presets place the SOSMC's poles: switch to SOSMC to use them",
            );
            crate::ui::widgets::record(
                ui,
                match side {
                    Side::A => "preset_a",
                    Side::B => "preset_b",
                },
                resp.rect,
            );
        });
    });
    let note = match (kind, current) {
        _ if firmware => firmware_note(lab, side),
        (ControllerKind::Sosmc, Some(p)) => p.description().to_string(),
        (ControllerKind::Sosmc, None) => String::new(),
        (ControllerKind::SuperTwisting, _) => format!(
            "{} flies super-twisting on the surfaces these poles place (ds/dt = −k1·|s|^(1/2)·sign s + v, dv/dt = −k2·sign s); the SOSMC's ε, n and Φ are hidden, kept for switching back",
            side.name()
        ),
        (_, _) => format!(
            "{} flies the {}: its SOSMC poles and gains are kept for switching back",
            side.name(),
            kind_label(kind)
        ),
    };
    if !note.is_empty() {
        ui.label(RichText::new(note).small().weak());
    }
}

/// What a side flown by the firmware's build says under its row: what flies,
/// and whether the firmware held its output at some step.
fn firmware_note(lab: &Lab, side: Side) -> String {
    let mut note = format!(
        "{} flies {} in f32 (sosmc-fw, the design below)",
        side.name(),
        lab.flight_label(side)
    );
    let status = lab.run(side).and_then(|r| r.firmware_status).unwrap_or(0);
    if status & sosmc_export::sosmc_fw::status::HELD != 0 {
        note.push_str(
            "; the firmware held its last output at some step (a non-finite input or command)",
        );
    }
    note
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
    side_row(ui, lab, Side::A, &mut edits);
    side_row(ui, lab, Side::B, &mut edits);
    ui.separator();

    let side = *editing;
    let mut draft = lab.scenario(side).clone();
    let mut changed = false;
    if lab.kind(side) == ControllerKind::Pid {
        // The SOSMC's poles, surface gains and boundary layer do nothing for
        // a PID side: they are hidden, not offered as if they mattered.
        CollapsingHeader::new(RichText::new(format!("PID gains ({})", side.name())).strong())
            .id_salt("pid_gains")
            .default_open(true)
            .show(ui, |ui| {
                changed |= pid_ui(ui, &mut draft.controller.pid);
            });
    } else {
        changed |= sosmc_ui(ui, side, lab.kind(side), &mut draft);
    }
    if lab.kind(side) == ControllerKind::SuperTwisting {
        // Its surfaces are the SOSMC's (poles, cz, cψ above); its reaching law is
        // its own, shown instead of the SOSMC's ε, n, Φ.
        CollapsingHeader::new(
            RichText::new(format!("super-twisting gains ({})", side.name())).strong(),
        )
        .id_salt("super_twisting_gains")
        .default_open(true)
        .show(ui, |ui| {
            changed |= super_twisting_ui(ui, &mut draft.controller.super_twisting);
        });
    }
    CollapsingHeader::new(RichText::new("Scenario (A and B)").strong())
        .id_salt("scenario")
        .default_open(true)
        .show(ui, |ui| {
            changed |= shared_ui(ui, &mut draft);
        });
    if changed && &draft != lab.scenario(side) {
        edits.push(Edit::Set(side, Box::new(draft)));
    }
    edits
}

/// The SOSMC's own settings of the edited side: poles (with the placement
/// options) and the reaching-law gains; for a super-twisting side, which
/// shares the surfaces only, the surfaces' cz and cψ instead of the gains.
/// Returns true when something changed.
fn sosmc_ui(ui: &mut Ui, side: Side, kind: ControllerKind, draft: &mut Scenario) -> bool {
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
    if kind == ControllerKind::SuperTwisting {
        CollapsingHeader::new(RichText::new(format!("Surfaces ({})", side.name())).strong())
            .id_salt("surface_gains")
            .default_open(true)
            .show(ui, |ui| {
                changed |= surface_gains_ui(ui, &mut draft.controller.gains);
            });
        return changed;
    }
    CollapsingHeader::new(RichText::new(format!("Gains ({})", side.name())).strong())
        .id_salt("gains")
        .default_open(true)
        .show(ui, |ui| {
            changed |= gains_ui(ui, &mut draft.controller.gains);
        });
    changed
}
