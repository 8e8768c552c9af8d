//! The report's robustness section: the Monte Carlo set's distributions, the
//! sensitivity to the plant and each design's stability boundary.
//!
//! Owns that section's text and the set's description; imports the study and
//! `fmt`.

use crate::fmt::{cell, num, short};
use crate::study::Study;
use sosmc::batch::Cell;
use std::fmt::Write;

pub(crate) fn robust_set_text(s: &Study) -> String {
    let o = &s.options;
    let mut t = format!(
        "{} plants, mass, Jx, Jy, Jz and the six drag coefficients each scaled by a factor uniform within ±{} % \
         (seed {}), the controller keeping the nominal model",
        o.draws,
        short(o.spread_pct),
        o.seed
    );
    if o.wind > 0.0 {
        let _ = write!(
            t,
            ", a constant horizontal wind force drawn over the disc of radius {} N",
            short(o.wind)
        );
    }
    if o.noise {
        let n = crate::study::Options::noise_config();
        let _ = write!(
            t,
            ", measurement noise σ = {} rad, {} rad/s, {} m, {} m/s with a noise seed per plant",
            short(n.sigma_angle),
            short(n.sigma_rate),
            short(n.sigma_position),
            short(n.sigma_velocity)
        );
    }
    t
}

pub(crate) fn robustness_md(s: &Study) -> String {
    let mut out = format!(
        "## Robustness\n\nA Monte Carlo set: {}. Every variant flies every plant (`sosmc::montecarlo`, run on \
         all cores natively). Distributions over the runs that flew the whole duration; `diverged` counts \
         the rest.\n\n| variant | runs | ok | diverged |",
        robust_set_text(s)
    );
    let keys = [
        "rmse.x",
        "rmse.y",
        "steady_state_error.x",
        "steady_state_error.y",
        "off_axis_excursion.y",
    ];
    for k in keys {
        let _ = write!(out, " {k} mean / p50 / p95 / worst |");
    }
    out.push_str("\n|---|---:|---:|---:|");
    out.push_str(&"---:|".repeat(keys.len()));
    out.push('\n');
    for g in &s.robustness.summaries {
        let _ = write!(
            out,
            "| {} | {} | {} | {} |",
            g.group,
            g.runs,
            g.ok,
            g.runs - g.ok
        );
        for k in keys {
            let txt = g.stat(k).map_or("-".to_string(), |st| {
                [st.mean, st.p50, st.p95, st.worst]
                    .map(|c| match c {
                        Cell::Value(v) => num(v),
                        Cell::Never => "never".into(),
                        Cell::Absent => "-".into(),
                    })
                    .join(" / ")
            });
            let _ = write!(out, " {txt} |");
        }
        out.push('\n');
    }
    out.push_str(&sensitivity_md(s));
    out.push_str(&boundary_md(s));
    out
}

/// Each preset's stability boundary.
fn boundary_md(s: &Study) -> String {
    use crate::boundary::{DRAWS, SEED, STEPS, TOLERANCE};
    let mut out = format!(
        "\n### Stability boundary\n\nThe largest spread s of mass, Jx, Jy, Jz and the six drag coefficients \
         (each factor 1 + s·u with the same u ∈ [−1, 1] per plant at every s: {DRAWS} plants, seed {SEED}, \
         no wind, no noise) at which every plant flies the whole run with RMSE x and y at most {TOLERANCE} × \
         the design's own on the nominal plant; a bisection of {STEPS} steps after a first test at ±{} %.\n\n\
         | design | nominal RMSE x, y (m) | inside up to | outside from | what broke the spec there |\n\
         |---|---:|---:|---:|---|\n",
        short(sosmc::montecarlo::MAX_SPREAD_PCT)
    );
    for b in &s.robustness.boundary {
        let _ = writeln!(
            out,
            "| {} | {}, {} | ±{} % | {} | {} |",
            b.name,
            num(b.nominal[0]),
            num(b.nominal[1]),
            num(b.inside),
            b.outside
                .map_or("(none up to the largest)".into(), |o| format!(
                    "±{} %",
                    num(o)
                )),
            cell(&b.why)
        );
    }
    out
}

/// The robustness set as sensitivity: |Δ| from each variant's nominal run.
fn sensitivity_md(s: &Study) -> String {
    let mut out = String::from(
        "\n### Sensitivity\n\nHow far the plants move each variant from its own run on the nominal plant (the \
         set's scenario, no wind): |Δ| = |metric(plant) − metric(nominal)| over the runs that flew, \
         median / 95th percentile / worst, beside the nominal value. This, not the absolute percentiles \
         above, is what the robustness verdict reads.\n\n| variant | flew |",
    );
    for k in crate::sensitivity::KEYS {
        let _ = write!(out, " {k}: nominal, \\|Δ\\| p50 / p95 / worst |");
    }
    out.push_str("\n|---|---:|");
    out.push_str(&"---:|".repeat(crate::sensitivity::KEYS.len()));
    out.push('\n');
    for g in &s.robustness.sensitivity {
        let _ = write!(out, "| {} | {} |", g.group, g.flew);
        for k in crate::sensitivity::KEYS {
            let txt = g.get(k).map_or("-".to_string(), |[b, p50, p95, w]| {
                format!("{}: {} / {} / {}", num(b), num(p50), num(p95), num(w))
            });
            let _ = write!(out, " {txt} |");
        }
        out.push('\n');
    }
    out
}
