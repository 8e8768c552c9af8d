//! The report's Markdown tables of metrics: the full table as `sosmc compare`
//! prints it, the README's, and the few key metrics of batch runs.
//!
//! Owns the table layouts; imports the core's metric rows (`sosmc::table`), the
//! study's runs and `fmt`.

use crate::fmt::cell;
use crate::study::{Flown, Summary, outcome_text};
use sosmc::batch::Status;
use sosmc::table::{MetricRow, best};
use std::fmt::Write;

/// The mark after a better value, as `sosmc compare` prints it.
pub const MARK: &str = " *";

/// The rows of the tables that show a few metrics, with their short headings.
pub const KEY_METRICS: [(&str, &str); 10] = [
    ("rmse.x", "RMSE x (m)"),
    ("rmse.y", "RMSE y (m)"),
    ("steady_state_error.x", "steady x (m)"),
    ("steady_state_error.y", "steady y (m)"),
    ("settling_time.x", "2 % settling x (s)"),
    ("off_axis_excursion.x", "off-axis x (m)"),
    ("off_axis_excursion.y", "off-axis y (m)"),
    ("peak_tilt.theta", "peak θ (rad)"),
    ("chattering.u2", "Σ|Δu2|"),
    ("unrealisable_steps", "ω² < 0 steps"),
];

pub(crate) fn row_of<'a>(rows: &'a [MetricRow], key: &str) -> Option<&'a MetricRow> {
    rows.iter().find(|r| r.key == key)
}

/// The full metrics table as `sosmc compare` prints it for the presets:
/// the same labels, the same digits, the same ` *` after the better values
/// among the runs that completed.
pub fn metrics_table(flown: &[&Flown]) -> String {
    let rows: Vec<Vec<MetricRow>> = flown.iter().map(|f| f.rows()).collect();
    let completed: Vec<bool> = flown.iter().map(|f| f.completed()).collect();
    let mut out = String::from("| metric |");
    for f in flown {
        let _ = write!(out, " {} |", cell(&f.name));
    }
    out.push_str("\n|---|");
    out.push_str(&"---:|".repeat(flown.len()));
    out.push_str("\n| outcome |");
    for f in flown {
        let short = match &f.result.outcome {
            sosmc::Outcome::Completed => "completed".to_string(),
            sosmc::Outcome::Diverged { t, .. } => format!("DIVERGED at {t:.3} s"),
        };
        let _ = write!(out, " {short} |");
    }
    out.push('\n');
    let nrow = rows.first().map_or(0, Vec::len);
    for i in 0..nrow {
        let scores: Vec<Option<f64>> = rows
            .iter()
            .zip(&completed)
            .map(|(r, ok)| r.get(i).and_then(|m| m.score()).filter(|_| *ok))
            .collect();
        let marks = best(&scores);
        let _ = write!(out, "| {} |", cell(&rows[0][i].label()));
        for (r, m) in rows.iter().zip(marks) {
            let shown = r.get(i).map_or(String::new(), |m| m.shown());
            let _ = write!(out, " {}{} |", cell(&shown), if m { MARK } else { "" });
        }
        out.push('\n');
    }
    out.push_str("\n\\* the better (lower) value among the runs that completed, as `sosmc compare` marks it\n");
    out
}

/// The README's table: a few metrics, x / y in one cell, the better value bold.
pub fn readme_table(flown: &[&Flown]) -> String {
    let lines: [(&str, &str, &str); 8] = [
        ("RMSE x / y (m)", "rmse.x", "rmse.y"),
        (
            "steady-state error x / y (m), mean of the 1 s before each switch",
            "steady_state_error.x",
            "steady_state_error.y",
        ),
        (
            "2 % settling x / y (s), worst step",
            "settling_time.x",
            "settling_time.y",
        ),
        (
            "off-axis excursion x / y (m), peak \\|e\\| while another axis steps",
            "off_axis_excursion.x",
            "off_axis_excursion.y",
        ),
        (
            "zero crossings of the error x / y, after the steps",
            "crossings.x",
            "crossings.y",
        ),
        (
            "peak \\|φ\\| / \\|θ\\| (rad)",
            "peak_tilt.phi",
            "peak_tilt.theta",
        ),
        (
            "chattering Σ\\|Δu2\\| / Σ\\|Δu3\\|",
            "chattering.u2",
            "chattering.u3",
        ),
        ("steps (of 1 ms) needing ω² < 0", "unrealisable_steps", ""),
    ];
    let rows: Vec<Vec<MetricRow>> = flown.iter().map(|f| f.rows()).collect();
    let completed: Vec<bool> = flown.iter().map(|f| f.completed()).collect();
    let mut out = String::from("| metric |");
    for f in flown {
        let _ = write!(out, " {} |", f.name);
    }
    out.push_str("\n|---|");
    out.push_str(&"---|".repeat(flown.len()));
    out.push('\n');
    for (label, a, b) in lines {
        let keys: Vec<&str> = [a, b].into_iter().filter(|k| !k.is_empty()).collect();
        let marks: Vec<Vec<bool>> = keys
            .iter()
            .map(|k| {
                let scores: Vec<Option<f64>> = rows
                    .iter()
                    .zip(&completed)
                    .map(|(r, ok)| row_of(r, k).and_then(|m| m.score()).filter(|_| *ok))
                    .collect();
                best(&scores)
            })
            .collect();
        let _ = write!(out, "| {label} |");
        for (j, r) in rows.iter().enumerate() {
            let parts: Vec<String> = keys
                .iter()
                .enumerate()
                .map(|(ki, k)| {
                    let shown = row_of(r, k).map_or(String::new(), |m| m.shown());
                    if marks[ki][j] {
                        format!("**{shown}**")
                    } else {
                        shown
                    }
                })
                .collect();
            let _ = write!(out, " {} |", parts.join(" / "));
        }
        out.push('\n');
    }
    out
}

/// A few metrics of batch runs, one row per run.
pub(crate) fn key_table(runs: &[&Summary]) -> String {
    let mut out = String::from("| run |");
    for (_, h) in KEY_METRICS {
        let _ = write!(out, " {} |", cell(h));
    }
    out.push_str("\n|---|");
    out.push_str(&"---:|".repeat(KEY_METRICS.len()));
    out.push('\n');
    for r in runs {
        let _ = write!(out, "| {} |", r.name);
        if r.status != Status::Ok {
            let _ = write!(out, " {}: {} |", r.status.name(), cell(&r.reason));
            out.push_str(&" |".repeat(KEY_METRICS.len() - 1));
            out.push('\n');
            continue;
        }
        for (k, _) in KEY_METRICS {
            let shown = row_of(&r.rows, k).map_or(String::new(), |m| m.shown());
            let _ = write!(out, " {} |", cell(&shown));
        }
        out.push('\n');
    }
    out
}

pub(crate) fn nominal_summary(f: &Flown) -> Summary {
    Summary {
        name: f.name.clone(),
        status: if f.completed() {
            Status::Ok
        } else {
            Status::Diverged
        },
        reason: outcome_text(&f.result.outcome),
        rows: f.rows(),
    }
}
