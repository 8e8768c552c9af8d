//! Controls of the experiment A and B share: reference, noise, drag, wind and
//! gust, rotor saturation, and the controllers' model error against the plant.

use super::field::slider_field;
use egui::{RichText, Ui};
use sosmc::Scenario;
use sosmc::disturbance::Gust;
use sosmc::reference::Shape;

/// Sets the controller's model to the plant with mass and inertia scaled by
/// (1 + error): the robustness study of a wrong model.
pub fn set_model_error(sc: &mut Scenario, mass_err: f64, inertia_err: f64) {
    let p = sc.plant;
    let m = &mut sc.controller.model;
    *m = p;
    m.m = p.m * (1.0 + mass_err);
    m.jx = p.jx * (1.0 + inertia_err);
    m.jy = p.jy * (1.0 + inertia_err);
    m.jz = p.jz * (1.0 + inertia_err);
}

/// The model's (mass, inertia) error relative to the plant.
pub fn model_error(sc: &Scenario) -> (f64, f64) {
    let (p, m) = (&sc.plant, &sc.controller.model);
    (m.m / p.m - 1.0, m.jx / p.jx - 1.0)
}

/// Editor of the shared part of `sc`. Returns true when something changed.
pub fn scenario_ui(ui: &mut Ui, sc: &mut Scenario) -> bool {
    let mut changed = false;

    ui.label(RichText::new("Reference").strong());
    ui.horizontal(|ui| {
        ui.label("shape");
        let before = sc.reference.shape;
        egui::ComboBox::from_id_salt("reference_shape")
            .selected_text(before.name())
            .show_ui(ui, |ui| {
                for s in Shape::ALL {
                    ui.selectable_value(&mut sc.reference.shape, s, s.name());
                }
            })
            .response
            .accessible_name("reference shape");
        changed |= sc.reference.shape != before;
    });
    if sc.reference.shape != Shape::Hold {
        changed |= slider_field(
            ui,
            "transition",
            "transition",
            &mut sc.reference.transition,
            0.0..=10.0,
            0.0..=1000.0,
            2,
            "time a smooth shape takes between waypoints, s",
        )
        .0;
    }

    ui.label(RichText::new("Measurement noise σ").strong());
    let n = &mut sc.noise;
    changed |= slider_field(
        ui,
        "σ angle",
        "angle",
        &mut n.sigma_angle,
        0.0..=0.02,
        0.0..=1.0,
        4,
        "rad",
    )
    .0;
    changed |= slider_field(
        ui,
        "σ rate",
        "rate",
        &mut n.sigma_rate,
        0.0..=0.1,
        0.0..=10.0,
        4,
        "rad/s",
    )
    .0;
    changed |= slider_field(
        ui,
        "σ position",
        "position",
        &mut n.sigma_position,
        0.0..=0.05,
        0.0..=10.0,
        4,
        "m",
    )
    .0;
    changed |= slider_field(
        ui,
        "σ velocity",
        "velocity",
        &mut n.sigma_velocity,
        0.0..=0.1,
        0.0..=10.0,
        4,
        "m/s",
    )
    .0;
    ui.horizontal(|ui| {
        ui.label("seed");
        changed |= ui
            .add(egui::DragValue::new(&mut n.seed))
            .accessible_name("noise seed")
            .changed();
    });

    ui.label(RichText::new("Plant").strong());
    let (mut em, mut ej) = model_error(sc);
    let mut k_rot = sc.plant.drag[0];
    let mut k_tr = sc.plant.drag[3];
    let mut drag_changed = false;
    drag_changed |= slider_field(
        ui,
        "drag K rotational",
        "K1..K3",
        &mut k_rot,
        0.0..=3.0,
        0.0..=100.0,
        3,
        "rotational drag K1 = K2 = K3, N·s/m",
    )
    .0;
    drag_changed |= slider_field(
        ui,
        "drag K translational",
        "K4..K6",
        &mut k_tr,
        0.0..=3.0,
        0.0..=100.0,
        3,
        "translational drag K4 = K5 = K6, N·s/m",
    )
    .0;
    let mut model_changed = drag_changed;
    model_changed |= slider_field(
        ui,
        "mass error",
        "m error",
        &mut em,
        -0.5..=1.0,
        -0.9..=10.0,
        3,
        "controller's mass / plant's mass − 1",
    )
    .0;
    model_changed |= slider_field(
        ui,
        "inertia error",
        "J error",
        &mut ej,
        -0.5..=1.0,
        -0.9..=10.0,
        3,
        "controller's inertia / plant's inertia − 1",
    )
    .0;
    if drag_changed {
        sc.plant.drag = [k_rot, k_rot, k_rot, k_tr, k_tr, k_tr];
    }
    if model_changed {
        set_model_error(sc, em, ej);
        changed = true;
    }
    let mut sat = sc.mixer.saturate;
    if ui
        .checkbox(&mut sat, "rotor saturation 0 ≤ ω² ≤ ω²max")
        .changed()
    {
        sc.mixer.saturate = sat;
        changed = true;
    }
    if sc.mixer.saturate {
        changed |= slider_field(
            ui,
            "ω² max",
            "ω²max",
            &mut sc.mixer.omega_sq_max,
            0.5..=10.0,
            0.01..=1e6,
            3,
            "rad²/s²",
        )
        .0;
    }

    ui.label(RichText::new("Wind and gust (world frame)").strong());
    let d = &mut sc.disturbance;
    changed |= slider_field(
        ui,
        "wind x",
        "wind x",
        &mut d.wind_force[0],
        -2.0..=2.0,
        -100.0..=100.0,
        3,
        "constant force, N",
    )
    .0;
    changed |= slider_field(
        ui,
        "wind y",
        "wind y",
        &mut d.wind_force[1],
        -2.0..=2.0,
        -100.0..=100.0,
        3,
        "constant force, N",
    )
    .0;
    let mut gust_on = d.gust.is_some();
    if ui.checkbox(&mut gust_on, "gust").changed() {
        d.gust = gust_on.then_some(Gust {
            start: 15.0,
            duration: 1.0,
            force: [2.0, 0.0, 0.0],
            torque: [0.0; 3],
        });
        changed = true;
    }
    if let Some(g) = &mut d.gust {
        changed |= slider_field(
            ui,
            "gust start",
            "start",
            &mut g.start,
            0.0..=50.0,
            0.0..=1e4,
            2,
            "s",
        )
        .0;
        changed |= slider_field(
            ui,
            "gust duration",
            "duration",
            &mut g.duration,
            0.0..=10.0,
            0.0..=1e4,
            2,
            "s",
        )
        .0;
        changed |= slider_field(
            ui,
            "gust x",
            "force x",
            &mut g.force[0],
            -5.0..=5.0,
            -100.0..=100.0,
            3,
            "N",
        )
        .0;
        changed |= slider_field(
            ui,
            "gust y",
            "force y",
            &mut g.force[1],
            -5.0..=5.0,
            -100.0..=100.0,
            3,
            "N",
        )
        .0;
    }
    changed
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn model_error_round_trip() {
        let mut sc = Scenario::default();
        set_model_error(&mut sc, 0.25, -0.1);
        let (em, ej) = model_error(&sc);
        assert!((em - 0.25).abs() < 1e-12 && (ej + 0.1).abs() < 1e-12);
        assert_eq!(sc.controller.model.drag, sc.plant.drag);
    }
}
