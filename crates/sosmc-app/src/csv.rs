//! Trajectory export as CSV: one row per stored sample, state in the core's order.

use sosmc::SimResult;

/// The header, in the order the columns are written.
pub const HEADER: &str = "t,phi,dphi,theta,dtheta,psi,dpsi,x,dx,y,dy,z,dz,u1,u2,u3,u4,s1,s2,s3,s4,x_ref,y_ref,z_ref,psi_ref";

/// The run's stored samples as CSV text (shortest round-trip float formatting).
pub fn trajectory_csv(r: &SimResult) -> String {
    use std::fmt::Write;
    let mut out = String::with_capacity(64 + r.samples.len() * 260);
    out.push_str(HEADER);
    out.push('\n');
    for s in &r.samples {
        let _ = write!(out, "{}", s.t);
        for v in s.x.iter().chain(&s.u).chain(&s.s).chain(&s.r) {
            let _ = write!(out, ",{v}");
        }
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_match_header() {
        let r = sosmc::run(&sosmc::Scenario::default()).unwrap();
        let text = trajectory_csv(&r);
        let n = HEADER.split(',').count();
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some(HEADER));
        let rows: Vec<&str> = lines.collect();
        assert_eq!(rows.len(), r.samples.len());
        for row in [rows[0], rows[rows.len() - 1]] {
            assert_eq!(row.split(',').count(), n);
            assert!(row.split(',').all(|c| c.parse::<f64>().is_ok()), "{row}");
        }
    }
}
