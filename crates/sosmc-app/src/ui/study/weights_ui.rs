//! The cost's weights as a grid of typed numbers, shared by the Sweep tab's
//! grid settings and the optimiser's.
//!
//! May import: the sweep's [`Weights`] and egui.

use crate::study::sweep::Weights;
use egui::Ui;

/// The cost's weights (any number: the core refuses a negative one).
pub fn weights_ui(ui: &mut Ui, w: &mut Weights, id: &str) {
    egui::Grid::new(id)
        .num_columns(6)
        .spacing([6.0, 4.0])
        .show(ui, |ui| {
            for (i, (name, label)) in Weights::NAMES.iter().enumerate() {
                let l = ui.label(*label);
                if let Some(v) = w.get_mut(name) {
                    ui.add(egui::DragValue::new(v).speed(0.01).max_decimals(4))
                        .labelled_by(l.id)
                        .on_hover_text(format!("weight of {name} in the cost (≥ 0)"));
                }
                if i % 3 == 2 {
                    ui.end_row();
                }
            }
            ui.end_row();
        });
}
