//! A pole-grid sweep: one full run per cell of a 2D grid over two parameters
//! of the x–θ channel's characteristic polynomial (y–φ linked to it, as the
//! presets do).
//!
//! The polynomial is (λ − r)(λ² + 2ζωn λ + ωn²): a real pole r (`real`) and a
//! pair with real part `re` = −ζωn and imaginary part `im` = ωn√(1 − ζ²)
//! (`zeta`, `wn`). The pair is fixed by any two of `re`, `im`, `zeta`, `wn`;
//! with ζ > 1 (or ωn < |re|) it is two real poles −ζωn ± ωn√(ζ² − 1). A sweep
//! gives two of these five on its axes; `hold` fixes others; what is left
//! comes from the base scenario's design (its `im` first, so by default the
//! pair's imaginary part is held), so that exactly one real pole and two pair
//! parameters are known in every cell.
//!
//! Run k is cell (ix, iy) = (k mod nx, k / nx): rows of constant y.

use crate::batch::Job;
use crate::complex::Complex;
use crate::control::placement::Design;
use crate::scenario::Scenario;
use serde::{Deserialize, Serialize};
use std::fmt;

/// Most cells per axis.
pub const MAX_COUNT: usize = 200;

/// The parameter columns of a sweep row, in order.
pub const PARAM_COLUMNS: [&str; 7] = ["ix", "iy", "real", "re", "im", "zeta", "wn"];

/// A design parameter of the x–θ polynomial.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Param {
    /// The real pole r.
    Real,
    /// The pair's real part, −ζωn.
    Re,
    /// The pair's imaginary part, ωn√(1 − ζ²) (≥ 0).
    Im,
    /// The pair's damping ratio ζ.
    Zeta,
    /// The pair's natural frequency ωn.
    Wn,
}

impl Param {
    pub const ALL: [Param; 5] = [Param::Real, Param::Re, Param::Im, Param::Zeta, Param::Wn];

    pub fn name(self) -> &'static str {
        match self {
            Param::Real => "real",
            Param::Re => "re",
            Param::Im => "im",
            Param::Zeta => "zeta",
            Param::Wn => "wn",
        }
    }

    pub fn from_name(s: &str) -> Result<Param, String> {
        Param::ALL
            .into_iter()
            .find(|p| p.name() == s)
            .ok_or_else(|| format!("unknown axis `{s}` (one of: real, re, im, zeta, wn)"))
    }
}

impl fmt::Display for Param {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One axis: `count` values from `from` to `to` inclusive, evenly spaced
/// (either direction).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Axis {
    pub param: Param,
    pub from: f64,
    pub to: f64,
    pub count: usize,
}

impl Axis {
    /// Reads `NAME=FROM:TO:COUNT`.
    pub fn parse(s: &str) -> Result<Axis, String> {
        let (name, range) = s
            .split_once('=')
            .ok_or_else(|| format!("`{s}` is not NAME=FROM:TO:COUNT (e.g. real=-0.5:-3:8)"))?;
        let param = Param::from_name(name.trim())?;
        let parts: Vec<&str> = range.split(':').collect();
        let [from, to, count] = parts[..] else {
            return Err(format!("`{s}`: the range is FROM:TO:COUNT"));
        };
        let num = |t: &str| {
            t.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| format!("`{s}`: `{t}` is not a finite number"))
        };
        let count = count
            .trim()
            .parse::<usize>()
            .map_err(|_| format!("`{s}`: the count `{count}` is not a whole number"))?;
        let a = Axis {
            param,
            from: num(from)?,
            to: num(to)?,
            count,
        };
        a.validate().map_err(|e| format!("`{s}`: {e}"))?;
        Ok(a)
    }

    pub fn validate(&self) -> Result<(), String> {
        if self.count == 0 || self.count > MAX_COUNT {
            return Err(format!(
                "the count must be 1..={MAX_COUNT}, got {}",
                self.count
            ));
        }
        if !(self.from.is_finite() && self.to.is_finite()) {
            return Err("the range must be finite".into());
        }
        if self.count > 1 && self.from == self.to {
            return Err(format!(
                "FROM = TO = {} with {} cells: give two different ends, or a count of 1",
                self.from, self.count
            ));
        }
        Ok(())
    }

    /// The i-th value (i < count); the last is exactly `to`.
    pub fn value(&self, i: usize) -> f64 {
        if self.count <= 1 {
            return self.from;
        }
        if i + 1 == self.count {
            return self.to;
        }
        self.from + (self.to - self.from) * i as f64 / (self.count - 1) as f64
    }

    pub fn values(&self) -> Vec<f64> {
        (0..self.count).map(|i| self.value(i)).collect()
    }
}

/// A design written as r and the pair's four numbers.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Coords {
    pub real: f64,
    pub re: f64,
    pub im: f64,
    pub zeta: f64,
    pub wn: f64,
}

impl Coords {
    pub fn get(&self, p: Param) -> f64 {
        match p {
            Param::Real => self.real,
            Param::Re => self.re,
            Param::Im => self.im,
            Param::Zeta => self.zeta,
            Param::Wn => self.wn,
        }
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
            };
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
        }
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
            };
        }
        Some((d, c))
    }
}

/// The complex pair's two poles (for plots and tests).
pub fn pair_poles(c: &Coords) -> [Complex; 2] {
    [Complex::new(c.re, c.im), Complex::new(c.re, -c.im)]
}

/// A pole-grid sweep.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sweep {
    pub base: Scenario,
    pub x: Axis,
    pub y: Axis,
    /// Parameters held at a value (beyond what the base design gives).
    pub hold: Vec<(Param, f64)>,
}

/// What a cell resolves to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cell {
    pub ix: usize,
    pub iy: usize,
    pub design: Option<Design>,
    pub coords: Coords,
}

impl Sweep {
    /// Refuses a sweep whose axes and holds do not fix one design per cell:
    /// (setting, problem).
    pub fn validate(&self) -> Result<(), (&'static str, String)> {
        self.x.validate().map_err(|e| ("x", e))?;
        self.y.validate().map_err(|e| ("y", e))?;
        if self.x.param == self.y.param {
            return Err(("y", format!("`{}` is on both axes", self.x.param)));
        }
        for (i, (p, v)) in self.hold.iter().enumerate() {
            if !v.is_finite() {
                return Err(("hold", format!("{p} = {v} is not finite")));
            }
            if *p == self.x.param || *p == self.y.param {
                return Err(("hold", format!("`{p}` is an axis; it cannot be held too")));
            }
            if self.hold[..i].iter().any(|(q, _)| q == p) {
                return Err(("hold", format!("`{p}` is held twice")));
            }
        }
        let pair = self
            .given()
            .into_iter()
            .filter(|(p, _)| *p != Param::Real)
            .count();
        if pair > 2 {
            return Err((
                "hold",
                "more than two of re, im, zeta, wn are given: two fix the pair".into(),
            ));
        }
        self.base
            .validate()
            .map_err(|e| ("scenario", e.to_string()))?;
        Ok(())
    }

    /// What axes and holds give, without values for the axes (NaN placeholders).
    fn given(&self) -> Vec<(Param, f64)> {
        let mut g = vec![(self.x.param, f64::NAN), (self.y.param, f64::NAN)];
        g.extend(self.hold.iter().copied());
        g
    }

    /// The parameters every cell takes from the base design: the real pole if
    /// no axis or hold gives it, then `im`, `zeta`, `re`, `wn` (in that order)
    /// until two pair parameters are known.
    pub fn from_base(&self) -> Vec<(Param, f64)> {
        let base = Coords::of(&self.base.controller.placement.x_theta);
        let given = self.given();
        let has = |p: Param, g: &[(Param, f64)]| g.iter().any(|(q, _)| *q == p);
        let mut extra = Vec::new();
        if !has(Param::Real, &given) {
            extra.push((Param::Real, base.real));
        }
        let mut n = given.iter().filter(|(p, _)| *p != Param::Real).count();
        for p in [Param::Im, Param::Zeta, Param::Re, Param::Wn] {
            if n >= 2 {
                break;
            }
            if !has(p, &given) {
                extra.push((p, base.get(p)));
                n += 1;
            }
        }
        extra
    }

    pub fn len(&self) -> usize {
        self.x.count * self.y.count
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Cell (ix, iy) of run `index`, and its design (None when its numbers name no pair).
    pub fn cell(&self, index: usize) -> Cell {
        let (ix, iy) = (index % self.x.count, index / self.x.count);
        let mut known = vec![
            (self.x.param, self.x.value(ix)),
            (self.y.param, self.y.value(iy)),
        ];
        known.extend(self.hold.iter().copied());
        known.extend(self.from_base());
        let real = known
            .iter()
            .find(|(p, _)| *p == Param::Real)
            .map_or(f64::NAN, |(_, v)| *v);
        let pair: Vec<(Param, f64)> = known
            .iter()
            .copied()
            .filter(|(p, _)| *p != Param::Real)
            .collect();
        let resolved = match pair[..] {
            [a, b] => Coords::design(real, [a, b]),
            _ => None,
        };
        match resolved {
            Some((d, c)) => Cell {
                ix,
                iy,
                design: Some(d),
                coords: c,
            },
            None => {
                let get = |p: Param| {
                    known
                        .iter()
                        .find(|(q, _)| *q == p)
                        .map_or(f64::NAN, |(_, v)| *v)
                };
                Cell {
                    ix,
                    iy,
                    design: None,
                    coords: Coords {
                        real,
                        re: get(Param::Re),
                        im: get(Param::Im),
                        zeta: get(Param::Zeta),
                        wn: get(Param::Wn),
                    },
                }
            }
        }
    }

    /// Run `index` of the sweep.
    pub fn job(&self, index: usize) -> Job {
        let c = self.cell(index);
        let params = vec![
            c.ix as f64,
            c.iy as f64,
            c.coords.real,
            c.coords.re,
            c.coords.im,
            c.coords.zeta,
            c.coords.wn,
        ];
        let scenario = match c.design {
            Some(d) => {
                let mut sc = self.base.clone();
                sc.controller.placement.x_theta = d;
                sc.controller.placement.y_phi = None;
                Ok(sc)
            }
            None => Err(crate::scenario::ScenarioError::Invalid {
                field: "controller.placement.x_theta".into(),
                problem: format!(
                    "cell ({}, {}): {} = {} and {} = {} name no pole pair",
                    c.ix,
                    c.iy,
                    self.x.param,
                    self.x.value(c.ix),
                    self.y.param,
                    self.y.value(c.iy)
                ),
            }),
        };
        Job {
            index,
            group: "sweep".into(),
            params,
            scenario,
        }
    }
}
