//! The metrics table's rows: keys, labels, units and values, in display order.
//!
//! The CLI's `run`/`compare` tables, their JSON `best` keys and the lab's
//! A-against-B table all read these rows, so a metric has one name, one unit
//! and one rule for "better" everywhere. Every row is a score where lower is
//! better (errors, overshoot, settling, oscillation, tilt, effort, chattering,
//! ω² < 0 steps).

use crate::metrics::{AXES, Metrics};

/// Unit of each tracked axis, in the order of [`AXES`].
const AXIS_UNIT: [&str; 4] = ["m", "m", "m", "rad"];

/// What a row holds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Reading {
    Value(f64),
    /// A setpoint step that did not settle before the next one: worse than any value.
    Never,
    /// Nothing to measure (no setpoint step on this axis, no off-axis segment).
    Absent,
}

/// One line of the metrics table.
#[derive(Clone, Debug, PartialEq)]
pub struct MetricRow {
    /// Stable name, e.g. `rmse.x` (the key of `compare --json`'s `best`).
    pub key: String,
    /// The heading the lab groups rows under, e.g. `RMSE`.
    pub group: &'static str,
    /// The row's own name within its group, e.g. `x` or `peak |phi|`.
    pub name: String,
    /// Unit, empty for counts and mixed units.
    pub unit: &'static str,
    pub reading: Reading,
}

impl MetricRow {
    /// The full label with its unit, e.g. `RMSE x (m)`.
    pub fn label(&self) -> String {
        // Per-axis groups read "RMSE x"; the other rows are named in full.
        let base = if AXES.contains(&self.name.as_str()) {
            format!("{} {}", self.group, self.name)
        } else {
            self.name.clone()
        };
        if self.unit.is_empty() {
            base
        } else {
            format!("{base} ({})", self.unit)
        }
    }

    /// The number to compare, lower is better: `Never` is +∞, `Absent` is None.
    pub fn score(&self) -> Option<f64> {
        match self.reading {
            Reading::Value(v) => Some(v),
            Reading::Never => Some(f64::INFINITY),
            Reading::Absent => None,
        }
    }

    /// The value as shown: four significant digits, or `not settled` / `no step`.
    pub fn shown(&self) -> String {
        match self.reading {
            Reading::Value(v) if is_count(&self.key) => format!("{v}"),
            Reading::Value(v) => number(v),
            Reading::Never => "not settled".into(),
            Reading::Absent => "no step".into(),
        }
    }
}

/// Rows that count (steps, crossings): shown as integers.
fn is_count(key: &str) -> bool {
    key == "unrealisable_steps" || key.starts_with("crossings.")
}

/// A value with 4 significant digits, in exponent form when very small or large.
pub fn number(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e6).contains(&a) {
        return format!("{v:.3e}");
    }
    let digits = (3 - libm::floor(libm::log10(a)) as i32).max(0) as usize;
    format!("{v:.digits$}")
}

/// A coefficient or pole part as `sosmc presets` and the report print it: up to
/// 6 significant digits, trailing zeros dropped (`4.84`, `-2`, `11.88`).
pub fn short(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    let a = v.abs();
    if a != 0.0 && !(1e-4..1e7).contains(&a) {
        return format!("{v:e}");
    }
    let digits = if a == 0.0 {
        0
    } else {
        (5 - libm::floor(libm::log10(a)) as i32).max(0) as usize
    };
    let s = format!("{v:.digits$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" { "0".into() } else { s }
}

/// A pole as `--poles` reads it back: `-2`, `-2.2+2.2j`. An imaginary part
/// within 1e-9 of the real part's size (at least 1) is shown as real: a real
/// pole found numerically (a cubic's roots, an eigenvalue) carries one of
/// ~1e-13 that is rounding, not a pair.
pub fn pole(c: crate::Complex) -> String {
    if c.im.abs() <= 1e-9 * c.re.abs().max(1.0) {
        short(c.re)
    } else {
        let sign = if c.im < 0.0 { '-' } else { '+' };
        format!("{}{sign}{}j", short(c.re), short(c.im.abs()))
    }
}

/// `λ³ + p2λ² + p1λ + p0` with the signs folded in.
pub fn polynomial(c: &crate::Cubic) -> String {
    let mut s = String::from("λ³");
    for (v, pow) in [(c.p2, "λ²"), (c.p1, "λ"), (c.p0, "")] {
        let sign = if v < 0.0 { '-' } else { '+' };
        s.push_str(&format!(" {sign} {}{pow}", short(v.abs())));
    }
    s
}

/// Relative difference under which two scores count as a tie: the tables show
/// four significant digits, so values that read the same are not ranked.
pub const TIE: f64 = 5e-4;

/// Which runs hold the best (lowest) score of one row: the lowest and any within
/// [`TIE`] of it. Nobody is marked when fewer than two runs have a score (a
/// diverged run's metrics cover only part of the run: pass None for it) or when
/// all of them tie. +∞ ("never settled") is worse than any finite score.
pub fn best(scores: &[Option<f64>]) -> Vec<bool> {
    let mut marks = vec![false; scores.len()];
    let present: Vec<f64> = scores.iter().flatten().copied().collect();
    if present.len() < 2 {
        return marks;
    }
    let lo = present.iter().copied().fold(f64::INFINITY, f64::min);
    let tie = |v: f64| v == lo || (v.is_finite() && (v - lo).abs() <= TIE * v.abs().max(lo.abs()));
    if present.iter().all(|v| tie(*v)) {
        return marks;
    }
    for (m, s) in marks.iter_mut().zip(scores) {
        *m = s.is_some_and(tie);
    }
    marks
}

/// The scored rows of a run's metrics, in display order.
pub fn metric_rows(m: &Metrics) -> Vec<MetricRow> {
    let mut v = Vec::with_capacity(40);
    let mut per_axis =
        |group: &'static str, key: &str, unit: Option<&'static str>, vals: [f64; 4]| {
            for (a, x) in vals.iter().enumerate() {
                v.push(MetricRow {
                    key: format!("{key}.{}", AXES[a]),
                    group,
                    name: AXES[a].into(),
                    unit: unit.unwrap_or(AXIS_UNIT[a]),
                    reading: Reading::Value(*x),
                });
            }
        };
    per_axis("RMSE", "rmse", None, m.rmse.to_array());
    per_axis(
        "steady-state error",
        "steady_state_error",
        None,
        m.steady_state_error.to_array(),
    );
    per_axis(
        "overshoot",
        "overshoot_pct",
        Some("%"),
        m.overshoot_pct.to_array(),
    );
    for (a, s) in m.settling_time.to_array().iter().enumerate() {
        let stepped = m.steps.iter().any(|st| st.axis == AXES[a]);
        v.push(MetricRow {
            key: format!("settling_time.{}", AXES[a]),
            group: "2 % settling",
            name: AXES[a].into(),
            unit: "s",
            reading: match (s, stepped) {
                (Some(t), _) => Reading::Value(*t),
                (None, true) => Reading::Never,
                (None, false) => Reading::Absent,
            },
        });
    }
    yardstick_rows(m, &mut v);
    oscillation_rows(&m.oscillation, &mut v);
    let mut other = |key: &str, group: &'static str, name: String, unit: &'static str, x: f64| {
        v.push(MetricRow {
            key: key.into(),
            group,
            name,
            unit,
            reading: Reading::Value(x),
        });
    };
    other(
        "peak_tilt.phi",
        "tilt",
        "peak |phi|".into(),
        "rad",
        m.peak_tilt.phi,
    );
    other(
        "peak_tilt.theta",
        "tilt",
        "peak |theta|".into(),
        "rad",
        m.peak_tilt.theta,
    );
    for (i, e) in m.effort.iter().enumerate() {
        other(
            &format!("effort.u{}", i + 1),
            "effort (commanded u)",
            format!("effort ∫u{}² dt", i + 1),
            "",
            *e,
        );
    }
    other(
        "chattering.u2",
        "chattering (commanded u)",
        "chattering Σ|Δu2|".into(),
        "",
        m.chattering.u2,
    );
    other(
        "chattering.u3",
        "chattering (commanded u)",
        "chattering Σ|Δu3|".into(),
        "",
        m.chattering.u3,
    );
    for (i, e) in m.effort_applied.iter().enumerate() {
        other(
            &format!("effort_applied.u{}", i + 1),
            "effort and chattering (applied u)",
            format!("applied effort ∫u{}² dt", i + 1),
            "",
            *e,
        );
    }
    other(
        "chattering_applied.u2",
        "effort and chattering (applied u)",
        "applied chattering Σ|Δu2|".into(),
        "",
        m.chattering_applied.u2,
    );
    other(
        "chattering_applied.u3",
        "effort and chattering (applied u)",
        "applied chattering Σ|Δu3|".into(),
        "",
        m.chattering_applied.u3,
    );
    other(
        "unrealisable_steps",
        "rotors",
        "steps needing ω² < 0".into(),
        "",
        m.unrealisable_steps as f64,
    );
    v
}

/// The yardsticks' rows of the metrics table ([`crate::yardstick`]): IAE,
/// ISE, ITAE per axis, then the capped 5 % settling, which reads as its
/// capped value.
fn yardstick_rows(m: &Metrics, v: &mut Vec<MetricRow>) {
    const UNITS: [[&str; 4]; 3] = [
        ["m·s", "m·s", "m·s", "rad·s"],
        ["m²·s", "m²·s", "m²·s", "rad²·s"],
        ["m·s²", "m·s²", "m·s²", "rad·s²"],
    ];
    for (i, (group, key, vals)) in [
        ("IAE", "iae", m.iae),
        ("ISE", "ise", m.ise),
        ("ITAE", "itae", m.itae),
    ]
    .into_iter()
    .enumerate()
    {
        for (a, x) in vals.to_array().iter().enumerate() {
            v.push(MetricRow {
                key: format!("{key}.{}", AXES[a]),
                group,
                name: AXES[a].into(),
                unit: UNITS[i][a],
                reading: Reading::Value(*x),
            });
        }
    }
    for (a, s) in m.settling_5pct.to_array().iter().enumerate() {
        v.push(MetricRow {
            key: format!("settling_5pct.{}", AXES[a]),
            group: "5 % settling (capped)",
            name: AXES[a].into(),
            unit: "s",
            reading: s.map_or(Reading::Absent, Reading::Value),
        });
    }
}

/// The metrics table's rows of [`Oscillation`](crate::oscillation::Oscillation)
/// (in [`metric_rows`]'s order after settling), all lower-is-better: keys
/// `off_axis_excursion.<axis>`, `crossings.<axis>`, `decay_ratio.<axis>`; an
/// axis with nothing to measure reads [`Reading::Absent`].
fn oscillation_rows(o: &crate::oscillation::Oscillation, v: &mut Vec<MetricRow>) {
    let reading = |x: Option<f64>| x.map_or(Reading::Absent, Reading::Value);
    let groups: [(&'static str, &str, [Option<f64>; 4], bool); 3] = [
        (
            "off-axis excursion",
            "off_axis_excursion",
            o.off_axis_excursion,
            true,
        ),
        (
            "zero crossings",
            "crossings",
            o.crossings.map(|c| c.map(|n| n as f64)),
            false,
        ),
        ("decay ratio", "decay_ratio", o.decay_ratio, false),
    ];
    for (group, key, vals, united) in groups {
        for (a, x) in vals.iter().enumerate() {
            v.push(MetricRow {
                key: format!("{key}.{}", AXES[a]),
                group,
                name: AXES[a].into(),
                unit: if united { AXIS_UNIT[a] } else { "" },
                reading: reading(*x),
            });
        }
    }
}

/// Every row's key, group, name and unit, in display order, without a
/// reading (each `Absent`): what a row of a batch is read against. Built
/// once; the rows do not depend on the readings.
pub fn catalogue() -> &'static [MetricRow] {
    static ROWS: std::sync::OnceLock<Vec<MetricRow>> = std::sync::OnceLock::new();
    ROWS.get_or_init(|| {
        metric_rows(&Metrics::default())
            .into_iter()
            .map(|mut r| {
                r.reading = Reading::Absent;
                r
            })
            .collect()
    })
}

/// The row of metric `key` (`rmse.x`) in the [`catalogue`].
pub fn row_of(key: &str) -> Option<&'static MetricRow> {
    catalogue().iter().find(|r| r.key == key)
}

/// The label of metric `key` with its unit (`RMSE x (m)`).
pub fn label(key: &str) -> Option<String> {
    row_of(key).map(MetricRow::label)
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn the_catalogue_is_the_tables_rows() {
        let r = crate::run(&crate::Scenario::default()).expect("valid");
        let rows = metric_rows(&r.metrics);
        assert_eq!(catalogue().len(), rows.len());
        for (c, row) in catalogue().iter().zip(&rows) {
            assert_eq!((&c.key, c.label()), (&row.key, row.label()));
        }
        assert_eq!(label("rmse.x").as_deref(), Some("RMSE x (m)"));
        assert_eq!(label("nope"), None);
    }

    #[test]
    fn a_real_pole_found_numerically_reads_as_real() {
        use crate::Complex;
        assert_eq!(pole(Complex::new(-1.0, 1e-14)), "-1");
        assert_eq!(pole(Complex::new(-2.2, -2.2)), "-2.2-2.2j");
        assert_eq!(pole(Complex::new(-0.5, 1e-6)), "-0.5+1e-6j");
    }

    #[test]
    fn labels_keys_and_units() {
        let r = crate::run(&crate::Scenario::default()).expect("valid");
        let rows = metric_rows(&r.metrics);
        let find = |k: &str| rows.iter().find(|row| row.key == k).expect(k);
        assert_eq!(find("rmse.x").label(), "RMSE x (m)");
        assert_eq!(find("rmse.psi").label(), "RMSE psi (rad)");
        assert_eq!(find("settling_time.y").label(), "2 % settling y (s)");
        assert_eq!(find("overshoot_pct.z").unit, "%");
        assert_eq!(find("peak_tilt.theta").label(), "peak |theta| (rad)");
        assert_eq!(find("effort.u2").label(), "effort ∫u2² dt");
        assert_eq!(find("unrealisable_steps").label(), "steps needing ω² < 0");
        assert_eq!(
            find("off_axis_excursion.y").label(),
            "off-axis excursion y (m)"
        );
        assert_eq!(find("crossings.x").label(), "zero crossings x");
        assert_eq!(
            find("crossings.x").shown(),
            "0",
            "a count reads as an integer"
        );
        assert_eq!(find("decay_ratio.psi").label(), "decay ratio psi");
        assert_eq!(
            find("rmse.x").score(),
            Some(r.metrics.rmse.x),
            "a row reads its own metric"
        );
        // Unique keys.
        let mut keys: Vec<&str> = rows.iter().map(|r| r.key.as_str()).collect();
        keys.sort_unstable();
        keys.dedup();
        assert_eq!(keys.len(), rows.len());
        // z steps once (0 → 0.5 m) and settles; psi too; the paper preset's x never settles.
        assert!(matches!(find("settling_time.z").reading, Reading::Value(_)));
    }

    #[test]
    fn never_settled_and_no_step_read_apart() {
        let mut m = Metrics::default();
        m.settling_time.x = None;
        m.steps.push(crate::metrics::StepResponse {
            axis: "x".into(),
            t: 0.0,
            size: 1.0,
            overshoot_pct: 0.0,
            settling_time: None,
        });
        let rows = metric_rows(&m);
        let x = rows.iter().find(|r| r.key == "settling_time.x").expect("x");
        let y = rows.iter().find(|r| r.key == "settling_time.y").expect("y");
        assert_eq!(x.reading, Reading::Never);
        assert_eq!(x.shown(), "not settled");
        assert_eq!(x.score(), Some(f64::INFINITY));
        assert_eq!(y.reading, Reading::Absent);
        assert_eq!(y.shown(), "no step");
        assert_eq!(y.score(), None);
    }

    #[test]
    fn smaller_wins_never_loses_and_close_values_tie() {
        assert_eq!(best(&[Some(1.0), Some(2.0)]), [true, false]);
        assert_eq!(best(&[Some(3.0), Some(2.0)]), [false, true]);
        assert_eq!(best(&[Some(2.0), Some(2.0)]), [false, false]);
        // 9.396e-6 against 9.397e-6 reads the same in the table: no winner.
        assert_eq!(best(&[Some(9.396e-6), Some(9.397e-6)]), [false, false]);
        assert_eq!(best(&[Some(7.5), Some(f64::INFINITY)]), [true, false]);
        assert_eq!(
            best(&[Some(f64::INFINITY), Some(f64::INFINITY)]),
            [false, false]
        );
        // One score alone is not a comparison.
        assert_eq!(best(&[None, Some(2.0)]), [false, false]);
        // Three runs: the two within the tie of the lowest are both marked.
        assert_eq!(
            best(&[Some(1.0), Some(1.0002), Some(3.0)]),
            [true, true, false]
        );
    }

    #[test]
    fn numbers_read_with_four_digits() {
        assert_eq!(number(0.125_34), "0.1253");
        assert_eq!(number(87.21), "87.21");
        assert_eq!(number(1234.6), "1235");
        assert_eq!(number(1e-5), "1.000e-5");
        assert_eq!(number(2.5e300), "2.500e300");
        assert_eq!(number(0.0), "0");
    }
}
