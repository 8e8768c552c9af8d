//! Gains of the four reaching laws ṡ = −ε·sat(s/Φ) − n·s and of the fully
//! actuated surfaces s1 = cz·e_z + ė_z, s2 = cψ·e_ψ + ė_ψ (paper Table 1).

use super::field::slider_field;
use egui::Ui;
use sosmc::Gains;

/// Editor for one controller's gains. Returns true when something changed.
pub fn gains_ui(ui: &mut Ui, g: &mut Gains) -> bool {
    let mut changed = false;
    let (c, r) = slider_field(
        ui,
        "Φ boundary layer",
        "Φ",
        &mut g.boundary_layer,
        0.0..=0.5,
        0.0..=10.0,
        3,
        "boundary layer of sat(s/Φ); 0 is the pure sign function (chattering)",
    );
    crate::widgets::record(ui, "phi", r.rect);
    changed |= c;
    changed |= slider_field(
        ui,
        "cz",
        "cz",
        &mut g.cz,
        0.0..=5.0,
        0.0..=100.0,
        3,
        "s1 = cz·e_z + ė_z",
    )
    .0;
    changed |= slider_field(
        ui,
        "cψ",
        "cψ",
        &mut g.cpsi,
        0.0..=5.0,
        0.0..=100.0,
        3,
        "s2 = cψ·e_ψ + ė_ψ",
    )
    .0;
    const AXIS: [&str; 4] = ["z", "ψ", "x–θ", "y–φ"];
    for (i, axis) in AXIS.iter().enumerate() {
        let name = format!("ε{}", i + 1);
        let tip = format!("switching gain of the {axis} reaching law");
        changed |= slider_field(
            ui,
            &name,
            &name,
            &mut g.eps[i],
            0.0..=3.0,
            0.0..=100.0,
            3,
            &tip,
        )
        .0;
    }
    for (i, axis) in AXIS.iter().enumerate() {
        let name = format!("n{}", i + 1);
        let tip = format!("proportional gain of the {axis} reaching law");
        changed |= slider_field(
            ui,
            &name,
            &name,
            &mut g.n[i],
            0.0..=20.0,
            0.0..=1000.0,
            3,
            &tip,
        )
        .0;
    }
    changed
}
