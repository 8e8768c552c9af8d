//! What a run reports, in the two forms the commands print: labelled metric
//! rows (for the tables of `run` and `compare`) and a JSON object.
//!
//! Every number comes from [`sosmc::SimResult`]; this file only names and orders them.

use crate::table::{pole, polynomial};
use serde_json::{Value, json};
use sosmc::table::metric_rows;
use sosmc::{ChannelDesign, ControllerKind, Outcome, Scenario, SimResult};

/// Channel names, in the order of `SimResult::design`.
pub const CHANNELS: [&str; 2] = ["x–θ", "y–φ"];
/// Their JSON keys.
const CHANNEL_KEYS: [&str; 2] = ["x_theta", "y_phi"];

/// One line of a metrics table.
#[derive(Clone, Debug)]
pub struct Row {
    /// Stable name, e.g. `rmse.x` (also the key of `compare --json`'s `best`).
    pub key: String,
    /// What the table shows on the left, with the unit.
    pub label: String,
    /// The value as shown.
    pub shown: String,
    /// The value to compare, lower is better; `None` for rows that are not a score.
    pub score: Option<f64>,
}

fn text(key: &str, label: &str, shown: String) -> Row {
    Row {
        key: key.into(),
        label: label.into(),
        shown,
        score: None,
    }
}

/// `completed`, or `diverged at t = … s (step …): reason`.
pub fn outcome_text(o: &Outcome) -> String {
    match o {
        Outcome::Completed => "completed".into(),
        Outcome::Diverged { t, step, reason } => {
            format!("diverged at t = {t:.3} s (step {step}): {reason}")
        }
    }
}

/// `completed` or `diverged at … s`, short enough for a table cell.
pub fn outcome_short(o: &Outcome) -> String {
    match o {
        Outcome::Completed => "completed".into(),
        Outcome::Diverged { t, .. } => format!("DIVERGED at {t:.3} s"),
    }
}

/// The three poles, comma-separated, as `--poles` reads them.
pub fn poles_text(d: &ChannelDesign) -> String {
    d.poles.map(pole).join(", ")
}

/// ω0 = p0^(1/3), or `-` when p0 ≤ 0 (no speed: not Hurwitz).
pub fn speed_text(c: &sosmc::Cubic) -> String {
    let w = sosmc::control::shape::omega0(c);
    if w.is_finite() {
        crate::table::num(w)
    } else {
        "-".into()
    }
}

/// The normalised shape μ³ + a2 μ² + a1 μ + 1 (μ = λ/ω0), with the names of
/// the known shapes it matches in brackets.
pub fn shape_text(c: &sosmc::Cubic) -> String {
    sosmc::control::shape::shape_text(c, crate::table::num, "").unwrap_or_else(|| "-".into())
}

/// The design's speed and shape as JSON: `omega0` and `shape` {a2, a1, names}
/// (null when p0 ≤ 0).
pub fn speed_shape_json(c: &sosmc::Cubic) -> (Value, Value) {
    let w = sosmc::control::shape::omega0(c);
    if !w.is_finite() {
        return (Value::Null, Value::Null);
    }
    let [a2, a1] = sosmc::control::shape::shape_of(c);
    (
        json!(w),
        json!({"a2": a2, "a1": a1, "names": sosmc::control::shape::names_of(c)}),
    )
}

/// What a SOSMC-only row reads under another controller.
const NOT_FLOWN: &str = "— (PID)";

/// The metric rows of a run flown by the controller `kind`, in display order.
/// The sliding surfaces' polynomial rows belong to the SOSMC: under the PID
/// baseline they read "— (PID)", so that a comparison's rows still line up.
pub fn rows(r: &SimResult, kind: ControllerKind) -> Vec<Row> {
    let m = &r.metrics;
    let mut v = vec![text("outcome", "outcome", outcome_short(&r.outcome))];
    let sosmc = kind.has_surfaces();
    for (i, d) in r.design.iter().enumerate() {
        v.push(text(
            &format!("design.{}", CHANNEL_KEYS[i]),
            &format!("{} polynomial", CHANNELS[i]),
            if sosmc {
                polynomial(&d.cubic)
            } else {
                NOT_FLOWN.into()
            },
        ));
        v.push(text(
            &format!("omega0.{}", CHANNEL_KEYS[i]),
            &format!("{} speed ω0", CHANNELS[i]),
            if sosmc {
                format!("{} rad/s", speed_text(&d.cubic))
            } else {
                NOT_FLOWN.into()
            },
        ));
        v.push(text(
            &format!("shape.{}", CHANNEL_KEYS[i]),
            &format!("{} shape", CHANNELS[i]),
            if sosmc {
                shape_text(&d.cubic)
            } else {
                NOT_FLOWN.into()
            },
        ));
        v.push(text(
            &format!("hurwitz.{}", CHANNEL_KEYS[i]),
            &format!("{} Hurwitz", CHANNELS[i]),
            match (sosmc, d.hurwitz) {
                (false, _) => NOT_FLOWN,
                (true, true) => "yes",
                (true, false) => "NO (unstable)",
            }
            .into(),
        ));
    }
    v.extend(metric_rows(m).into_iter().map(|row| Row {
        label: row.label(),
        shown: row.shown(),
        score: row.score(),
        key: row.key,
    }));
    v.push(text("steps", "steps integrated", r.steps.to_string()));
    if let Some(c) = r.checksum {
        v.push(text("checksum", "checksum (FNV-1a)", checksum_hex(c)));
    }
    v
}

/// The checksum as 16 lowercase hex digits.
pub fn checksum_hex(c: u64) -> String {
    format!("{c:016x}")
}

fn design_json(d: &ChannelDesign) -> Value {
    let (omega0, shape) = speed_shape_json(&d.cubic);
    json!({
        "omega0": omega0,
        "shape": shape,
        "polynomial": polynomial(&d.cubic),
        "cubic": d.cubic,
        "poles": d.poles.map(pole),
        "hurwitz": d.hurwitz,
        "zeta": d.zeta,
        "wn": d.wn,
        "settling_estimate": d.settling_estimate,
    })
}

/// One run as a JSON object: `rmse` and `steady_state_error` at the top (m, rad),
/// then the whole metrics, the outcome, the designs, and the checksum if asked for.
pub fn json(sc: &Scenario, r: &SimResult, label: Option<&str>) -> Value {
    let mut o = json!({
        "scenario": sc.name,
        "duration": sc.duration,
        "dt": sc.dt,
        "integrator": sc.integrator,
        "boundary_layer": sc.controller.gains.boundary_layer,
        "outcome": r.outcome,
        "diverged": r.outcome.is_diverged(),
        "rmse": r.metrics.rmse,
        "steady_state_error": r.metrics.steady_state_error,
        "metrics": r.metrics,
        "design": {
            "x_theta": design_json(&r.design[0]),
            "y_phi": design_json(&r.design[1]),
        },
        "steps": r.steps,
        "samples": r.samples.len(),
    });
    if let Some(map) = o.as_object_mut() {
        if let Some(l) = label {
            map.insert("label".into(), Value::from(l));
        }
        if let Some(c) = r.checksum {
            map.insert("checksum".into(), Value::from(checksum_hex(c)));
        }
        if let Some(e) = &r.estimation {
            map.insert(
                "estimation".into(),
                serde_json::to_value(e).unwrap_or_default(),
            );
        }
    }
    o
}

/// Warning lines for designs on the sliding surfaces (SOSMC, super-twisting) that are not Hurwitz (allowed, but unstable).
pub fn stability_warnings(r: &SimResult, kind: ControllerKind) -> Vec<String> {
    if !kind.has_surfaces() {
        // The PID baseline has no sliding surface: the design does not fly.
        return Vec::new();
    }
    r.design
        .iter()
        .enumerate()
        .filter(|(_, d)| !d.hurwitz)
        .map(|(i, d)| {
            format!(
                "warning: the {} design {} (poles {}) is not Hurwitz: the surface is unstable",
                CHANNELS[i],
                polynomial(&d.cubic),
                poles_text(d)
            )
        })
        .collect()
}
