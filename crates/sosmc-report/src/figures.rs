//! The report's figures: every preset's path seen from above and each quantity
//! the paper plots (the core's [`sosmc::quantity`] catalogue, as the lab's plots
//! draw it) against time, and the robustness set's box plots.
//!
//! Owns the figures' series, colours and captions; imports `svg` (the drawing),
//! the study and the core's samples.

use crate::study::{Flown, Study};
use crate::svg::{self, BoxSeries, COLOR_A, COLOR_B, COLOR_REF, Rgb, Series};
use sosmc::Sample;
use sosmc::batch::Cell;
use sosmc::quantity;
use sosmc::state::idx;

/// A figure: (file name, SVG, caption).
pub type Figure = (String, String, String);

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

/// How many of [`figures`] come first and show the trajectory: the path and
/// one per quantity the paper plots.
pub(crate) fn trajectory_figures() -> usize {
    quantity::paper().count() + 1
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
