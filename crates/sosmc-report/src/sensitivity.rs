//! Robustness as sensitivity: how far each plant of the Monte Carlo set
//! moves a design's metrics from the same design's own nominal run.
//!
//! The absolute percentiles of the robustness table mix two things: how
//! well a design performs and how much a plant error changes that. A design
//! that tracks worse everywhere has a worse p95 without being any more
//! sensitive. For each run of the set, Δ = metric(draw) − metric(nominal),
//! the nominal run being the variant's own scenario on the nominal plant
//! (same noise configuration, no wind); the verdict reads the 95th
//! percentile of |Δ| over the runs that flew (`p95d.<key>`), beside the
//! share that diverged.

use sosmc::batch::{Cell, Row, Status, groups, metric_keys, quantile};

/// The metrics whose sensitivity the report states.
pub const KEYS: [&str; 5] = [
    "rmse.x",
    "rmse.y",
    "steady_state_error.x",
    "steady_state_error.y",
    "off_axis_excursion.y",
];

/// One variant's sensitivity: per key, (its nominal value, p50 |Δ|, p95 |Δ|,
/// worst |Δ|) over the runs that flew.
#[derive(Clone, Debug, PartialEq)]
pub struct GroupSensitivity {
    pub group: String,
    /// Runs that flew the whole duration (the Δ are over these).
    pub flew: usize,
    pub keys: Vec<(String, [f64; 4])>,
}

impl GroupSensitivity {
    pub fn get(&self, key: &str) -> Option<[f64; 4]> {
        self.keys.iter().find(|(k, _)| k == key).map(|(_, v)| *v)
    }
}

fn value(row: &Row, col: usize) -> Option<f64> {
    match row.metrics.get(col) {
        Some(Cell::Value(v)) if v.is_finite() => Some(*v),
        _ => None,
    }
}

/// Every variant of `rows` (in order of first appearance) against its
/// nominal run in `nominal` (matched by group name; a variant without one,
/// or whose nominal run did not fly, is left out).
pub fn of(rows: &[Row], nominal: &[Row]) -> Vec<GroupSensitivity> {
    let all = metric_keys();
    let cols: Vec<(&str, usize)> = KEYS
        .iter()
        .filter_map(|k| Some((*k, all.iter().position(|a| a == k)?)))
        .collect();
    groups(rows)
        .into_iter()
        .filter_map(|g| {
            let nom = nominal
                .iter()
                .find(|n| n.group == g && n.status == Status::Ok)?;
            let flew: Vec<&Row> = rows
                .iter()
                .filter(|r| r.group == g && r.status == Status::Ok)
                .collect();
            let keys = cols
                .iter()
                .filter_map(|(k, c)| {
                    let base = value(nom, *c)?;
                    let mut d: Vec<f64> = flew
                        .iter()
                        .filter_map(|r| value(r, *c))
                        .map(|v| (v - base).abs())
                        .collect();
                    d.sort_by(f64::total_cmp);
                    let q = |p| quantile(&d, p).unwrap_or(f64::NAN);
                    Some((k.to_string(), [base, q(0.5), q(0.95), q(1.0)]))
                })
                .collect();
            Some(GroupSensitivity {
                group: g.to_string(),
                flew: flew.len(),
                keys,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(group: &str, status: Status, rmse_x: f64) -> Row {
        let keys = metric_keys();
        let mut metrics = vec![Cell::Absent; keys.len()];
        let c = keys.iter().position(|k| k == "rmse.x").expect("rmse.x");
        metrics[c] = Cell::Value(rmse_x);
        Row {
            run: 0,
            group: group.into(),
            params: Vec::new(),
            status,
            stopped_at: None,
            reason: String::new(),
            metrics,
        }
    }

    #[test]
    fn the_deltas_are_from_the_variants_own_nominal_run() {
        let rows = [
            row("a", Status::Ok, 1.1),
            row("b", Status::Ok, 5.0),
            row("a", Status::Ok, 0.7),
            row("a", Status::Diverged, 100.0),
            row("b", Status::Ok, 5.5),
        ];
        let nominal = [row("b", Status::Ok, 5.0), row("a", Status::Ok, 1.0)];
        let s = of(&rows, &nominal);
        assert_eq!(s.len(), 2);
        assert_eq!((s[0].group.as_str(), s[0].flew), ("a", 2));
        let [base, p50, p95, worst] = s[0].get("rmse.x").expect("rmse.x");
        assert_eq!(base, 1.0);
        // |Δ| = 0.1 and 0.3; the diverged run is not among them.
        assert!(
            (worst - 0.3).abs() < 1e-12 && (p50 - 0.2).abs() < 1e-12,
            "{p50} {worst}"
        );
        assert!(p95 > p50 && p95 <= worst);
        assert_eq!(s[1].get("rmse.x").map(|v| v[3]), Some(0.5));
        // A key the rows do not measure is left out; so is a group without a nominal run.
        assert!(s[0].get("rmse.y").is_none());
        assert!(of(&rows, &nominal[..1]).iter().all(|g| g.group == "b"));
    }
}
