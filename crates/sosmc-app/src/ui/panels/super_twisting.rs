//! Gains of the super-twisting law (`sosmc::control::super_twisting`):
//! ṡ = −k1·|s|^½·sign(s) + v, v̇ = −k2·sign(s) on each of the four surfaces.
//!
//! The typed ranges refuse what the core refuses (a gain ≤ 0 or not finite),
//! so a value the field takes is never refused later by `Scenario::validate`.

use super::field::NumRow;
use egui::Ui;
use sosmc::SuperTwistingGains;
use std::ops::RangeInclusive;

/// The typed range: the core's k > 0 as a closed range inside it, up to a
/// bound that keeps the refusal hint readable.
pub const GAIN_VALID: RangeInclusive<f64> = 1e-6..=1e4;

const SURFACES: [&str; 4] = ["z (s1)", "ψ (s2)", "x–θ (s3)", "y–φ (s4)"];

/// Editor for one controller's k1, k2 per surface. Returns true when something
/// changed. Each row's accessible name is "super-twisting " + the field
/// (`super-twisting k1[2]`), the word a scenario file uses.
pub fn super_twisting_ui(ui: &mut Ui, g: &mut SuperTwistingGains) -> bool {
    let mut changed = false;
    for (name, gains, slider, what) in [
        ("k1", &mut g.k1, 0.0..=8.0, "k1 of −k1·|s|^(1/2)·sign s"),
        ("k2", &mut g.k2, 0.0..=8.0, "k2 of dv/dt = −k2·sign s"),
    ] {
        for (i, value) in gains.iter_mut().enumerate() {
            let field = format!("{name}[{i}]");
            let id = format!("super-twisting {field}");
            let tip = format!("{what}, surface {}", SURFACES[i]);
            let row = NumRow::new(&id, value)
                .label(&field)
                .range(slider.clone())
                .accept(GAIN_VALID)
                .tip(&tip);
            changed |= ui.add(row).changed();
        }
    }
    changed
}

#[cfg(test)]
mod tests {
    use super::*;
    use sosmc::Scenario;

    /// The ends of the typed range are accepted by the core, 0 is refused.
    #[test]
    fn typed_range_agrees_with_the_core() {
        let with = |k: f64| {
            let mut sc = Scenario::default();
            sc.controller.super_twisting.k2[3] = k;
            sc.validate().is_ok()
        };
        assert!(with(*GAIN_VALID.start()) && with(*GAIN_VALID.end()));
        assert!(!with(0.0));
    }
}
