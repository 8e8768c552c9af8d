//! A design written in a sweep's parameters, and back.

use super::Param;
use crate::complex::Complex;
use crate::control::placement::Design;
use crate::control::shape;
use serde::{Deserialize, Serialize};

/// A design written both ways: r and the pair's four numbers, and its
/// speed ω0 = ∛p0 with its normalised shape (a2, a1) (for p0 < 0, a design
/// that is not Hurwitz, a negative ω0).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Coords {
    pub real: f64,
    pub re: f64,
    pub im: f64,
    pub zeta: f64,
    pub wn: f64,
    pub omega0: f64,
    pub a2: f64,
    pub a1: f64,
}

impl Coords {
    /// Every coordinate unknown.
    pub const NAN: Coords = Coords {
        real: f64::NAN,
        re: f64::NAN,
        im: f64::NAN,
        zeta: f64::NAN,
        wn: f64::NAN,
        omega0: f64::NAN,
        a2: f64::NAN,
        a1: f64::NAN,
    };

    pub fn get(&self, p: Param) -> f64 {
        match p {
            Param::Real => self.real,
            Param::Re => self.re,
            Param::Im => self.im,
            Param::Zeta => self.zeta,
            Param::Wn => self.wn,
            Param::Omega0 => self.omega0,
            Param::A2 => self.a2,
            Param::A1 => self.a1,
            // Not of the polynomial: `super::loop_axes::value` of a scenario.
            Param::ControlRate
            | Param::Delay
            | Param::MotorTau
            | Param::FixLatency
            | Param::ImuNoise => f64::NAN,
        }
    }

    /// `self` with its speed and shape taken from `d`'s polynomial:
    /// ω0 = ∛p0, a2 = p2/ω0, a1 = p1/ω0². The cube root keeps p0's sign, so
    /// a design with p0 < 0 (not Hurwitz) still has finite coordinates (a
    /// negative ω0) that a sweep's rows can compare; p0 = 0 gives NaN.
    fn with_shape_of(self, d: &Design) -> Coords {
        let c = d.cubic();
        let w = libm::cbrt(c.p0);
        let (a2, a1) = if w != 0.0 {
            (c.p2 / w, c.p1 / (w * w))
        } else {
            (f64::NAN, f64::NAN)
        };
        Coords {
            omega0: if w != 0.0 { w } else { f64::NAN },
            a2,
            a1,
            ..self
        }
    }

    /// The design of speed ω0 and shape (a2, a1), and its coordinates; None
    /// when the shape is not Hurwitz or ω0 is not a number > 0.
    pub fn shaped(omega0: f64, a2: f64, a1: f64) -> Option<(Design, Coords)> {
        let d = shape::custom(a2, a1, omega0).ok()?;
        Some((d, Coords::of(&d)))
    }

    /// The coordinates of a design: a complex pair and its real pole, or, for
    /// three real poles, the slowest (rightmost) as `real` and the other two
    /// as the pair (im = 0, ζ ≥ 1).
    pub fn of(d: &Design) -> Coords {
        let mut p = d.poles();
        if let Some(i) = p.iter().position(|c| c.im > 0.0) {
            let pair = p[i];
            let real = p.iter().find(|c| c.im == 0.0).map_or(pair.re, |c| c.re);
            let wn = pair.abs();
            return Coords {
                real,
                re: pair.re,
                im: pair.im,
                zeta: if wn > 0.0 { -pair.re / wn } else { 0.0 },
                wn,
                ..Coords::NAN
            }
            .with_shape_of(d);
        }
        p.sort_by(|a, b| b.re.total_cmp(&a.re));
        let (r, a, b) = (p[0].re, p[1].re, p[2].re);
        let wn = libm::sqrt((a * b).abs());
        let re = 0.5 * (a + b);
        Coords {
            real: r,
            re,
            im: 0.0,
            zeta: if wn > 0.0 { -re / wn } else { 0.0 },
            wn,
            ..Coords::NAN
        }
        .with_shape_of(d)
    }

    /// The design from r and two of the pair's numbers; None when they name no
    /// pair (ζ ≥ 1 with a given im > 0, ωn < im, ζ = 0 with re given, …).
    pub fn design(real: f64, pair: [(Param, f64); 2]) -> Option<(Design, Coords)> {
        let get = |p: Param| pair.iter().find(|(q, _)| *q == p).map(|(_, v)| *v);
        let (re, im, zeta, wn) = (
            get(Param::Re),
            get(Param::Im),
            get(Param::Zeta),
            get(Param::Wn),
        );
        // Every two givens reduce to (re, s): the pair's poles are re ± √(−s),
        // so s = im² ≥ 0 is a complex pair and s < 0 two real poles re ± √(−s).
        let (re, s) = match (re, im, zeta, wn) {
            (Some(re), Some(im), _, _) => (re, im * im),
            (_, _, Some(z), Some(w)) => (-z * w, w * w * (1.0 - z * z)),
            (Some(re), _, Some(z), _) => {
                if z == 0.0 {
                    return None;
                }
                let w = -re / z;
                (re, w * w * (1.0 - z * z))
            }
            (Some(re), _, _, Some(w)) => (re, w * w - re * re),
            (_, Some(im), Some(z), _) => {
                if z.is_nan() || z.abs() >= 1.0 {
                    return None;
                }
                let w = im / libm::sqrt(1.0 - z * z);
                (-z * w, im * im)
            }
            (_, Some(im), _, Some(w)) => {
                if w < im {
                    return None;
                }
                (-libm::sqrt(w * w - im * im), im * im)
            }
            _ => return None,
        };
        // A double real pole (s = 0) is written as three real poles, the form
        // a scenario accepts for it.
        let d = if s > 0.0 {
            Design::RealAndPair {
                real,
                re,
                im: libm::sqrt(s),
            }
        } else {
            let h = libm::sqrt(-s);
            Design::RealPoles([real, re + h, re - h])
        };
        if !d.is_finite() {
            return None;
        }
        let mut c = Coords::of(&d);
        // Keep the real pole where it was given (Coords::of would call the
        // slowest of three reals `real`).
        if s <= 0.0 {
            let wn = libm::sqrt(re * re + s);
            c = Coords {
                real,
                re,
                im: 0.0,
                zeta: if wn > 0.0 { -re / wn } else { 0.0 },
                wn,
                ..c
            };
        }
        Some((d, c))
    }
}

/// The complex pair's two poles (for plots and tests).
pub fn pair_poles(c: &Coords) -> [Complex; 2] {
    [Complex::new(c.re, c.im), Complex::new(c.re, -c.im)]
}
