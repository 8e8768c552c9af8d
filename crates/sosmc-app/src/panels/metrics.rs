//! The metrics table: A beside B, the better (smaller) value of each row marked.

use super::{fmt_num, good_color, side_color};
use crate::lab::{Lab, Side};
use egui::{Grid, RichText, Ui};
use sosmc::Metrics;

/// Reads one number of a run's metrics; None means "never" (e.g. not settled).
type Getter = Box<dyn Fn(&Metrics) -> Option<f64>>;

/// One table row: a label, a unit and a way to read the number (None = "never").
struct Row {
    label: String,
    unit: &'static str,
    get: Getter,
}

fn rows() -> Vec<(&'static str, Vec<Row>)> {
    let axes = ["x", "y", "z", "ψ"];
    let per_axis = |f: fn(&Metrics) -> [f64; 4], unit: &'static str| -> Vec<Row> {
        (0..4)
            .map(|i| Row {
                label: axes[i].to_string(),
                unit: if i == 3 { "rad" } else { unit },
                get: Box::new(move |m: &Metrics| Some(f(m)[i])),
            })
            .collect()
    };
    let settling: Vec<Row> = (0..4)
        .map(|i| Row {
            label: axes[i].to_string(),
            unit: "s",
            get: Box::new(move |m: &Metrics| m.settling_time.to_array()[i]),
        })
        .collect();
    let overshoot: Vec<Row> = (0..4)
        .map(|i| Row {
            label: axes[i].to_string(),
            unit: "%",
            get: Box::new(move |m: &Metrics| Some(m.overshoot_pct.to_array()[i])),
        })
        .collect();
    let mut other = vec![
        Row {
            label: "peak |φ|".into(),
            unit: "rad",
            get: Box::new(|m: &Metrics| Some(m.peak_tilt.phi)),
        },
        Row {
            label: "peak |θ|".into(),
            unit: "rad",
            get: Box::new(|m: &Metrics| Some(m.peak_tilt.theta)),
        },
    ];
    for i in 0..4 {
        other.push(Row {
            label: format!("effort ∫u{}²", i + 1),
            unit: "",
            get: Box::new(move |m: &Metrics| Some(m.effort[i])),
        });
    }
    other.push(Row {
        label: "chattering u2".into(),
        unit: "",
        get: Box::new(|m: &Metrics| Some(m.chattering.u2)),
    });
    other.push(Row {
        label: "chattering u3".into(),
        unit: "",
        get: Box::new(|m: &Metrics| Some(m.chattering.u3)),
    });
    other.push(Row {
        label: "ω² < 0 steps".into(),
        unit: "",
        get: Box::new(|m: &Metrics| Some(m.unrealisable_steps as f64)),
    });
    vec![
        ("RMSE", per_axis(|m| m.rmse.to_array(), "m")),
        (
            "steady-state error",
            per_axis(|m| m.steady_state_error.to_array(), "m"),
        ),
        ("overshoot", overshoot),
        ("2% settling", settling),
        ("tilt, effort, chattering", other),
    ]
}

/// Relative difference under which two values count as a tie (the table shows
/// four significant digits; the CLI's compare uses the same rule).
const TIE: f64 = 5e-4;

/// Which of two values is better: smaller wins, a missing value ("never") loses,
/// values within [`TIE`] of each other are a tie.
pub fn better(a: Option<f64>, b: Option<f64>) -> Option<Side> {
    match (a, b) {
        (Some(x), Some(y)) if (x - y).abs() <= TIE * x.abs().max(y.abs()) => None,
        (Some(x), Some(y)) if x < y => Some(Side::A),
        (Some(x), Some(y)) if y < x => Some(Side::B),
        (Some(_), None) => Some(Side::A),
        (None, Some(_)) => Some(Side::B),
        _ => None,
    }
}

fn cell(ui: &mut Ui, v: Option<f64>, best: bool, diverged: bool) {
    let text = match v {
        Some(x) if x.abs() >= 1e4 || (x != 0.0 && x.abs() < 1e-3) => format!("{x:.3e}"),
        Some(x) => fmt_num(x, 4),
        None => "never".into(),
    };
    let mut t = RichText::new(text).monospace();
    if best {
        t = t.strong().color(good_color(ui));
    }
    if diverged {
        t = t.italics();
    }
    let r = ui.label(t);
    if best {
        r.on_hover_text("better of A and B");
    }
}

/// The table. Metrics of a diverged run cover the run up to the divergence (shown in italics).
pub fn metrics_ui(ui: &mut Ui, lab: &Lab) -> egui::Response {
    let m = [lab.result(Side::A), lab.result(Side::B)];
    let div = m.map(|r| r.is_some_and(|r| r.outcome.is_diverged()));
    ui.scope(|ui| {
        Grid::new("metrics_grid")
            .striped(true)
            .num_columns(4)
            .spacing([10.0, 2.0])
            .show(ui, |ui| {
                ui.label("");
                for side in Side::BOTH {
                    ui.label(RichText::new(side.name()).strong().color(side_color(side)));
                }
                ui.label("");
                ui.end_row();
                for (group, rows) in rows() {
                    ui.label(RichText::new(group).strong());
                    ui.end_row();
                    for row in rows {
                        ui.label(format!("  {}", row.label));
                        let va = m[0].and_then(|r| (row.get)(&r.metrics));
                        let vb = m[1].and_then(|r| (row.get)(&r.metrics));
                        let best = better(va, vb);
                        cell(ui, va, best == Some(Side::A), div[0]);
                        cell(ui, vb, best == Some(Side::B), div[1]);
                        ui.label(RichText::new(row.unit).small().weak());
                        ui.end_row();
                    }
                }
            });
    })
    .response
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn smaller_wins_and_never_loses() {
        assert_eq!(better(Some(1.0), Some(2.0)), Some(Side::A));
        assert_eq!(better(Some(3.0), Some(2.0)), Some(Side::B));
        assert_eq!(better(Some(2.0), Some(2.0)), None);
        // 9.396e-6 against 9.397e-6 reads the same in the table: no winner.
        assert_eq!(better(Some(9.396e-6), Some(9.397e-6)), None);
        assert_eq!(better(None, Some(2.0)), Some(Side::B));
        assert_eq!(better(None, None), None);
    }
}
