//! The editor of what A and B share, section by section: the reference
//! ([`super::reference`]), the sections of [`super::scenario`], and the loop
//! ([`super::loop_ui`]).
//!
//! May import: the panels it orders, egui, the core's `Scenario`.

use super::loop_ui::loop_ui;
use super::reference::reference_ui;
use super::scenario::{gust_ui, integration_ui, noise_ui, plant_ui, saturation_ui, wind_ui};
use egui::{RichText, Ui};
use sosmc::Scenario;

/// Editor of the shared part of `sc`, section by section. Returns true when
/// something changed.
pub fn shared_ui(ui: &mut Ui, sc: &mut Scenario) -> bool {
    let mut changed = false;
    ui.label(RichText::new("Reference").strong());
    changed |= reference_ui(ui, &mut sc.reference, sc.duration);
    ui.label(RichText::new("Measurement noise σ").strong());
    changed |= noise_ui(ui, &mut sc.noise);
    ui.label(RichText::new("Plant").strong());
    changed |= plant_ui(ui, sc);
    changed |= saturation_ui(ui, &mut sc.mixer);
    ui.label(RichText::new("Wind and gust (world frame)").strong());
    changed |= wind_ui(ui, &mut sc.disturbance);
    changed |= gust_ui(ui, &mut sc.disturbance.gust);
    ui.label(RichText::new("Loop (rate, delay, motors, sensors)").strong());
    changed |= loop_ui(ui, sc);
    ui.label(RichText::new("Integration").strong());
    changed |= integration_ui(ui, sc);
    changed
}
