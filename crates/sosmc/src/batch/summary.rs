//! The distribution of each metric over a batch's runs, per group.
//!
//! Only runs that flew the whole duration enter a distribution: a diverged
//! run's metrics cover a shorter flight and are not comparable. They are
//! counted instead. Every metric is lower-is-better, so the worst is the
//! maximum; a step that never settled counts as +∞ in the percentiles and the
//! worst, and is counted apart from the mean (which is over the numbers only).

use super::{Cell, Row, Status};
use serde::{Deserialize, Serialize};

/// One metric's distribution.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Stat {
    pub key: String,
    /// Runs with a number for this metric.
    pub n: usize,
    /// Runs where the step never settled.
    pub never: usize,
    pub mean: Cell,
    pub p5: Cell,
    pub p50: Cell,
    pub p95: Cell,
    pub worst: Cell,
}

/// One group's (a variant's) runs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GroupSummary {
    pub group: String,
    pub runs: usize,
    pub ok: usize,
    pub diverged: usize,
    pub invalid: usize,
    /// Runs whose designed polynomial is not Hurwitz (flown, not summarised).
    pub unstable: usize,
    pub metrics: Vec<Stat>,
}

impl GroupSummary {
    pub fn stat(&self, key: &str) -> Option<&Stat> {
        self.metrics.iter().find(|s| s.key == key)
    }
}

/// The p-quantile (0 ≤ p ≤ 1) of sorted values by linear interpolation
/// between the closest ranks: h = (n − 1)·p, q = v⌊h⌋ + (h − ⌊h⌋)(v⌈h⌉ − v⌊h⌋)
/// (numpy's default, so a reader checking with numpy gets the same numbers).
/// +∞ values are allowed: a quantile that reaches one is +∞.
pub fn quantile(sorted: &[f64], p: f64) -> Option<f64> {
    let n = sorted.len();
    if n == 0 {
        return None;
    }
    let h = (n - 1) as f64 * p;
    let lo = libm::floor(h) as usize;
    let hi = (lo + 1).min(n - 1);
    let frac = h - lo as f64;
    let (a, b) = (sorted[lo], sorted[hi]);
    Some(if frac == 0.0 || a == b {
        a
    } else {
        a + frac * (b - a)
    })
}

fn cell(v: Option<f64>) -> Cell {
    match v {
        Some(x) if x == f64::INFINITY => Cell::Never,
        Some(x) => Cell::Value(x),
        None => Cell::Absent,
    }
}

/// The rows' group names, in order of first appearance.
pub fn groups(rows: &[Row]) -> Vec<&str> {
    let mut out: Vec<&str> = Vec::new();
    for r in rows {
        if !out.contains(&r.group.as_str()) {
            out.push(&r.group);
        }
    }
    out
}

/// Summaries per group, groups in order of first appearance, metrics in the
/// order of `keys`. Depends only on the rows' values and order.
pub fn summarise(rows: &[Row], keys: &[String]) -> Vec<GroupSummary> {
    groups(rows)
        .into_iter()
        .map(|g| {
            let mine: Vec<&Row> = rows.iter().filter(|r| r.group == g).collect();
            let count = |s: Status| mine.iter().filter(|r| r.status == s).count();
            let flown: Vec<&&Row> = mine.iter().filter(|r| r.status == Status::Ok).collect();
            let metrics = keys
                .iter()
                .enumerate()
                .map(|(i, key)| {
                    let mut scores: Vec<f64> = flown
                        .iter()
                        .filter_map(|r| r.metrics.get(i).and_then(|c| c.score()))
                        .filter(|v| !v.is_nan())
                        .collect();
                    scores.sort_by(f64::total_cmp);
                    let finite: Vec<f64> =
                        scores.iter().copied().filter(|v| v.is_finite()).collect();
                    let mean = (!finite.is_empty())
                        .then(|| finite.iter().sum::<f64>() / finite.len() as f64);
                    Stat {
                        key: key.clone(),
                        n: finite.len(),
                        never: scores.len() - finite.len(),
                        mean: cell(mean),
                        p5: cell(quantile(&scores, 0.05)),
                        p50: cell(quantile(&scores, 0.5)),
                        p95: cell(quantile(&scores, 0.95)),
                        worst: cell(scores.last().copied()),
                    }
                })
                .collect();
            GroupSummary {
                group: g.to_string(),
                runs: mine.len(),
                ok: count(Status::Ok),
                diverged: count(Status::Diverged),
                invalid: count(Status::Invalid),
                unstable: count(Status::Unstable),
                metrics,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn quantiles_interpolate_like_numpy() {
        let v = [1.0, 2.0, 3.0, 4.0, 10.0];
        // numpy.percentile([1,2,3,4,10], [5,50,95]) = [1.2, 3.0, 8.8]
        assert!((quantile(&v, 0.05).unwrap() - 1.2).abs() < 1e-12);
        assert_eq!(quantile(&v, 0.5), Some(3.0));
        assert!((quantile(&v, 0.95).unwrap() - 8.8).abs() < 1e-12);
        assert_eq!(quantile(&[], 0.5), None);
        assert_eq!(quantile(&[7.0], 0.95), Some(7.0));
        assert_eq!(quantile(&[1.0, f64::INFINITY], 0.95), Some(f64::INFINITY));
        assert_eq!(quantile(&[1.0, f64::INFINITY], 0.0), Some(1.0));
    }

    fn row(run: usize, group: &str, status: Status, v: Cell) -> Row {
        Row {
            run,
            group: group.into(),
            params: vec![],
            status,
            stopped_at: None,
            reason: String::new(),
            metrics: vec![v],
        }
    }

    #[test]
    fn diverged_runs_are_counted_not_summarised() {
        let rows = [
            row(0, "A", Status::Ok, Cell::Value(1.0)),
            row(1, "B", Status::Ok, Cell::Value(5.0)),
            row(2, "A", Status::Diverged, Cell::Value(100.0)),
            row(3, "B", Status::Ok, Cell::Never),
            row(4, "A", Status::Ok, Cell::Value(3.0)),
        ];
        let s = summarise(&rows, &["m".into()]);
        assert_eq!(s.len(), 2);
        assert_eq!(
            (s[0].group.as_str(), s[0].runs, s[0].ok, s[0].diverged),
            ("A", 3, 2, 1)
        );
        let a = &s[0].metrics[0];
        assert_eq!(
            (a.n, a.mean, a.worst),
            (2, Cell::Value(2.0), Cell::Value(3.0))
        );
        let b = &s[1].metrics[0];
        assert_eq!(
            (b.n, b.never, b.mean, b.worst),
            (1, 1, Cell::Value(5.0), Cell::Never)
        );
        assert_eq!(
            (b.p50, b.p5),
            (Cell::Never, Cell::Never),
            "numpy: percentile([5, inf], 5) = inf"
        );
    }
}
