//! The sections of the experiment A and B share: noise, drag, wind and gust,
//! rotor saturation, the controllers' model error against the plant, and the
//! integrator with when the control is evaluated within a step; and
//! [`take_if_valid`], how every section takes an edit. [`super::shared`] puts
//! them in order with the reference and the loop ([`super::loop_ui`]), which
//! takes its edits here too: this file imports neither.

use super::field::NumRow;
use super::warn_color;
use egui::{Id, RichText, Ui};
use sosmc::disturbance::{DisturbanceConfig, Gust};
use sosmc::integrate::Method;
use sosmc::mixer::MixerConfig;
use sosmc::noise::NoiseConfig;
use sosmc::{ControlUpdate, Scenario};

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

/// The integrator's name in the lab.
pub fn method_label(m: Method) -> &'static str {
    match m {
        Method::Rk4 => "RK4 (fixed dt)",
        Method::Rk45 => "RK45 (adaptive)",
    }
}

/// The memory key of the integration section's refusal message.
fn integration_refusal_id() -> Id {
    Id::unique("sosmc_integration_refusal")
}

/// The integrator, and whether the control is evaluated at every RK4 stage
/// (`control_update: "stage"`) or once per step and held.
///
/// The two depend on each other (per-stage control needs RK4), and the core's
/// validation is the rule: a choice it refuses is not taken, and its message
/// stays under the section until a choice here is taken, so the rule is
/// stated once, in the core, and the lab cannot drift from it.
pub(super) fn integration_ui(ui: &mut Ui, sc: &mut Scenario) -> bool {
    let mut integrator = sc.integrator;
    ui.horizontal(|ui| {
        let label = ui.label("integrator");
        egui::ComboBox::from_id_salt("integrator")
            .selected_text(method_label(integrator))
            .show_ui(ui, |ui| {
                for m in [Method::Rk4, Method::Rk45] {
                    ui.selectable_value(&mut integrator, m, method_label(m));
                }
            })
            .response
            .labelled_by(label.id);
    });
    let mut stage = sc.control_update == ControlUpdate::Stage;
    ui.checkbox(&mut stage, "control per RK4 stage")
        .on_hover_text(
            "evaluate the controller at each RK4 stage (as Simulink's ODE4 treats a \
         continuous controller block) instead of once per step, held over the step; RK4 only",
        );
    let update = if stage {
        ControlUpdate::Stage
    } else {
        ControlUpdate::Held
    };
    let mut candidate = sc.clone();
    candidate.integrator = integrator;
    candidate.control_update = update;
    take_if_valid(ui, integration_refusal_id(), sc, candidate)
}

/// Takes `candidate` into `sc` when it differs and the core's validation
/// accepts it (true: `sc` changed); a refusal keeps `sc` and its message
/// stays (under memory key `id`) below the section until a choice is taken.
pub fn take_if_valid(ui: &mut Ui, id: Id, sc: &mut Scenario, candidate: Scenario) -> bool {
    let mut changed = false;
    if candidate != *sc {
        match candidate.validate() {
            Ok(()) => {
                *sc = candidate;
                changed = true;
                ui.data_mut(|d| d.remove::<String>(id));
            }
            Err(e) => ui.data_mut(|d| {
                d.insert_temp(id, e.to_string());
            }),
        }
    }
    if let Some(e) = ui.data(|d| d.get_temp::<String>(id)) {
        ui.label(
            RichText::new(format!("refused: {e}"))
                .small()
                .color(warn_color(ui)),
        );
    }
    changed
}

/// The standard deviations of the measurement noise, and its seed.
pub(super) fn noise_ui(ui: &mut Ui, n: &mut NoiseConfig) -> bool {
    let mut changed = false;
    #[rustfmt::skip] // a table: one row per line, columns aligned
    let rows = [
        // name         label       value                  slider      accepted    unit
        ("σ angle",    "angle",    &mut n.sigma_angle,    0.0..=0.02, 0.0..=1.0,  "rad"),
        ("σ rate",     "rate",     &mut n.sigma_rate,     0.0..=0.1,  0.0..=10.0, "rad/s"),
        ("σ position", "position", &mut n.sigma_position, 0.0..=0.05, 0.0..=10.0, "m"),
        ("σ velocity", "velocity", &mut n.sigma_velocity, 0.0..=0.1,  0.0..=10.0, "m/s"),
    ];
    for (name, label, value, range, valid, unit) in rows {
        let row = NumRow::new(name, value)
            .label(label)
            .range(range)
            .accept(valid)
            .digits(4)
            .tip(unit);
        changed |= ui.add(row).changed();
    }
    ui.horizontal(|ui| {
        ui.label("seed");
        changed |= ui
            .add(egui::DragValue::new(&mut n.seed))
            .accessible_name("noise seed")
            .changed();
    });
    changed
}

/// The plant's drag (rotational and translational, each the same on its three
/// axes) and the controller's model error against the plant.
pub(super) fn plant_ui(ui: &mut Ui, sc: &mut Scenario) -> bool {
    let (mut em, mut ej) = model_error(sc);
    let (mut k_rot, mut k_tr) = (sc.plant.drag[0], sc.plant.drag[3]);
    #[rustfmt::skip]
    let drag = [
        // name                   label     value       tip
        ("drag K rotational",    "K1..K3", &mut k_rot, "rotational drag K1 = K2 = K3, N·s/m"),
        ("drag K translational", "K4..K6", &mut k_tr,  "translational drag K4 = K5 = K6, N·s/m"),
    ];
    let mut drag_changed = false;
    for (name, label, value, tip) in drag {
        let row = NumRow::new(name, value)
            .label(label)
            .range(0.0..=3.0)
            .accept(0.0..=100.0)
            .tip(tip);
        drag_changed |= ui.add(row).changed();
    }
    #[rustfmt::skip]
    let model_error = [
        ("mass error",    "m error", &mut em, "controller's mass / plant's mass − 1"),
        ("inertia error", "J error", &mut ej, "controller's inertia / plant's inertia − 1"),
    ];
    let mut error_changed = false;
    for (name, label, value, tip) in model_error {
        let row = NumRow::new(name, value)
            .label(label)
            .range(-0.5..=1.0)
            .accept(-0.9..=10.0)
            .tip(tip);
        error_changed |= ui.add(row).changed();
    }
    if drag_changed {
        sc.plant.drag = [k_rot, k_rot, k_rot, k_tr, k_tr, k_tr];
    }
    // The model copies the plant (drag included), so a drag edit rewrites it too.
    if drag_changed || error_changed {
        set_model_error(sc, em, ej);
    }
    drag_changed || error_changed
}

/// Whether the mixer clips ω² to [0, ω²max], and ω²max.
pub(super) fn saturation_ui(ui: &mut Ui, m: &mut MixerConfig) -> bool {
    let mut changed = ui
        .checkbox(&mut m.saturate, "rotor saturation 0 ≤ ω² ≤ ω²max")
        .changed();
    if m.saturate {
        changed |= ui
            .add(
                NumRow::new("ω² max", &mut m.omega_sq_max)
                    .label("ω²max")
                    .range(0.5..=10.0)
                    .accept(0.01..=1e6)
                    .tip("rad²/s²"),
            )
            .changed();
    }
    changed
}

/// The constant wind force on x and y.
pub(super) fn wind_ui(ui: &mut Ui, d: &mut DisturbanceConfig) -> bool {
    let mut changed = false;
    let [wx, wy, _] = &mut d.wind_force;
    for (name, value) in [("wind x", wx), ("wind y", wy)] {
        let row = NumRow::new(name, value)
            .range(-2.0..=2.0)
            .accept(-100.0..=100.0)
            .tip("constant force, N");
        changed |= ui.add(row).changed();
    }
    changed
}

/// A gust on or off (on: 2 N along x for 1 s from t = 15 s), and its timing and force.
pub(super) fn gust_ui(ui: &mut Ui, gust: &mut Option<Gust>) -> bool {
    let mut on = gust.is_some();
    let mut changed = ui.checkbox(&mut on, "gust").changed();
    if changed {
        *gust = on.then_some(Gust {
            start: 15.0,
            duration: 1.0,
            force: [2.0, 0.0, 0.0],
            torque: [0.0; 3],
        });
    }
    let Some(g) = gust else {
        return changed;
    };
    #[rustfmt::skip]
    let timing = [
        // name            label       value            slider      accepted
        ("gust start",    "start",    &mut g.start,    0.0..=50.0, 0.0..=1e4),
        ("gust duration", "duration", &mut g.duration, 0.0..=10.0, 0.0..=1e4),
    ];
    for (name, label, value, range, valid) in timing {
        let row = NumRow::new(name, value)
            .label(label)
            .range(range)
            .accept(valid)
            .digits(2)
            .tip("s");
        changed |= ui.add(row).changed();
    }
    let [fx, fy, _] = &mut g.force;
    for (name, label, value) in [("gust x", "force x", fx), ("gust y", "force y", fy)] {
        let row = NumRow::new(name, value)
            .label(label)
            .range(-5.0..=5.0)
            .accept(-100.0..=100.0)
            .tip("N");
        changed |= ui.add(row).changed();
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
