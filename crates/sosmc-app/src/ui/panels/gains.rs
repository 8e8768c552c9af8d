//! Gains of the four reaching laws ṡ = −ε·sat(s/Φ) − n·s and of the fully
//! actuated surfaces s1 = cz·e_z + ė_z, s2 = cψ·e_ψ + ė_ψ (paper Table 1);
//! the surfaces' alone for a super-twisting side.

use super::field::NumRow;
use egui::Ui;
use sosmc::{Gains, Sliding};

/// The axis of each reaching law, in the order of `Gains::eps` and `Gains::n`.
const AXIS: [&str; 4] = ["z", "ψ", "x–θ", "y–φ"];

/// The fully actuated surfaces' gains cz, cψ alone: what a super-twisting
/// side uses of [`Gains`] (its reaching law has gains of its own, and the
/// SOSMC's ε, n, Φ and discretisation do nothing for it). Returns true when
/// something changed.
pub fn surface_gains_ui(ui: &mut Ui, g: &mut Gains) -> bool {
    let mut changed = false;
    changed |= ui
        .add(
            NumRow::new("cz", &mut g.cz)
                .range(0.0..=5.0)
                .accept(0.0..=100.0)
                .tip("s1 = cz·e_z + ė_z"),
        )
        .changed();
    changed |= ui
        .add(
            NumRow::new("cψ", &mut g.cpsi)
                .range(0.0..=5.0)
                .accept(0.0..=100.0)
                .tip("s2 = cψ·e_ψ + ė_ψ"),
        )
        .changed();
    changed
}

/// Editor for one controller's gains. Returns true when something changed.
pub fn gains_ui(ui: &mut Ui, g: &mut Gains) -> bool {
    let mut changed = false;
    let mut implicit = g.sliding == Sliding::Implicit;
    if ui
        .checkbox(&mut implicit, "implicit reaching law")
        .on_hover_text(
            "discretise ṡ = −ε·sign(s) − n·s implicitly: the set-valued sign solved at each \
             sample, so s reaches 0 in finite samples without the explicit law's flip at every \
             step (docs/model.md); off: the paper's explicit law",
        )
        .changed()
    {
        g.sliding = if implicit {
            Sliding::Implicit
        } else {
            Sliding::Explicit
        };
        changed = true;
    }
    changed |= ui
        .add(
            NumRow::new("Φ boundary layer", &mut g.boundary_layer)
                .label("Φ")
                .range(0.0..=0.5)
                .accept(0.0..=10.0)
                .tip("boundary layer of sat(s/Φ); 0 is the pure sign function (chattering)")
                .record("phi"),
        )
        .changed();
    changed |= surface_gains_ui(ui, g);
    for (i, (axis, eps)) in AXIS.iter().zip(&mut g.eps).enumerate() {
        let (name, tip) = (
            format!("ε{}", i + 1),
            format!("switching gain of the {axis} reaching law"),
        );
        changed |= ui
            .add(
                NumRow::new(&name, eps)
                    .range(0.0..=3.0)
                    .accept(0.0..=100.0)
                    .tip(&tip),
            )
            .changed();
    }
    for (i, (axis, n)) in AXIS.iter().zip(&mut g.n).enumerate() {
        let (name, tip) = (
            format!("n{}", i + 1),
            format!("proportional gain of the {axis} reaching law"),
        );
        changed |= ui
            .add(
                NumRow::new(&name, n)
                    .range(0.0..=20.0)
                    .accept(0.0..=1000.0)
                    .tip(&tip),
            )
            .changed();
    }
    changed
}
