//! Playback: play/pause, a timeline to scrub, speed ×0.25 … ×8, loop.

use crate::model::playback::{Playback, SPEEDS};
use egui::{Slider, Ui};

/// The playback bar. `duration` is the run's length, s.
pub fn timeline_ui(ui: &mut Ui, pb: &mut Playback, duration: f64) {
    ui.horizontal(|ui| {
        let label = if pb.playing { "pause" } else { "play" };
        let play = ui.add_sized([76.0, 20.0], egui::Button::new(label));
        crate::ui::widgets::record(ui, "play", play.rect);
        if play.clicked() {
            pb.toggle(duration);
        }
        egui::ComboBox::from_id_salt("speed")
            .selected_text(format!("×{}", pb.speed))
            .width(64.0)
            .show_ui(ui, |ui| {
                for s in SPEEDS {
                    ui.selectable_value(&mut pb.speed, s, format!("×{s}"));
                }
            })
            .response
            .accessible_name("playback speed");
        ui.checkbox(&mut pb.looping, "loop");
        ui.label(format!("t = {:6.2} s", pb.t));
        let w = (ui.available_width() - 10.0).max(80.0);
        ui.spacing_mut().slider_width = w;
        let mut t = pb.t;
        let r = ui
            .add(Slider::new(&mut t, 0.0..=duration.max(1e-3)).show_value(false))
            .accessible_name("timeline");
        crate::ui::widgets::record(ui, "timeline", r.rect);
        if r.changed() {
            pb.t = t;
        }
    });
}
