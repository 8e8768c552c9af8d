//! Plain-text tables and number formatting for the terminal.

#[cfg(test)]
use sosmc::{Complex, Cubic};

/// Rows of cells; the first column is left-aligned (names), the rest right-aligned (values).
#[derive(Debug, Default)]
pub struct Table {
    header: Option<Vec<String>>,
    rows: Vec<Vec<String>>,
}

impl Table {
    pub fn new() -> Self {
        Self::default()
    }

    pub fn with_header<S: Into<String>>(header: impl IntoIterator<Item = S>) -> Self {
        Self {
            header: Some(header.into_iter().map(Into::into).collect()),
            rows: Vec::new(),
        }
    }

    pub fn row<S: Into<String>>(&mut self, cells: impl IntoIterator<Item = S>) {
        self.rows.push(cells.into_iter().map(Into::into).collect());
    }

    /// The table as text, columns two spaces apart, a rule under the header.
    pub fn render(&self) -> String {
        let all = self.header.iter().chain(self.rows.iter());
        let ncol = all.clone().map(Vec::len).max().unwrap_or(0);
        let mut width = vec![0usize; ncol];
        for r in all {
            for (i, c) in r.iter().enumerate() {
                width[i] = width[i].max(c.chars().count());
            }
        }
        let line = |r: &[String]| {
            let mut s = String::new();
            for (i, c) in r.iter().enumerate() {
                let pad = width[i] - c.chars().count();
                if i == 0 {
                    s.push_str(c);
                    s.push_str(&" ".repeat(pad));
                } else {
                    s.push_str("  ");
                    s.push_str(&" ".repeat(pad));
                    s.push_str(c);
                }
            }
            s.trim_end().to_string() + "\n"
        };
        let mut out = String::new();
        if let Some(h) = &self.header {
            out.push_str(&line(h));
            let total = width.iter().sum::<usize>() + 2 * ncol.saturating_sub(1);
            out.push_str(&"-".repeat(total));
            out.push('\n');
        }
        for r in &self.rows {
            out.push_str(&line(r));
        }
        out
    }
}

/// A metric value with 4 significant digits (the core's table formatting).
pub fn num(v: f64) -> String {
    sosmc::table::number(v)
}

#[cfg(test)]
use sosmc::table::short;
pub use sosmc::table::{pole, polynomial};

/// An optional number, with the text to show when there is none.
pub fn opt(v: Option<f64>, none: &str) -> String {
    v.map_or_else(|| none.to_string(), num)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers() {
        assert_eq!(num(0.012345), "0.01235");
        assert_eq!(num(-2.5), "-2.500");
        assert_eq!(num(1234.5), "1234");
        assert_eq!(num(1.5e-5), "1.500e-5");
        assert_eq!(short(4.84), "4.84");
        assert_eq!(short(-2.0), "-2");
        assert_eq!(short(11.88), "11.88");
        assert_eq!(short(-0.0), "0");
    }

    #[test]
    fn poles_read_back() {
        assert_eq!(pole(Complex::new(-2.2, 2.2)), "-2.2+2.2j");
        assert_eq!(pole(Complex::new(-2.2, -2.2)), "-2.2-2.2j");
        let d = sosmc::Design::parse_poles(&[&pole(Complex::new(-2.2, 2.2)), "-2.2-2.2j", "-0.5"]);
        assert_eq!(d.ok(), Some(sosmc::Preset::Eq19Complex.design()));
    }

    #[test]
    fn polynomial_text() {
        let c = Cubic {
            p2: 4.9,
            p1: -11.88,
            p0: 4.84,
        };
        assert_eq!(polynomial(&c), "λ³ + 4.9λ² - 11.88λ + 4.84");
    }

    #[test]
    fn columns_align() {
        let mut t = Table::with_header(["metric", "a"]);
        t.row(["rmse", "0.1"]);
        t.row(["x", "10.25"]);
        let s = t.render();
        let lines: Vec<&str> = s.lines().collect();
        assert_eq!(lines.len(), 4);
        assert!(lines[2].ends_with("  0.1"));
        assert_eq!(lines[2].chars().count(), lines[3].chars().count());
    }
}
