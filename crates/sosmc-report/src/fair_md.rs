//! The report's section "Speed and shape": every preset at its own speed and
//! at the reference's, and the prototype shapes at that speed, on the
//! yardsticks and margins the fair verdicts read.

use crate::fair::margin_values;
use crate::fmt::{cell, num, short};
use crate::study::{Study, Summary};
use crate::tables::{nominal_summary, row_of};
use sosmc::batch::Status;
use sosmc::control::shape;
use sosmc::margins::Margins;
use std::fmt::Write;

/// The metrics of the table, by key, with their headings.
const COLUMNS: [(&str, &str); 6] = [
    ("iae.x", "IAE x (m·s)"),
    ("itae.x", "ITAE x (m·s²)"),
    ("overshoot_pct.x", "overshoot x (%)"),
    ("settling_5pct.x", "5 % settling x (s)"),
    ("peak_tilt.theta", "peak θ (rad)"),
    ("chattering.u2", "chattering u2"),
];

fn row(out: &mut String, what: &str, d: &sosmc::Design, r: &Summary, m: &Result<Margins, String>) {
    let c = d.cubic();
    let [a2, a1] = shape::shape_of(&c);
    let names = shape::names_of(&c);
    let _ = write!(
        out,
        "| {} | {} | {}, {}{} |",
        cell(what),
        num(shape::omega0(&c)),
        num(a2),
        num(a1),
        if names.is_empty() {
            String::new()
        } else {
            format!(" ({})", names.join(", "))
        }
    );
    if r.status != Status::Ok {
        let _ = write!(out, " {}: {} |", r.status.name(), cell(&r.reason));
        out.push_str(&" |".repeat(COLUMNS.len() + 1));
        out.push('\n');
        return;
    }
    for (k, _) in COLUMNS {
        let shown = row_of(&r.rows, k).map_or(String::new(), |m| m.shown());
        let _ = write!(out, " {} |", cell(&shown));
    }
    let mv = margin_values(m);
    let margin = match m {
        Ok(Margins::Unstable { .. }) => "unstable".to_string(),
        Err(e) => cell(e),
        Ok(Margins::Stable { .. }) => match (mv.get("margin.delay.x"), mv.get("margin.phase.x")) {
            (Some(d), Some(p)) => format!(
                "{} ms, {}°",
                if d.is_finite() {
                    num(1e3 * d)
                } else {
                    "∞".into()
                },
                if p.is_finite() { num(*p) } else { "∞".into() }
            ),
            _ => "-".into(),
        },
    };
    let _ = writeln!(out, " {margin} |");
}

/// The section's Markdown.
pub fn speed_md(s: &Study) -> String {
    let f = &s.fair;
    let mut out = format!(
        "## Speed and shape\n\nA design's speed is ω0 = p0^(1/3) and its shape the polynomial of μ = λ/ω0, \
         μ³ + a2μ² + a1μ + 1. The reference (λ + 2)³ has ω0 = {}; held steps and RMSE reward speed, so each \
         preset is flown again re-timed to that speed (every pole times ω0_ref/ω0, its shape kept) and set \
         beside the prototype shapes at the same speed: Butterworth, Bessel, the standard ITAE form, and this \
         loop's own ITAE- and IAE-optimal shapes (derived on the linear on-surface loop, docs/model.md). The \
         margins are those of the x–θ channel of the linearised loop, broken at its actuator input: the delay \
         margin and the phase margin.\n\n| design | ω0 | shape a2, a1 |",
        short(f.omega0)
    );
    for (_, h) in COLUMNS {
        let _ = write!(out, " {} |", cell(h));
    }
    out.push_str(" margins x–θ (delay, phase) |\n|---|---:|---|");
    out.push_str(&"---:|".repeat(COLUMNS.len() + 1));
    out.push('\n');
    for flown in &s.presets {
        let Some(dm) = f.margins.iter().find(|m| m.name == flown.name) else {
            continue;
        };
        let d = flown.scenario.controller.placement.x_theta;
        row(
            &mut out,
            &format!("{} (own speed)", flown.name),
            &d,
            &nominal_summary(flown),
            &dm.own,
        );
    }
    for (r, dm) in f.equal_speed.iter().zip(&f.margins) {
        let Ok(p) = sosmc::Preset::from_name(&r.name) else {
            continue;
        };
        let Ok(d) = shape::retime(&p.design(), f.omega0) else {
            continue;
        };
        row(
            &mut out,
            &format!("{} at ω0 = {}", r.name, short(f.omega0)),
            &d,
            r,
            &dm.equal,
        );
    }
    for (r, m) in &f.prototypes {
        let Ok(d) = shape::ShapeName::from_name(&r.name).and_then(|n| n.at(f.omega0)) else {
            continue;
        };
        row(
            &mut out,
            &format!("`{}` at ω0 = {}", r.name, short(f.omega0)),
            &d,
            r,
            m,
        );
    }
    out.push_str(
        "\nThe verdicts above state each claim at both speeds; the table's metrics are those of the paper's \
         scenario (x column; y behaves alike).\n",
    );
    out
}
