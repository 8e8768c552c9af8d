//! The numbers the verdicts read ([`Findings`]), taken from the study's own
//! table rows, so a verdict judges exactly what the report prints.
//!
//! Owns the gathering; imports the study, `verdict`'s types, `tables` and the
//! readings.

use crate::robustness_md::robust_set_text;
use crate::study::{Flown, Study};
use crate::verdict::{Findings, Scores};
use sosmc::state::idx;
use sosmc::table::MetricRow;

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
    let robust = robust_scores(s);
    let (fastest, at_speed) = optimum_scores(s);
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

/// Each robustness variant's scores: the share that diverged, the p95 and
/// mean of each metric, the sensitivity's p95 |Δ| and the stability boundary.
fn robust_scores(s: &Study) -> Vec<Scores> {
    s.robustness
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
        .collect()
}

/// The optimum's scores: each shape's RMSE at its fastest ω0, and the cost of
/// each candidate at the reference's speed beside the optimum's.
fn optimum_scores(s: &Study) -> (Vec<Scores>, Vec<Scores>) {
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
    (fastest, at_speed)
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
