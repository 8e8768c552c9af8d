//! The study written out: Markdown blocks and figures, the same text for
//! `report.md` and (rendered) for `report.html`.

use crate::fmt::{cell, num, pole, polynomial, short};
use crate::study::{Flown, Study, Summary, designed, outcome_text};
use crate::svg::{self, BoxSeries, COLOR_A, COLOR_B, COLOR_REF, Rgb, Series};
use crate::verdict::{Findings, Scores, Verdict, verdicts};
use sosmc::Sample;
use sosmc::batch::{Cell, Status};
use sosmc::quantity;
use sosmc::state::idx;
use sosmc::table::{MetricRow, best};
use std::fmt::Write;

/// The mark after a better value, as `sosmc compare` prints it.
pub const MARK: &str = " *";

/// One piece of the report.
#[derive(Clone, Debug)]
pub enum Block {
    Md(String),
    /// An index into the figures, with its caption.
    Figure(usize, String),
}

/// A preset's (or variant's) colour: the lab's A and B for `reference` and
/// `s33` (its default comparison), distinct hues for the others.
pub fn color(name: &str) -> Rgb {
    match name {
        "reference" => COLOR_A,
        "s33" => COLOR_B,
        "table1" => Rgb(44, 160, 44),
        "eq19" => Rgb(148, 103, 189),
        "eq19-complex" => Rgb(214, 39, 40),
        "pid" => Rgb(60, 60, 60),
        _ => Rgb(23, 160, 180),
    }
}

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

pub(crate) fn scores_of(name: &str, rows: &[MetricRow], completed: bool) -> Scores {
    Scores {
        name: name.to_string(),
        values: rows
            .iter()
            .filter_map(|r| {
                // A run that stopped early is worse than any that flew.
                let s = if completed {
                    r.score()
                } else {
                    Some(f64::INFINITY)
                };
                s.map(|v| (r.key.clone(), v))
            })
            .collect(),
    }
}

/// The numbers the verdicts read, taken from the tables' own rows.
pub fn findings(s: &Study) -> Findings {
    let margins = |name: &str, equal: bool| {
        s.fair
            .margins
            .iter()
            .find(|m| m.name == name)
            .map(|m| crate::fair::margin_values(if equal { &m.equal } else { &m.own }))
            .unwrap_or_default()
    };
    let nominal = s
        .presets
        .iter()
        .map(|f| {
            let mut sc = scores_of(&f.name, &f.rows(), f.completed());
            if let Some((carried, rise)) = rise_at_10(f) {
                sc.values.insert("carried.y@10".into(), carried);
                sc.values.insert("rise.y@10".into(), rise);
            }
            sc.values.extend(margins(&f.name, false));
            sc
        })
        .collect();
    let equal_speed = s
        .fair
        .equal_speed
        .iter()
        .map(|r| {
            let mut sc = scores_of(&r.name, &r.rows, r.completed());
            sc.values.extend(margins(&r.name, true));
            sc
        })
        .collect();
    let pure_sign = s
        .fair
        .pure_sign
        .iter()
        .map(|r| scores_of(&r.name, &r.rows, r.completed()))
        .collect();
    let options = s
        .option_sets
        .iter()
        .map(|o| {
            (
                o.name.to_string(),
                o.runs
                    .iter()
                    .map(|r| scores_of(&r.name, &r.rows, r.completed()))
                    .collect(),
            )
        })
        .collect();
    let robust = s
        .robustness
        .summaries
        .iter()
        .map(|g| {
            let mut values = std::collections::BTreeMap::new();
            let failed = g.runs - g.ok;
            values.insert("diverged".to_string(), failed as f64 / g.runs.max(1) as f64);
            for st in &g.metrics {
                if let Some(v) = st.p95.score() {
                    values.insert(format!("p95.{}", st.key), v);
                }
                if let Some(v) = st.mean.score() {
                    values.insert(format!("mean.{}", st.key), v);
                }
            }
            if let Some(sens) = s.robustness.sensitivity.iter().find(|x| x.group == g.group) {
                for (k, [_, _, p95, _]) in &sens.keys {
                    values.insert(format!("p95d.{k}"), *p95);
                }
            }
            if let Some(b) = s.robustness.boundary.iter().find(|b| b.name == g.group) {
                // Inside at the largest spread the set allows: no boundary found.
                let v = if b.outside.is_some() {
                    b.inside
                } else {
                    f64::INFINITY
                };
                values.insert("boundary.spread".to_string(), v);
            }
            Scores {
                name: g.group.clone(),
                values,
            }
        })
        .collect();
    let fastest = s
        .optimum
        .fastest
        .iter()
        .map(|x| {
            let [rx, ry] = x.rmse.unwrap_or([f64::INFINITY; 2]);
            let mut values = std::collections::BTreeMap::new();
            values.insert("rmse.x".to_string(), rx);
            values.insert("rmse.y".to_string(), ry);
            if let Some(w) = x.omega0 {
                values.insert("omega0".to_string(), w);
            }
            Scores {
                name: x.name.clone(),
                values,
            }
        })
        .collect();
    let found = &s.optimum.at_speed;
    let priced = |name: &str, cost: f64| Scores {
        name: name.to_string(),
        values: [("cost".to_string(), cost)].into_iter().collect(),
    };
    let at_speed = found
        .candidates
        .iter()
        .map(|c| priced(&c.name, c.cost))
        .chain(std::iter::once(priced("optimum", found.best.cost)))
        .collect();
    Findings {
        nominal,
        options,
        robust,
        robust_set: robust_set_text(s),
        equal_speed,
        omega0: s.fair.omega0,
        pure_sign,
        fastest,
        at_speed,
        readings: crate::readings_md::readings(s),
    }
}

/// y's error carried into the t = 10 s switch (where x steps), and how far
/// the peak of that segment rises above it: the off-axis excursion without
/// the steady-state error the design brought along.
fn rise_at_10(f: &Flown) -> Option<(f64, f64)> {
    let seg = f
        .result
        .metrics
        .oscillation
        .segments
        .iter()
        .find(|s| s.axis == "y" && !s.stepped && (s.t - 10.0).abs() < 1e-9)?;
    let at = f
        .result
        .samples
        .iter()
        .find(|p| (p.t - 10.0).abs() < 1e-9)?;
    let carried = (at.r[1] - at.x[idx::Y]).abs();
    Some((carried, seg.peak - carried))
}

fn robust_set_text(s: &Study) -> String {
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

/// At most this many points per line: the samples are every 10 ms.
const MAX_POINTS: usize = 1000;

fn decimated(samples: &[Sample], f: impl Fn(&Sample) -> (f64, f64)) -> Vec<(f64, f64)> {
    let every = samples.len().div_ceil(MAX_POINTS).max(1);
    let mut v: Vec<(f64, f64)> = samples.iter().step_by(every).map(&f).collect();
    if let Some(last) = samples.last()
        && !(samples.len() - 1).is_multiple_of(every)
    {
        v.push(f(last));
    }
    v
}

fn preset_series(f: &Flown, get: impl Fn(&Sample) -> (f64, f64)) -> Series {
    Series {
        name: f.name.clone(),
        color: color(&f.name),
        width: 1.4,
        dashed: false,
        points: decimated(&f.result.samples, get),
    }
}

/// Every figure: (file name, SVG, caption).
pub fn figures(s: &Study) -> Vec<Figure> {
    let mut out = Vec::new();
    let longest = s.presets.iter().max_by_key(|f| f.result.samples.len());
    // The path seen from above (the paper's 3D figure projected on x–y).
    let mut series = Vec::new();
    if let Some(r) = longest {
        series.push(Series {
            name: "reference".to_string() + " path",
            color: COLOR_REF,
            width: 1.0,
            dashed: true,
            points: decimated(&r.result.samples, |p| (p.r[0], p.r[1])),
        });
    }
    series.extend(
        s.presets
            .iter()
            .map(|f| preset_series(f, |p| (p.x[idx::X], p.x[idx::Y]))),
    );
    out.push((
        "fig-path.svg".to_string(),
        svg::line_plot("fig-path", "path seen from above (x–y)", "x (m)", "y (m)", &series),
        "The flown paths projected on the x–y plane (the paper's 3D figure seen from above), the setpoints dashed.".to_string(),
    ));
    for q in quantity::paper() {
        let mut series = Vec::new();
        if let (Some(rf), Some(r)) = (q.setpoint, longest) {
            series.push(Series {
                name: "setpoint".into(),
                color: COLOR_REF,
                width: 1.0,
                dashed: false,
                points: decimated(&r.result.samples, |p| (p.t, p.r[rf])),
            });
        }
        series.extend(
            s.presets
                .iter()
                .map(|f| preset_series(f, |p| (p.t, q.value(p)))),
        );
        let id = format!("fig-{}", q.name);
        out.push((
            format!("{id}.svg"),
            svg::line_plot(&id, q.title, "t (s)", q.label, &series),
            format!("{}: every preset on the paper's scenario.", q.title),
        ));
    }
    for (key, title, unit) in [
        ("rmse.x", "RMSE x over the robustness set", "RMSE x (m)"),
        (
            "steady_state_error.x",
            "steady-state error x over the robustness set",
            "steady-state error x (m)",
        ),
        (
            "off_axis_excursion.y",
            "off-axis excursion y over the robustness set",
            "off-axis excursion y (m)",
        ),
    ] {
        let boxes: Vec<BoxSeries> = s
            .robustness
            .summaries
            .iter()
            .filter_map(|g| {
                let st = g.stat(key)?;
                let v = |c: Cell| c.score().unwrap_or(f64::NAN);
                Some(BoxSeries {
                    name: g.group.clone(),
                    color: color(&g.group),
                    p5: v(st.p5),
                    p50: v(st.p50),
                    p95: v(st.p95),
                    mean: v(st.mean),
                    worst: v(st.worst),
                })
            })
            .collect();
        let id = format!("fig-robust-{}", key.replace(['.', '_'], "-"));
        out.push((
            format!("{id}.svg"),
            svg::box_plot(&id, title, unit, &boxes),
            format!("{title}: p5–p95 box, median bar, mean dot, worst run triangle, over the runs that flew the whole duration."),
        ));
    }
    out
}

/// A section of docs/model.md, its headings moved one level down, or a note
/// that it is missing.
pub fn model_section(heading: &str) -> String {
    const MODEL: &str = include_str!("../../../docs/model.md");
    let start = MODEL
        .lines()
        .position(|l| l.trim_start_matches('#').trim() == heading && l.starts_with("## "));
    let Some(start) = start else {
        return format!("(docs/model.md has no section \"{heading}\".)\n");
    };
    let mut out = String::new();
    for l in MODEL.lines().skip(start + 1) {
        if l.starts_with("## ") || l.starts_with("# ") {
            break;
        }
        if l.starts_with('#') {
            out.push('#');
        }
        out.push_str(l);
        out.push('\n');
    }
    out
}

fn verdict_md(v: &Verdict) -> String {
    let mut out = format!(
        "### {}: **{}**\n\nThe paper: {}\n\n",
        capitalise(v.claim.title()),
        v.holds.text(),
        v.claim.quote()
    );
    for d in &v.designs {
        let _ = writeln!(out, "- {}", crate::verdict::design_line(d));
    }
    if let Some((h, designs)) = &v.equal_speed {
        let _ = writeln!(
            out,
            "- **At equal speed** (every design re-timed to ω0 = 2, the reference's): the claim {}.",
            h.text()
        );
        for d in designs {
            let _ = writeln!(out, "  - {}", crate::verdict::design_line(d));
        }
    }
    for a in &v.also {
        let _ = writeln!(
            out,
            "- **{}**: the claim {}{}. {}.",
            capitalise(&a.label),
            a.holds.text(),
            a.equal_speed
                .as_ref()
                .map_or(String::new(), |(h, _)| format!(
                    " (at equal speed, ω0 = 2: the claim {})",
                    h.text()
                )),
            a.what
        );
        for d in &a.designs {
            let _ = writeln!(out, "  - {}", crate::verdict::design_line(d));
        }
        if let Some((_, designs)) = &a.equal_speed {
            for d in designs {
                let _ = writeln!(out, "  - at ω0 = 2: {}", crate::verdict::design_line(d));
            }
        }
    }
    let _ = writeln!(
        out,
        "- **Condition** of the verdict above: {}.",
        v.condition
    );
    if !v.under_options.is_empty() {
        let parts: Vec<String> = v
            .under_options
            .iter()
            .map(|(n, h)| format!("{n}: {}", h.text()))
            .collect();
        let _ = writeln!(
            out,
            "- The same rule with each option of the lab on every design: {}.",
            parts.join("; ")
        );
    }
    out.push('\n');
    for n in &v.notes {
        let _ = writeln!(out, "{n}\n");
    }
    out
}

pub(crate) fn capitalise(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map(|f| f.to_uppercase().collect::<String>() + c.as_str())
        .unwrap_or_default()
}

fn setup_md(s: &Study) -> String {
    let sc = &s.base;
    let p = &sc.plant;
    let g = &sc.controller.gains;
    let mut out = String::from("## Setup\n\n");
    let _ = writeln!(
        out,
        "The paper's scenario (§4, Tables 1–3) as the lab reads it (`Scenario::default()`, \
         identical to `assets/scenarios/paper.json`).\n"
    );
    out.push_str("| plant (Table 3) | value |\n|---|---|\n");
    let _ = writeln!(out, "| m | {} kg |", short(p.m));
    let _ = writeln!(out, "| l | {} m |", short(p.l));
    let _ = writeln!(
        out,
        "| Jx, Jy, Jz | {}, {}, {} kg·m² |",
        short(p.jx),
        short(p.jy),
        short(p.jz)
    );
    let _ = writeln!(out, "| K1…K6 (drag) | {} |", p.drag.map(short).join(", "));
    let _ = writeln!(out, "| g | {} m/s² |", short(p.g));
    let _ = writeln!(out, "| b, k (rotor) | {}, {} |", short(p.b), short(p.k));
    let _ = writeln!(out, "| Ωr·Jr | {} |\n", short(p.omega_r_jr));
    out.push_str("| controller (Table 1) | value |\n|---|---|\n");
    let _ = writeln!(out, "| cz, cψ | {}, {} |", short(g.cz), short(g.cpsi));
    let _ = writeln!(out, "| ε1…ε4 | {} |", g.eps.map(short).join(", "));
    let _ = writeln!(out, "| n1…n4 | {} |", g.n.map(short).join(", "));
    let _ = writeln!(
        out,
        "| boundary layer Φ (the lab's choice) | {} |\n",
        short(g.boundary_layer)
    );
    let _ = writeln!(
        out,
        "Simulation: {} s, dt = {} s ({} steps), integrator {}, control {} over each step, \
         y–φ poles linked to x–θ's.\n",
        short(sc.duration),
        short(sc.dt),
        sc.steps(),
        format!("{:?}", sc.integrator).to_lowercase(),
        format!("{:?}", sc.control_update).to_lowercase()
    );
    out.push_str(
        "| setpoint from t (s) | x (m) | y (m) | z (m) | ψ (rad) |\n|---:|---:|---:|---:|---:|\n",
    );
    for w in &sc.reference.waypoints {
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} |",
            short(w.t),
            short(w.x),
            short(w.y),
            short(w.z),
            short(w.psi)
        );
    }
    out.push_str(
        "\n### What the paper does not state, and what the lab assumes\n\nQuoted from `docs/model.md`:\n\n",
    );
    out.push_str(&model_section(
        "What the paper does not state, and what the lab assumes",
    ));
    out
}

fn designs_md(s: &Study) -> String {
    let mut out = String::from(
        "## The designs\n\nEach preset's characteristic polynomial of the x–θ channel (y–φ the same), its roots, \
         ζ and ωn of the complex pair, the 2 % settling estimate ln 50/|Re p| of the slowest root, and the \
         surface coefficients c1…c4 (x–θ) and c5…c8 (y–φ) the controller used at t = 50 s (hover at ψ = 0.5).\n\n\
         | preset | source | polynomial | roots | ζ | ωn (rad/s) | 2 % settling (s) | c1, c2, c3, c4 | c5, c6, c7, c8 |\n\
         |---|---|---|---|---:|---:|---:|---|---|\n",
    );
    let mut all: Vec<(&Flown, String)> = s
        .presets
        .iter()
        .map(|f| {
            let src = sosmc::Preset::from_name(&f.name)
                .map(|p| p.description().to_string())
                .unwrap_or_default();
            (f, src)
        })
        .collect();
    all.push((
        &s.optimised.flown,
        format!(
            "the lab's optimiser (cost {}, {})",
            s.optimised.cost,
            region_text(&s.optimised)
        ),
    ));
    for (f, src) in all {
        let d = designed(f);
        let c = f
            .result
            .samples
            .last()
            .map(|x| x.c)
            .unwrap_or([f64::NAN; 8]);
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            f.name,
            cell(&src),
            polynomial(&d.cubic),
            d.poles.map(pole).join(", "),
            d.zeta.map_or("-".into(), num),
            d.wn.map_or("-".into(), num),
            d.settling_estimate.map_or("unstable".into(), num),
            c[..4]
                .iter()
                .map(|v| num(*v))
                .collect::<Vec<_>>()
                .join(", "),
            c[4..]
                .iter()
                .map(|v| num(*v))
                .collect::<Vec<_>>()
                .join(", "),
        );
    }
    out
}

fn poles_md(s: &Study) -> String {
    let mut out = String::from(
        "## Designed against realised poles\n\nThe whole 12-state loop linearised at hover on the last waypoint \
         (x, y, z, ψ) = (0.6, 0.6, 0.5, 0.5), as `sosmc poles` prints it: the designed poles of the x–θ \
         channel, and the realised poles of the horizontal mode (x–θ and y–φ couple at ψ ≠ 0). The design \
         ignores drag (K = 1), so the slow pole is realised slower than designed.\n\n\
         | preset | designed x–θ | realised, horizontal mode | slowest realised | ζ, ωn of it |\n\
         |---|---|---|---|---|\n",
    );
    for f in s.presets.iter().chain([&s.optimised.flown]) {
        let d = designed(f);
        let (modes, slow) = match &f.realised {
            Some(r) => {
                let horiz: Vec<sosmc::Complex> = r
                    .modes
                    .iter()
                    .filter(|m| m.name.contains("x-theta") || m.name.contains("y-phi"))
                    .flat_map(|m| m.poles.iter().copied())
                    .collect();
                let slow = horiz.iter().copied().max_by(|a, b| a.re.total_cmp(&b.re));
                (
                    horiz
                        .iter()
                        .map(|p| pole(*p))
                        .collect::<Vec<_>>()
                        .join(", "),
                    slow,
                )
            }
            None => ("(not linearised)".into(), None),
        };
        let zw = slow.map_or("-".into(), |p| {
            let (z, w) = sosmc::control::placement::zeta_wn(p);
            format!("{}, {}", num(z), num(w))
        });
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} |",
            f.name,
            d.poles.map(pole).join(", "),
            modes,
            slow.map_or("-".into(), pole),
            zw
        );
    }
    out
}

fn options_md(s: &Study) -> String {
    let mut out = String::from(
        "## The lab's options\n\nThe same scenario with one option of the lab switched on for every preset, \
         and the cascaded PID baseline (its default gains); the nominal runs first for comparison.\n\n### Nominal (no option)\n\n",
    );
    let nominal: Vec<Summary> = s.presets.iter().map(nominal_summary).collect();
    out.push_str(&key_table(&nominal.iter().collect::<Vec<_>>()));
    for o in &s.option_sets {
        let _ = write!(
            out,
            "\n### {} (`{}`)\n\n{}.\n\n",
            o.name,
            o.field,
            capitalise(o.what)
        );
        out.push_str(&key_table(&o.runs.iter().collect::<Vec<_>>()));
    }
    out.push_str("\n### The PID baseline (`controller.kind = pid`)\n\n");
    out.push_str(&key_table(&[&nominal[0], &s.pid]));
    out
}

/// `|p| ≤ 10, Re p ≤ −0.4, ζ ≥ 0.7`.
fn region_text(o: &crate::study::Optimised) -> String {
    format!(
        "poles in |p| ≤ {}, Re p ≤ −{}, ζ ≥ {}",
        short(o.max_pole),
        short(o.min_decay),
        short(o.min_zeta)
    )
}

fn optimiser_md(s: &Study) -> String {
    let o = &s.optimised;
    let d = designed(&o.flown);
    let mut out = format!(
        "## The optimiser\n\n`sosmc::optimize` (Nelder–Mead from the presets, {} evaluations, {} simulations) \
         minimising `{}` over the x–θ poles (a real pole and a complex pair, {}), y–φ linked, on the \
         nominal plant. A modest budget: this is the lab's optimum in that sense, not the paper's.\n\n\
         Best: {} (poles {}), cost {}.\n\n",
        o.found.path.len(),
        o.found.runs,
        o.cost,
        region_text(o),
        polynomial(&d.cubic),
        d.poles.map(pole).join(", "),
        num(o.found.best.cost)
    );
    for l in &o.limits {
        let _ = writeln!(
            out,
            "It sits on a limit of the region: {}. The region, not the cost alone, sets this design.\n",
            l.text()
        );
    }
    out.push_str("| design | cost |\n|---|---:|\n");
    for (p, c) in &o.found.presets {
        let _ = writeln!(out, "| {} | {} |", p.name(), num(*c));
    }
    let _ = writeln!(out, "| optimised | {} |\n", num(o.found.best.cost));
    out.push_str(&key_table(&[&nominal_summary(&o.flown)]));
    out
}

fn robustness_md(s: &Study) -> String {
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

/// A figure: (file name, SVG, caption).
pub type Figure = (String, String, String);

/// The whole report as blocks, with its figures and verdicts.
pub fn blocks(s: &Study) -> (Vec<Block>, Vec<Figure>, Vec<Verdict>) {
    let figs = figures(s);
    let f = findings(s);
    let vs = verdicts(&f);
    let mut b = Vec::new();
    let mut head = format!(
        "# Reproducing \"Second Order Sliding Mode Controller Design with Optimum Characteristic Equation for Quadrotors\"\n\n\
         Written by `sosmc reproduce` (sosmc-report {}). Every number below comes from the runs this report \
         made; each verdict is computed from these numbers by the rules in `crates/sosmc-report/src/verdict.rs` \
         (a design beats the reference on a claim when it is better on every metric of the claim, values that \
         read the same at 4 digits being level).\n\n## Verdicts\n\n",
        env!("CARGO_PKG_VERSION")
    );
    head.push_str(
        "| claim | at each design's own speed | at equal speed (ω0 = 2) | further readings (own speed / equal speed) |\n|---|---|---|---|\n",
    );
    for v in &vs {
        let also: Vec<String> = v
            .also
            .iter()
            .map(|a| {
                format!(
                    "{}: {} / {}",
                    a.label,
                    a.holds.text(),
                    a.equal_speed.as_ref().map_or("-", |(h, _)| h.text())
                )
            })
            .collect();
        let _ = writeln!(
            head,
            "| {} | {} | {} | {} |",
            v.claim.title(),
            v.holds.text(),
            v.equal_speed
                .as_ref()
                .map_or("(flown at its own speed only)", |(h, _)| h.text()),
            if also.is_empty() {
                "-".to_string()
            } else {
                also.join("; ")
            }
        );
    }
    head.push('\n');
    for v in &vs {
        head.push_str(&verdict_md(v));
    }
    b.push(Block::Md(head));
    b.push(Block::Md(setup_md(s)));
    b.push(Block::Md(designs_md(s)));
    b.push(Block::Md(
        "## Figures\n\nEvery preset on each quantity the paper plots (samples every 10 ms, drawn every 50 ms); \
         colours as in the lab: `reference` blue (the lab's A), `s33` orange (B), the setpoint grey.\n"
            .into(),
    ));
    let n_traj = quantity::paper().count() + 1;
    for (i, (_, _, cap)) in figs.iter().enumerate().take(n_traj) {
        b.push(Block::Figure(i, cap.clone()));
    }
    let flown: Vec<&Flown> = s.presets.iter().collect();
    b.push(Block::Md(format!(
        "## Metrics\n\nAs `sosmc compare --preset reference --preset table1 --preset s33 --preset eq19 --preset eq19-complex` \
         prints them (lower is better on every row).\n\n{}\n### The metrics, as defined in `docs/model.md`\n\n{}",
        metrics_table(&flown),
        model_section("Metrics")
    )));
    b.push(Block::Md(crate::fair_md::speed_md(s)));
    b.push(Block::Md(crate::readings_md::step_md(s)));
    b.push(Block::Md(crate::readings_md::offset_md(s)));
    b.push(Block::Md(crate::readings_md::section4_md(s)));
    b.push(Block::Md(crate::conditions_md::conditions_md(s, &vs)));
    b.push(Block::Md(crate::chattering::chattering_md(&s.chattering)));
    b.push(Block::Md(poles_md(s)));
    b.push(Block::Md(options_md(s)));
    b.push(Block::Md(optimiser_md(s)));
    b.push(Block::Md(robustness_md(s)));
    for (i, (_, _, cap)) in figs.iter().enumerate().skip(n_traj) {
        b.push(Block::Figure(i, cap.clone()));
    }
    (b, figs, vs)
}

/// The blocks as one Markdown file, figures as images beside it.
pub fn markdown(blocks: &[Block], figs: &[Figure]) -> String {
    let mut out = String::new();
    for b in blocks {
        match b {
            Block::Md(t) => {
                out.push_str(t);
                out.push('\n');
            }
            Block::Figure(i, cap) => {
                let name = figs.get(*i).map_or("", |f| f.0.as_str());
                let _ = write!(out, "![{}]({name})\n\n", cap.replace(['[', ']'], ""));
            }
        }
    }
    out
}

/// The blocks as one self-contained HTML page, figures inline.
pub fn html(blocks: &[Block], figs: &[Figure]) -> String {
    use pulldown_cmark::{Options, Parser, html::push_html};
    let mut out = String::from(
        "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <title>Reproducing the paper: sosmc-lab report</title>\
         <style>body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;line-height:1.45;color:#222}\
         table{border-collapse:collapse;margin:1em 0;font-size:0.9em}td,th{border:1px solid #ccc;padding:2px 6px}\
         th{background:#f2f2f2}figure{margin:1.5em 0}figcaption{font-size:0.9em;color:#555}\
         code{background:#f4f4f4;padding:0 2px}</style></head><body>\n",
    );
    for b in blocks {
        match b {
            Block::Md(t) => push_html(&mut out, Parser::new_ext(t, Options::ENABLE_TABLES)),
            Block::Figure(i, cap) => {
                if let Some((_, svg, _)) = figs.get(*i) {
                    let _ = writeln!(
                        out,
                        "<figure>{svg}<figcaption>{}</figcaption></figure>",
                        svg::escape(cap)
                    );
                }
            }
        }
    }
    out.push_str("</body></html>\n");
    out
}
