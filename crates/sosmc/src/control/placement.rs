//! Pole placement for the under-actuated channels: the "characteristic equation".
//!
//! On s3 = 0 and for small angles the x–θ channel is the third-order system
//! (e_x, ė_x, θ) with ë_x = −gx·θ, gx = u1·cφ·cψ/m, and c3·θ̇ = c1·ė_x + c2·e_x − c4·θ.
//! Eliminating θ gives the characteristic polynomial
//!
//! ```text
//! λ³ + (c4/c3) λ² + (gx·c1/c3) λ + gx·c2/c3
//! ```
//!
//! so for the desired monic polynomial λ³ + p2 λ² + p1 λ + p0 and c3 = 1:
//! c4 = p2, c1 = p1/gx, c2 = p0/gx. The y–φ channel is the same with
//! gy = −u1·cψ/m (c7 = 1, c8 = p2, c5 = p1/gy, c6 = p0/gy, negative).
//!
//! With drag a9 = −K4/m ≠ 0 the realised polynomial is really
//! λ³ + (c4/c3 − a9) λ² + (gx·c1/c3 − a9·c4/c3) λ + gx·c2/c3; the drag-aware
//! option places c4 = c3(p2 + a9), c1 = c3(p1 + a9·p2 + a9²)/gx instead.

use crate::complex::Complex;
use serde::{Deserialize, Serialize};

/// How one channel's three poles are specified.
///
/// Read from JSON as one of `{"real_poles": [..]}`, `{"real_and_pair": {..}}`,
/// `{"coefficients": {..}}`, or a speed and a shape `{"shape": NAME | {"a2",
/// "a1"}, "omega0": W}` ([`super::shape`]), which is resolved as it is read;
/// written in the first three forms only.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(
    rename_all = "snake_case",
    deny_unknown_fields,
    try_from = "DesignRepr"
)]
pub enum Design {
    /// Three real poles.
    RealPoles([f64; 3]),
    /// One real pole and a complex-conjugate pair re ± im·j.
    RealAndPair { real: f64, re: f64, im: f64 },
    /// The monic cubic's coefficients λ³ + p2 λ² + p1 λ + p0.
    Coefficients { p2: f64, p1: f64, p0: f64 },
}

/// The JSON forms of a [`Design`], all optional so that exactly one can be
/// required with a message naming them all.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct DesignRepr {
    real_poles: Option<[f64; 3]>,
    real_and_pair: Option<PairRepr>,
    coefficients: Option<CoefRepr>,
    shape: Option<super::shape::Shape>,
    omega0: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CoefRepr {
    p2: f64,
    p1: f64,
    p0: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PairRepr {
    real: f64,
    re: f64,
    im: f64,
}

impl TryFrom<DesignRepr> for Design {
    type Error = String;
    fn try_from(r: DesignRepr) -> Result<Design, String> {
        const FORMS: &str = "a design is one of {\"real_poles\": [..]}, {\"real_and_pair\": \
             {\"real\", \"re\", \"im\"}}, {\"coefficients\": {\"p2\", \"p1\", \"p0\"}} or \
             {\"shape\": NAME | {\"a2\", \"a1\"}, \"omega0\": W}";
        let given = usize::from(r.real_poles.is_some())
            + usize::from(r.real_and_pair.is_some())
            + usize::from(r.coefficients.is_some())
            + usize::from(r.shape.is_some() || r.omega0.is_some());
        if given != 1 {
            return Err(format!("{FORMS}; got {given} of them"));
        }
        if let Some(p) = r.real_poles {
            return Ok(Design::RealPoles(p));
        }
        if let Some(p) = r.real_and_pair {
            return Ok(Design::RealAndPair {
                real: p.real,
                re: p.re,
                im: p.im,
            });
        }
        if let Some(c) = r.coefficients {
            return Ok(Design::Coefficients {
                p2: c.p2,
                p1: c.p1,
                p0: c.p0,
            });
        }
        match (r.shape, r.omega0) {
            (Some(shape), Some(omega0)) => super::shape::ShapedDesign { shape, omega0 }.design(),
            (Some(_), None) => {
                Err("a shape needs its speed: add \"omega0\": W (rad/s, > 0)".into())
            }
            _ => Err("omega0 needs a shape: add \"shape\": NAME or {\"a2\", \"a1\"}".into()),
        }
    }
}

impl Default for Design {
    fn default() -> Self {
        Preset::Reference.design()
    }
}

/// Monic cubic λ³ + p2 λ² + p1 λ + p0.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Cubic {
    pub p2: f64,
    pub p1: f64,
    pub p0: f64,
}

impl Design {
    /// The monic polynomial with these poles:
    /// (λ−r1)(λ−r2)(λ−r3), or (λ−r)(λ² − 2aλ + a² + b²) for r and a ± bj.
    pub fn cubic(&self) -> Cubic {
        match *self {
            Design::RealPoles([r1, r2, r3]) => Cubic {
                p2: -(r1 + r2 + r3),
                p1: r1 * r2 + r1 * r3 + r2 * r3,
                p0: -r1 * r2 * r3,
            },
            Design::RealAndPair {
                real: r,
                re: a,
                im: b,
            } => {
                let q = a * a + b * b;
                Cubic {
                    p2: -2.0 * a - r,
                    p1: q + 2.0 * a * r,
                    p0: -r * q,
                }
            }
            Design::Coefficients { p2, p1, p0 } => Cubic { p2, p1, p0 },
        }
    }

    /// The three poles (computed from the coefficients when given those).
    pub fn poles(&self) -> [Complex; 3] {
        match *self {
            Design::RealPoles(r) => r.map(Complex::real),
            Design::RealAndPair { real, re, im } => [
                Complex::real(real),
                Complex::new(re, im.abs()),
                Complex::new(re, -im.abs()),
            ],
            Design::Coefficients { .. } => self.cubic().roots(),
        }
    }

    /// All numbers finite?
    pub fn is_finite(&self) -> bool {
        match *self {
            Design::RealPoles(r) => r.iter().all(|v| v.is_finite()),
            Design::RealAndPair { real, re, im } => {
                real.is_finite() && re.is_finite() && im.is_finite()
            }
            Design::Coefficients { p2, p1, p0 } => {
                p2.is_finite() && p1.is_finite() && p0.is_finite()
            }
        }
    }

    /// Parses three poles written as `-2`, `-2.2+2.2j`, `-2.2-2.2j` (i or j).
    /// Complex poles must come as a conjugate pair.
    pub fn parse_poles(items: &[&str]) -> Result<Design, String> {
        if items.len() != 3 {
            return Err(format!("expected 3 poles, got {}", items.len()));
        }
        let mut ps = Vec::with_capacity(3);
        for s in items {
            ps.push(parse_complex(s)?);
        }
        let reals: Vec<f64> = ps.iter().filter(|p| p.im == 0.0).map(|p| p.re).collect();
        match reals.len() {
            3 => Ok(Design::RealPoles([reals[0], reals[1], reals[2]])),
            1 => {
                let cx: Vec<Complex> = ps.iter().copied().filter(|p| p.im != 0.0).collect();
                let (a, b) = (cx[0], cx[1]);
                let tol = 1e-9 * (1.0 + a.abs());
                if (a.re - b.re).abs() > tol || (a.im + b.im).abs() > tol {
                    return Err(format!(
                        "complex poles must be a conjugate pair, got {a} and {b}"
                    ));
                }
                Ok(Design::RealAndPair {
                    real: reals[0],
                    re: a.re,
                    im: a.im.abs(),
                })
            }
            _ => Err("complex poles must be a conjugate pair with one real pole".into()),
        }
    }
}

/// Parses `-2.2`, `-2.2+2.2j`, `-2.2-2.2i`, `2.2j`.
pub fn parse_complex(s: &str) -> Result<Complex, String> {
    let t = s.trim();
    let bad = || format!("`{s}` is not a pole (write -2, or -2.2+2.2j)");
    if t.is_empty() {
        return Err(bad());
    }
    let ok = |v: f64| if v.is_finite() { Ok(v) } else { Err(bad()) };
    if let Some(body) = t.strip_suffix(['j', 'i']) {
        // Split at the last + or - that is not a leading sign or an exponent sign.
        let bytes = body.as_bytes();
        let mut split = None;
        for i in (1..bytes.len()).rev() {
            if (bytes[i] == b'+' || bytes[i] == b'-') && !matches!(bytes[i - 1], b'e' | b'E') {
                split = Some(i);
                break;
            }
        }
        let (re, im) = match split {
            Some(i) => (&body[..i], &body[i..]),
            None => ("0", body),
        };
        let im = match im {
            "+" | "" => "1",
            "-" => "-1",
            x => x,
        };
        let re: f64 = re.trim().parse().map_err(|_| bad())?;
        let im: f64 = im.trim().parse().map_err(|_| bad())?;
        Ok(Complex::new(ok(re)?, ok(im)?))
    } else {
        let re: f64 = t.parse().map_err(|_| bad())?;
        Ok(Complex::real(ok(re)?))
    }
}

impl Cubic {
    /// Routh–Hurwitz for a monic cubic: all roots in the open left half-plane
    /// iff p2 > 0, p0 > 0 and p2·p1 > p0.
    pub fn is_hurwitz(&self) -> bool {
        self.p2 > 0.0 && self.p0 > 0.0 && self.p2 * self.p1 > self.p0
    }

    pub fn eval(&self, l: Complex) -> Complex {
        // Horner: ((λ + p2)λ + p1)λ + p0
        ((l + Complex::real(self.p2)) * l + Complex::real(self.p1)) * l + Complex::real(self.p0)
    }

    /// The three roots: one real root by Newton from a safe bracket start,
    /// then the quadratic left after deflation. Conjugate pairs come last,
    /// positive imaginary part first.
    pub fn roots(&self) -> [Complex; 3] {
        let (p2, p1, p0) = (self.p2, self.p1, self.p0);
        let f = |x: f64| ((x + p2) * x + p1) * x + p0;
        let df = |x: f64| (3.0 * x + 2.0 * p2) * x + p1;
        // Cauchy bound: every root satisfies |x| ≤ 1 + max|p|.
        let bound = 1.0 + p2.abs().max(p1.abs()).max(p0.abs());
        // Bisection on [−bound, bound] (f(−bound) ≤ 0 ≤ f(bound)), then Newton polish.
        let (mut lo, mut hi) = (-bound, bound);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if f(mid) > 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
            if hi - lo <= 1e-15 * (1.0 + mid.abs()) {
                break;
            }
        }
        let mut r = 0.5 * (lo + hi);
        for _ in 0..3 {
            let d = df(r);
            if d != 0.0 {
                let n = r - f(r) / d;
                if f(n).abs() < f(r).abs() {
                    r = n;
                }
            }
        }
        // Deflate: λ³ + p2λ² + p1λ + p0 = (λ − r)(λ² + bλ + c)
        let b = p2 + r;
        let c = p1 + r * b;
        let disc = b * b - 4.0 * c;
        if disc >= 0.0 {
            let sq = libm::sqrt(disc);
            // Stable quadratic formula.
            let q = -0.5 * (b + if b >= 0.0 { sq } else { -sq });
            let (x1, x2) = if q != 0.0 { (q, c / q) } else { (0.0, -b) };
            let mut v = [r, x1, x2];
            v.sort_by(|a, b| b.total_cmp(a));
            v.map(Complex::real)
        } else {
            let im = 0.5 * libm::sqrt(-disc);
            [
                Complex::real(r),
                Complex::new(-0.5 * b, im),
                Complex::new(-0.5 * b, -im),
            ]
        }
    }
}

/// Damping ratio ζ and natural frequency ωn of a complex pole re ± im·j.
pub fn zeta_wn(p: Complex) -> (f64, f64) {
    let wn = p.abs();
    (if wn > 0.0 { -p.re / wn } else { 0.0 }, wn)
}

/// A 2 % settling-time estimate from the dominant (slowest) pole: ln(50)/|Re p|.
/// None when some pole is not strictly in the left half-plane.
pub fn settling_estimate(poles: &[Complex; 3]) -> Option<f64> {
    let slowest = poles.iter().map(|p| p.re).fold(f64::NEG_INFINITY, f64::max);
    (slowest < 0.0).then(|| libm::log(50.0) / -slowest)
}

/// Sliding-surface coefficients of one channel: `[c1, c2, c3, c4]` for x–θ
/// (or `[c5, c6, c7, c8]` for y–φ), for the current input gain `g` (gx or gy).
///
/// `drag` is the channel's a9 (or a10) when drag-aware placement is on, else 0.
#[inline]
pub fn channel_coefficients(p: &Cubic, g: f64, drag: f64) -> [f64; 4] {
    channel_coefficients_inv(p, 1.0 / g, drag)
}

/// The rate coefficient c3 (and c7) of every channel: the surfaces are scaled
/// so that it is 1. A constant, so the law's divisions by it fold away.
pub const SURFACE_C3: f64 = 1.0;

/// [`channel_coefficients`] given 1/g instead of g.
#[inline]
pub fn channel_coefficients_inv(p: &Cubic, inv_g: f64, drag: f64) -> [f64; 4] {
    let c3 = SURFACE_C3;
    let c4 = c3 * (p.p2 + drag);
    let c1 = c3 * (p.p1 + drag * p.p2 + drag * drag) * inv_g;
    let c2 = c3 * p.p0 * inv_g;
    [c1, c2, c3, c4]
}

/// The presets shipped with the lab, spelled as the CLI and scenario files spell them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Preset {
    /// The reference study, as the lab reads it: (λ+2)³ = λ³ + 6λ² + 12λ + 8
    /// (the paper does not print that study's polynomial).
    #[serde(rename = "reference")]
    Reference,
    /// The coefficients printed in the paper's Table 1: 6, 12, 5.
    #[serde(rename = "table1")]
    Table1,
    /// The coefficients derived in §3.3: 5, 12, 5.
    #[serde(rename = "s33")]
    S33,
    /// Eq. 19 as printed: poles −2.2, −2.2, −0.5.
    #[serde(rename = "eq19")]
    Eq19,
    /// Eq. 19, complex reading (the lab's inference): −2.2 ± 2.2j, −0.5
    /// (λ³ + 4.9λ² + 11.88λ + 4.84, which rounds to §3.3's 5, 12, 5).
    #[serde(rename = "eq19-complex")]
    Eq19Complex,
}

impl Preset {
    pub const ALL: [Preset; 5] = [
        Preset::Reference,
        Preset::Table1,
        Preset::S33,
        Preset::Eq19,
        Preset::Eq19Complex,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Preset::Reference => "reference",
            Preset::Table1 => "table1",
            Preset::S33 => "s33",
            Preset::Eq19 => "eq19",
            Preset::Eq19Complex => "eq19-complex",
        }
    }

    pub fn description(self) -> &'static str {
        match self {
            Preset::Reference => "reference study, triple pole at -2",
            Preset::Table1 => "paper Table 1 coefficients (6, 12, 5)",
            Preset::S33 => "paper section 3.3 coefficients (5, 12, 5)",
            Preset::Eq19 => "paper eq. 19 as printed (-2.2, -2.2, -0.5)",
            Preset::Eq19Complex => "paper eq. 19, complex reading (-2.2 +/- 2.2j, -0.5)",
        }
    }

    pub fn from_name(s: &str) -> Result<Preset, String> {
        Preset::ALL
            .into_iter()
            .find(|p| p.name() == s)
            .ok_or_else(|| {
                let names: Vec<&str> = Preset::ALL.iter().map(|p| p.name()).collect();
                format!("unknown preset `{s}` (one of: {})", names.join(", "))
            })
    }

    pub fn design(self) -> Design {
        match self {
            Preset::Reference => Design::RealPoles([-2.0, -2.0, -2.0]),
            Preset::Table1 => Design::Coefficients {
                p2: 6.0,
                p1: 12.0,
                p0: 5.0,
            },
            Preset::S33 => Design::Coefficients {
                p2: 5.0,
                p1: 12.0,
                p0: 5.0,
            },
            Preset::Eq19 => Design::RealPoles([-2.2, -2.2, -0.5]),
            Preset::Eq19Complex => Design::RealAndPair {
                real: -0.5,
                re: -2.2,
                im: 2.2,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn eq19_complex_polynomial() {
        let c = Preset::Eq19Complex.design().cubic();
        assert!((c.p2 - 4.9).abs() < 1e-12);
        assert!((c.p1 - 11.88).abs() < 1e-12);
        assert!((c.p0 - 4.84).abs() < 1e-12);
    }

    #[test]
    fn reference_is_triple_minus_two() {
        let c = Preset::Reference.design().cubic();
        assert_eq!((c.p2, c.p1, c.p0), (6.0, 12.0, 8.0));
        for r in c.roots() {
            assert!((r.re + 2.0).abs() < 1e-4 && r.im.abs() < 1e-4, "{r}");
        }
    }

    #[test]
    fn hurwitz() {
        assert!(Preset::ALL.iter().all(|p| p.design().cubic().is_hurwitz()));
        assert!(!Design::RealPoles([-1.0, -2.0, 0.5]).cubic().is_hurwitz());
        assert!(
            !Design::RealAndPair {
                real: -1.0,
                re: 0.1,
                im: 1.0
            }
            .cubic()
            .is_hurwitz()
        );
    }

    #[test]
    fn parse() {
        let d = Design::parse_poles(&["-2.2+2.2j", "-2.2-2.2j", "-0.5"]).unwrap();
        assert_eq!(d, Preset::Eq19Complex.design());
        assert!(Design::parse_poles(&["-2.2+2.2j", "-2.2+2.2j", "-0.5"]).is_err());
        assert!(Design::parse_poles(&["a", "-1", "-1"]).is_err());
        assert!(Design::parse_poles(&["-1", "-1"]).is_err());
        assert!(Design::parse_poles(&["NaN", "-1", "-1"]).is_err());
        assert_eq!(parse_complex("-1e-1-2j").unwrap(), Complex::new(-0.1, -2.0));
    }
}
