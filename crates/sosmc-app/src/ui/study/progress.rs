//! The studies' progress bars: a runner's done/total, or a fraction (the
//! report's stages), each recorded as a named widget for the browser tests.
//!
//! May import: the studies' runner (to read it) and the widget record.

use crate::study::runner::Runner;

/// A progress bar of the runner's done/total with `text` on it, recorded as
/// widget `id` for the browser tests.
pub fn progress_bar(ui: &mut egui::Ui, runner: &Runner, text: String, id: &'static str) {
    let (done, total) = (runner.done(), runner.total());
    let frac = if total > 0 {
        done as f32 / total as f32
    } else {
        0.0
    };
    fraction_bar(ui, frac, text, id);
}

/// The studies' progress bar at `fraction` (0…1) with `text` on it, recorded
/// as widget `id` (the report's button shows its stages on the same bar).
pub fn fraction_bar(ui: &mut egui::Ui, fraction: f32, text: String, id: &'static str) {
    let r = ui.add(
        egui::ProgressBar::new(fraction)
            .text(text)
            .desired_width(ui.available_width().max(120.0)),
    );
    crate::ui::widgets::record(ui, id, r.rect);
}
