//! Trajectory export as CSV: the core's columns and rows ([`sosmc::csv`]), the
//! same file the CLI writes.

use sosmc::SimResult;

/// The run's stored samples as CSV text.
pub fn trajectory_csv(r: &SimResult) -> String {
    sosmc::csv::to_string(&r.samples)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_row_per_sample_under_the_core_header() {
        let r = sosmc::run(&sosmc::Scenario::default()).expect("the paper's scenario is valid");
        let text = trajectory_csv(&r);
        let header = sosmc::csv::header();
        let n = header.split(',').count();
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some(header.as_str()));
        assert!(
            header.contains("omega_sq1") && header.contains("c8") && header.contains("u4_applied")
        );
        let rows: Vec<&str> = lines.collect();
        assert_eq!(rows.len(), r.samples.len());
        for row in [rows[0], rows[rows.len() - 1]] {
            assert_eq!(row.split(',').count(), n);
            assert!(row.split(',').all(|c| c.parse::<f64>().is_ok()), "{row}");
        }
    }
}
