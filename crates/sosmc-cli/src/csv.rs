//! The trajectory as CSV: one row per stored sample (every `record_every`
//! steps, plus the last state), numbers in Rust's shortest round-trip form so a
//! reader gets back exactly the simulated values.

use sosmc::Sample;
use std::io::{self, Write};
use std::path::Path;

/// The fixed leading columns; more may follow (the commanded rotor ω²).
pub const HEADER: &str = "t,phi,dphi,theta,dtheta,psi,dpsi,x,dx,y,dy,z,dz,\
u1,u2,u3,u4,s1,s2,s3,s4,x_ref,y_ref,z_ref,psi_ref";

/// Columns after [`HEADER`].
pub const EXTRA: &str = "omega_sq1,omega_sq2,omega_sq3,omega_sq4";

/// Writes the header and one line per sample.
pub fn write_to(out: &mut impl Write, samples: &[Sample]) -> io::Result<()> {
    writeln!(out, "{HEADER},{EXTRA}")?;
    let mut line = String::with_capacity(512);
    for s in samples {
        line.clear();
        line.push_str(&s.t.to_string());
        for v in
            s.x.iter()
                .chain(&s.u)
                .chain(&s.s)
                .chain(&s.r)
                .chain(&s.omega_sq)
        {
            line.push(',');
            line.push_str(&v.to_string());
        }
        line.push('\n');
        out.write_all(line.as_bytes())?;
    }
    out.flush()
}

/// Writes the CSV file at `path`.
pub fn write_file(path: &Path, samples: &[Sample]) -> io::Result<()> {
    let f = std::fs::File::create(path)?;
    write_to(&mut io::BufWriter::new(f), samples)
}

#[cfg(test)]
mod tests {
    use super::*;
    use sosmc::state::STATE_NAMES;

    #[test]
    fn header_matches_the_state_order() {
        let cols: Vec<&str> = HEADER.split(',').collect();
        assert_eq!(cols[0], "t");
        assert_eq!(&cols[1..13], &STATE_NAMES[..]);
        assert_eq!(cols.len(), 1 + 12 + 4 + 4 + 4);
    }

    #[test]
    fn rows_round_trip() {
        let s = Sample {
            t: 0.1,
            x: [1.0 / 3.0; 12],
            u: [10.791, -1e-9, 0.0, 2.0],
            s: [0.5; 4],
            r: [0.6, 0.6, 0.5, 0.5],
            omega_sq: [1.0; 4],
        };
        let mut buf = Vec::new();
        write_to(&mut buf, &[s, s]).expect("writing to memory");
        let text = String::from_utf8(buf).expect("ASCII");
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 3);
        let ncol = lines[0].split(',').count();
        let vals: Vec<f64> = lines[1]
            .split(',')
            .map(|v| v.parse().expect("a number"))
            .collect();
        assert_eq!(vals.len(), ncol);
        assert_eq!(vals[1], 1.0 / 3.0);
        assert_eq!(vals[14], -1e-9);
    }
}
