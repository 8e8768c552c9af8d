//! The lab's panels, a file each: a panel's `fn ..._ui(ui, ..)` entry (a few
//! files hold two or three small ones of one kind: the banners, the gains, a
//! channel's poles) with its private parts beside it (the reference editor's
//! waypoints, shapes and CSV). Panels edit drafts and return them, the app
//! decides what to re-run.

pub mod banner;
pub mod chattering;
pub mod controls;
pub mod field;
pub mod gains;
pub mod loop_ui;
pub mod margins;
pub mod metrics;
pub mod pid;
pub mod plots;
pub mod poles;
pub mod reference;
pub mod scenario;
pub mod shared;
pub mod splane;
pub mod super_twisting;
pub mod timeline;

use crate::model::lab::{Lab, Side, kind_label};
use egui::Color32;
use sosmc::ControllerKind;

/// Controller A's colour in every view.
pub const COLOR_A: Color32 = Color32::from_rgb(60, 130, 240);
/// Controller B's colour in every view.
pub const COLOR_B: Color32 = Color32::from_rgb(235, 120, 30);
/// The reference, in plots.
pub const COLOR_REF: Color32 = Color32::from_rgb(140, 140, 140);

pub fn side_color(side: Side) -> Color32 {
    match side {
        Side::A => COLOR_A,
        Side::B => COLOR_B,
    }
}

/// A side's name, with the law it flies when that is not the lab's SOSMC
/// ("B (PID)"): wherever A and B are compared, a reader should not have to
/// look elsewhere to know that one of them is the baseline.
pub fn side_title(lab: &Lab, side: Side) -> String {
    match (lab.kind(side), lab.firmware(side)) {
        (ControllerKind::Sosmc, false) => side.name().to_string(),
        (kind, true) => format!("{} ({}, firmware f32)", side.name(), kind_label(kind)),
        (kind, false) => format!("{} ({})", side.name(), kind_label(kind)),
    }
}

/// A side's name with the core's law it flies ("B (PID)"), whatever build the
/// lab's nominal run uses: the studies' titles (their runs fly the core's law).
pub fn law_title(lab: &Lab, side: Side) -> String {
    match lab.kind(side) {
        ControllerKind::Sosmc => side.name().to_string(),
        kind => format!("{} ({})", side.name(), kind_label(kind)),
    }
}

/// Red used for warnings (unstable design, refused input, divergence).
pub fn warn_color(ui: &egui::Ui) -> Color32 {
    if ui.visuals().dark_mode {
        Color32::from_rgb(255, 110, 100)
    } else {
        Color32::from_rgb(190, 20, 20)
    }
}

/// Green used for "good" marks (Hurwitz, better metric).
pub fn good_color(ui: &egui::Ui) -> Color32 {
    if ui.visuals().dark_mode {
        Color32::from_rgb(110, 210, 120)
    } else {
        Color32::from_rgb(20, 130, 40)
    }
}

/// A number with up to `digits` decimals, trailing zeros dropped ("-2", "0.05").
pub fn fmt_num(v: f64, digits: usize) -> String {
    let s = format!("{v:.digits$}");
    if s.contains('.') {
        let t = s.trim_end_matches('0').trim_end_matches('.');
        if t == "-0" { "0".into() } else { t.into() }
    } else {
        s
    }
}
