//! Gains of the cascaded PID baseline (`sosmc::control::pid`): position PID →
//! desired tilt → attitude PD, altitude PID, yaw PD, and the tilt clamp and
//! anti-windup settings.
//!
//! The typed ranges refuse what the core's validation refuses (a negative or
//! non-finite gain, `max_tilt` outside (0, 1.4) rad), so a value the field
//! takes is never refused later by `Scenario::validate`.

use super::field::NumRow;
use egui::Ui;
use sosmc::PidGains;
use std::ops::RangeInclusive;

/// Typed gains up to this: the core takes any finite gain ≥ 0, and a bound
/// keeps the refusal hint readable ("must be in [0, 10000]").
const GAIN_MAX: f64 = 1e4;

/// `max_tilt`'s typed range: the core's (0, 1.4) rad as a closed range inside it.
pub const MAX_TILT_VALID: RangeInclusive<f64> = 0.001..=1.399;

/// One row of the table: accessible-name suffix and visible label (the
/// scenario's field name), slider range, accepted range, hover text.
type Row<'a> = (
    &'static str,
    &'a mut f64,
    RangeInclusive<f64>,
    RangeInclusive<f64>,
    &'static str,
);

/// Editor for one controller's PID gains. Returns true when something changed.
///
/// Each row's accessible name is "PID " + the field's name (`PID kp_xy`,
/// its text field `PID kp_xy value`): unique in the lab, and the same word
/// a scenario file uses.
pub fn pid_ui(ui: &mut Ui, g: &mut PidGains) -> bool {
    let g0 = 0.0..=GAIN_MAX;
    #[rustfmt::skip] // a table: one row per line
    let rows: [Row<'_>; 13] = [
        // field     value          slider        accepted     meaning and unit
        ("kp_xy",    &mut g.kp_xy,    0.0..=6.0,   g0.clone(), "position P gain (x and y), 1/s²"),
        ("ki_xy",    &mut g.ki_xy,    0.0..=2.0,   g0.clone(), "position I gain (x and y), 1/s³"),
        ("kd_xy",    &mut g.kd_xy,    0.0..=6.0,   g0.clone(), "position D gain (x and y, on the measured velocity), 1/s"),
        ("kp_z",     &mut g.kp_z,     0.0..=20.0,  g0.clone(), "altitude P gain, 1/s²"),
        ("ki_z",     &mut g.ki_z,     0.0..=5.0,   g0.clone(), "altitude I gain, 1/s³"),
        ("kd_z",     &mut g.kd_z,     0.0..=10.0,  g0.clone(), "altitude D gain (on the measured ż), 1/s"),
        ("kp_att",   &mut g.kp_att,   0.0..=200.0, g0.clone(), "roll and pitch P gain, 1/s²"),
        ("kd_att",   &mut g.kd_att,   0.0..=40.0,  g0.clone(), "roll and pitch D gain (on the measured rates), 1/s"),
        ("kp_yaw",   &mut g.kp_yaw,   0.0..=20.0,  g0.clone(), "yaw P gain, 1/s²"),
        ("kd_yaw",   &mut g.kd_yaw,   0.0..=20.0,  g0.clone(), "yaw D gain, 1/s"),
        ("max_tilt", &mut g.max_tilt, 0.05..=1.0,  MAX_TILT_VALID, "largest commanded roll or pitch, rad (in (0, 1.4))"),
        ("i_limit",  &mut g.i_limit,  0.0..=5.0,   g0.clone(), "bound on each integral of error, m·s"),
        ("i_band",   &mut g.i_band,   0.0..=0.5,   g0,         "an integral grows only while its axis is nearly still, |ė| ≤ i_band, m/s"),
    ];
    let mut changed = false;
    for (field, value, slider, valid, tip) in rows {
        let name = format!("PID {field}");
        let row = NumRow::new(&name, value)
            .label(field)
            .range(slider)
            .accept(valid)
            .tip(tip);
        changed |= ui.add(row).changed();
    }
    changed
}

#[cfg(test)]
mod tests {
    use super::*;
    use sosmc::Scenario;

    /// The ends of every typed range are accepted by the core, and just
    /// outside them the core refuses too (where it has a bound).
    #[test]
    fn typed_ranges_agree_with_the_core() {
        let ok = |f: &dyn Fn(&mut PidGains)| {
            let mut sc = Scenario::default();
            f(&mut sc.controller.pid);
            sc.validate().is_ok()
        };
        assert!(ok(&|g| g.max_tilt = *MAX_TILT_VALID.start()));
        assert!(ok(&|g| g.max_tilt = *MAX_TILT_VALID.end()));
        assert!(!ok(&|g| g.max_tilt = 0.0));
        assert!(!ok(&|g| g.max_tilt = 1.4));
        assert!(ok(&|g| g.kp_xy = 0.0));
        assert!(ok(&|g| g.kp_xy = GAIN_MAX));
        assert!(!ok(&|g| g.kp_xy = -1e-9));
    }
}
