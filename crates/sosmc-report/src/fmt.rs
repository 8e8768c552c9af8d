//! Number formatting of the report: metric values exactly as `sosmc compare`
//! shows them ([`sosmc::table::number`], 4 significant digits), poles and
//! coefficients as `sosmc presets` shows them (up to 6 significant digits,
//! trailing zeros dropped), so a reader can check one against the other.

/// A metric value, 4 significant digits (the CLI's and the lab's tables).
pub fn num(v: f64) -> String {
    sosmc::table::number(v)
}

pub use sosmc::table::{polynomial, short};

/// A pole as `--poles` reads it: `-2`, `-2.2+2.2j` (a numerically real
/// pole's imaginary part of ~1e-13 shown as real): the core's one formatter.
pub use sosmc::table::pole;

/// Markdown table cell text: `|` would end the cell.
pub fn cell(s: &str) -> String {
    s.replace('|', "\\|")
}

/// `s` with its first letter upper-case (a sentence that starts with a name).
pub fn capitalise(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map(|f| f.to_uppercase().collect::<String>() + c.as_str())
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;
    use sosmc::Complex;

    #[test]
    fn as_the_cli_prints_them() {
        assert_eq!(short(4.84), "4.84");
        assert_eq!(short(-2.0), "-2");
        assert_eq!(short(-0.0), "0");
        assert_eq!(pole(Complex::new(-2.2, -2.2)), "-2.2-2.2j");
        assert_eq!(pole(Complex::new(-1.0, 1e-14)), "-1");
        let c = sosmc::Preset::Eq19Complex.design().cubic();
        assert_eq!(polynomial(&c), "λ³ + 4.9λ² + 11.88λ + 4.84");
        assert_eq!(num(0.001465), "0.001465");
    }
}
