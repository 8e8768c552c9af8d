//! What the Robustness view draws that the core's summary does not hold: the
//! quartiles of a box plot and the per-run points, read from the rows.
//!
//! The core's [`sosmc::batch::summarise`] gives p5/p50/p95; a box also needs
//! p25 and p75. They are computed here from the same rows by the same rule
//! (numpy's linear interpolation), so the box's median and whiskers are the
//! table's p50, p5 and p95 exactly.

use sosmc::batch::{Cell, Row, Status};

/// The metrics the view shows as box plots, in order.
pub const KEY_METRICS: [&str; 7] = [
    "rmse.x",
    "rmse.y",
    "steady_state_error.x",
    "peak_tilt.phi",
    "peak_tilt.theta",
    "chattering.u2",
    "settling_time.x",
];

/// The core's quantile rule (numpy's default), so the boxes match the table.
pub use sosmc::batch::quantile;

/// The finite values of metric column `col` over the runs of `group` that
/// flew the whole duration, sorted, and how many of them never settled.
pub fn flown_values(rows: &[Row], group: &str, col: usize) -> (Vec<f64>, usize) {
    let mut never = 0;
    let mut v: Vec<f64> = Vec::new();
    for r in rows
        .iter()
        .filter(|r| r.group == group && r.status == Status::Ok)
    {
        match r.metrics.get(col) {
            Some(Cell::Value(x)) if x.is_finite() => v.push(*x),
            Some(Cell::Value(x)) if *x == f64::INFINITY => never += 1,
            Some(Cell::Never) => never += 1,
            _ => {}
        }
    }
    v.sort_by(f64::total_cmp);
    (v, never)
}

/// One side's box for one metric: whiskers at p5 and p95, box p25–p75.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoxStats {
    pub p5: f64,
    pub p25: f64,
    pub p50: f64,
    pub p75: f64,
    pub p95: f64,
    /// Runs with a number.
    pub n: usize,
    /// Runs that never settled (not in the box: they have no number).
    pub never: usize,
}

/// The box of metric column `col` for `group`, None when no run has a number.
pub fn box_stats(rows: &[Row], group: &str, col: usize) -> Option<BoxStats> {
    let (v, never) = flown_values(rows, group, col);
    let q = |p| quantile(&v, p);
    Some(BoxStats {
        p5: q(0.05)?,
        p25: q(0.25)?,
        p50: q(0.5)?,
        p75: q(0.75)?,
        p95: q(0.95)?,
        n: v.len(),
        never,
    })
}

/// A metric's value as the tables show it.
pub fn cell_text(c: Cell) -> String {
    match c {
        Cell::Value(v) => sosmc::table::number(v),
        Cell::Never => "never".into(),
        Cell::Absent => "–".into(),
    }
}

/// The label of a metric key with its unit (`RMSE x (m)`), the key itself if unknown.
pub fn metric_label(key: &str) -> String {
    sosmc::table::label(key).unwrap_or_else(|| key.to_string())
}

/// The rows in the per-run list's order: diverged and refused runs first
/// (the worst outcome), then by the metric, worst first; runs without a value last.
pub fn worst_first(rows: &[Row], col: usize) -> Vec<usize> {
    let rank = |r: &Row| -> (u8, f64) {
        match r.status {
            Status::Diverged | Status::Invalid | Status::Unstable => (0, 0.0),
            Status::Ok => match r.metrics.get(col).and_then(|c| c.score()) {
                Some(v) if !v.is_nan() => (1, -v),
                _ => (2, 0.0),
            },
        }
    };
    let mut order: Vec<usize> = (0..rows.len()).collect();
    order.sort_by(|&i, &j| {
        let (a, b) = (rank(&rows[i]), rank(&rows[j]));
        a.0.cmp(&b.0)
            .then(a.1.total_cmp(&b.1))
            .then(rows[i].run.cmp(&rows[j].run))
    });
    order
}

#[cfg(test)]
mod tests {
    use super::*;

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
    fn boxes_match_numpy_and_leave_out_diverged_and_never() {
        let mut rows: Vec<Row> = [1.0, 2.0, 3.0, 4.0, 10.0]
            .iter()
            .enumerate()
            .map(|(i, v)| row(i, "A", Status::Ok, Cell::Value(*v)))
            .collect();
        rows.push(row(5, "A", Status::Diverged, Cell::Value(1e9)));
        rows.push(row(6, "A", Status::Ok, Cell::Never));
        rows.push(row(7, "B", Status::Ok, Cell::Value(7.0)));
        let b = box_stats(&rows, "A", 0).expect("a box");
        // numpy.percentile([1,2,3,4,10], [5,25,50,75,95]) = [1.2, 2, 3, 4, 8.8]
        assert!((b.p5 - 1.2).abs() < 1e-12);
        assert_eq!((b.p25, b.p50, b.p75), (2.0, 3.0, 4.0));
        assert!((b.p95 - 8.8).abs() < 1e-12);
        assert_eq!((b.n, b.never), (5, 1));
        assert_eq!(box_stats(&rows, "C", 0), None);
        assert_eq!(box_stats(&rows, "A", 3), None, "no such column");
    }

    #[test]
    fn labels_come_from_the_core() {
        assert_eq!(metric_label("rmse.x"), "RMSE x (m)");
        assert_eq!(metric_label("no.such"), "no.such");
    }
}
