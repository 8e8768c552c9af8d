//! Banners over the views: a run that diverged (when, why), a link that could
//! not be read in full, and notices.

use super::{side_color, warn_color};
use crate::model::lab::{Lab, Side};
use egui::{Frame, RichText, Ui};
use sosmc::Outcome;

/// The divergence text of a side, if its run diverged or failed.
pub fn divergence_text(lab: &Lab, side: Side) -> Option<String> {
    if let Some(e) = lab.error(side) {
        return Some(format!(
            "Controller {} could not run: {e}",
            super::side_title(lab, side)
        ));
    }
    match &lab.result(side)?.outcome {
        Outcome::Completed => None,
        Outcome::Diverged { t, step, reason } => Some(format!(
            "Controller {} diverged at t = {t:.3} s (step {step}): {reason}",
            super::side_title(lab, side)
        )),
    }
}

/// Shows one banner per diverged side. Returns true if any was shown.
pub fn banner_ui(ui: &mut Ui, lab: &Lab) -> bool {
    let mut any = false;
    for side in Side::BOTH {
        if let Some(text) = divergence_text(lab, side) {
            any = true;
            Frame::group(ui.style())
                .fill(warn_color(ui).gamma_multiply(0.18))
                .stroke(egui::Stroke::new(1.5, warn_color(ui)))
                .show(ui, |ui| {
                    ui.set_width(ui.available_width());
                    ui.horizontal_wrapped(|ui| {
                        ui.label(RichText::new("DIVERGED").strong().color(warn_color(ui)));
                        ui.label(RichText::new(text).color(side_color(side)));
                    });
                    // A designed polynomial is the SOSMC's: a PID side has none.
                    let sosmc = lab.kind(side).has_surfaces();
                    let r = lab.result(side);
                    if sosmc && r.is_some_and(|r| !r.design_stable()) {
                        ui.label("Its designed polynomial is unstable: move the poles into the left half-plane.");
                    }
                });
        }
    }
    any
}

/// What of the link the lab was opened with could not be read.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnreadLink {
    /// The rest of the link was applied (false: nothing could be read, the lab
    /// shows the paper's comparison).
    pub partly_read: bool,
    /// What could not be read and why, one line each (`b.plant.m: …`).
    pub problems: Vec<String>,
}

/// The banner of a link that could not be read in full, until dismissed: a
/// link that silently opened something else than it says would mislead.
pub fn unread_link_ui(ui: &mut Ui, unread: &mut Option<UnreadLink>) {
    let Some(u) = unread.as_ref() else {
        return;
    };
    let mut close = false;
    Frame::group(ui.style())
        .fill(warn_color(ui).gamma_multiply(0.12))
        .stroke(egui::Stroke::new(1.0, warn_color(ui)))
        .show(ui, |ui| {
            ui.set_width(ui.available_width());
            ui.horizontal_wrapped(|ui| {
                let title = if u.partly_read {
                    "This link could not be read in full; these settings show their defaults:"
                } else {
                    "This link could not be read; showing the paper's comparison instead:"
                };
                ui.label(RichText::new(title).strong().color(warn_color(ui)));
                close = ui.small_button("dismiss").clicked();
            });
            for p in &u.problems {
                ui.label(RichText::new(format!("• {p}")).small());
            }
        });
    if close {
        *unread = None;
    }
}

/// A dismissable notice (import errors, refused edits, file written, link copied).
pub fn notice_ui(ui: &mut Ui, notice: &mut Option<(String, bool)>) {
    let mut close = false;
    if let Some((text, is_error)) = notice.as_ref() {
        ui.horizontal_wrapped(|ui| {
            let color = if *is_error {
                warn_color(ui)
            } else {
                ui.visuals().text_color()
            };
            ui.label(RichText::new(text).color(color));
            close = ui
                .small_button("dismiss")
                .on_hover_text("dismiss")
                .clicked();
        });
    }
    if close {
        *notice = None;
    }
}
