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
//! Or a sweep is over speed and shape: ω0 (`omega0`) and the normalised
//! shape μ³ + a2μ² + a1μ + 1 (`a2`, `a1`), the polynomial
//! λ³ + a2ω0 λ² + a1ω0² λ + ω0³; what axes and holds leave open comes from
//! the base design's speed and shape. "Every shape at ω0 = 2" is then an
//! a2 × a1 grid with ω0 held, and "one shape over ω0" an ω0 axis with the
//! base design's shape (a cell whose shape is the base's is the base re-timed,
//! in its own form: at its own ω0 it is the base bit for bit). A sweep's axes
//! and holds are all of one family ([`Family`]).
//!
//! Or a sweep is over the loop around the base's own design and controller:
//! its control rate (`control_rate`, Hz), computation delay (`delay`, s) and
//! rotor lag (`motor_tau`, s), each setting the field its CLI flag sets
//! ([`loop_axes`]), so "RMSE over delay × rate" is one grid. Its rows add the
//! columns [`LOOP_COLUMNS`] (the cell's rate, delay and τ) after the design's.
//!
//! Run k is cell (ix, iy) = (k mod nx, k / nx): rows of constant y.

use crate::control::placement::Design;
use crate::control::shape;
use crate::job::Job;
use crate::scenario::Scenario;
use serde::{Deserialize, Serialize};

/// Most cells per axis.
pub const MAX_COUNT: usize = 200;

/// The parameter columns of a sweep row, in order.
pub const PARAM_COLUMNS: [&str; 10] = [
    "ix", "iy", "real", "re", "im", "zeta", "wn", "omega0", "a2", "a1",
];

/// The columns a loop sweep's rows add after [`PARAM_COLUMNS`].
pub const LOOP_COLUMNS: [&str; 5] = [
    "control_rate",
    "delay",
    "motor_tau",
    "fix_latency",
    "imu_noise",
];

mod axis;
mod coords;
pub mod loop_axes;

pub use axis::{Axis, Family, Param};
pub use coords::{Coords, pair_poles};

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
        let family = self.family();
        let other = |p: Param| {
            format!(
                "`{p}` and `{}` are of different families: a sweep is over the poles \
                 (real, re, im, zeta, wn) or over speed and shape (omega0, a2, a1)",
                self.x.param
            )
        };
        if self.y.param.family() != family {
            return Err(("y", other(self.y.param)));
        }
        if let Some((p, _)) = self.hold.iter().find(|(p, _)| p.family() != family) {
            return Err(("hold", other(*p)));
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
        if family == Family::Poles && pair > 2 {
            return Err((
                "hold",
                "more than two of re, im, zeta, wn are given: two fix the pair".into(),
            ));
        }
        self.base
            .validate()
            .map_err(|e| ("scenario", e.to_string()))?;
        if family == Family::Loop {
            self.validate_loop_values()?;
        }
        Ok(())
    }

    /// Each loop value on its own, set on the base with the holds: a rate
    /// that is no whole number of steps, a negative delay or τ, is refused
    /// here by the axis that gives it, not left to fail cell by cell.
    fn validate_loop_values(&self) -> Result<(), (&'static str, String)> {
        let mut held = self.base.clone();
        for (p, v) in &self.hold {
            loop_axes::set(&mut held, *p, *v);
        }
        held.validate()
            .map_err(|e| ("hold", format!("{}: {e}", self.hold_text())))?;
        for (name, a) in [("x", &self.x), ("y", &self.y)] {
            for v in a.values() {
                let mut sc = held.clone();
                loop_axes::set(&mut sc, a.param, v);
                sc.validate()
                    .map_err(|e| (name, format!("{} = {v}: {e}", a.param)))?;
            }
        }
        Ok(())
    }

    fn hold_text(&self) -> String {
        let h: Vec<String> = self
            .hold
            .iter()
            .map(|(p, v)| format!("{p} = {v}"))
            .collect();
        h.join(", ")
    }

    /// The per-run parameter columns: [`PARAM_COLUMNS`], then [`LOOP_COLUMNS`]
    /// for a loop sweep.
    pub fn param_columns(&self) -> Vec<String> {
        let extra: &[&str] = if self.family() == Family::Loop {
            &LOOP_COLUMNS
        } else {
            &[]
        };
        PARAM_COLUMNS
            .iter()
            .chain(extra)
            .map(|s| s.to_string())
            .collect()
    }

    /// The base's value of `p`: its design's coordinate, or its loop's
    /// ([`loop_axes::value`]).
    pub fn base_value(base: &Scenario, p: Param) -> f64 {
        match p.family() {
            Family::Loop => loop_axes::value(base, p),
            _ => Coords::of(&base.controller.placement.x_theta).get(p),
        }
    }

    /// The family of the sweep's parameters (its x axis's).
    pub fn family(&self) -> Family {
        self.x.param.family()
    }

    /// A one-cell y axis at the base design's value of the first parameter of
    /// `x`'s family that neither `x` nor `hold` gives (im, zeta, re, wn, real;
    /// a2, a1, omega0; delay, control_rate, motor_tau): a one-dimensional
    /// sweep along `x`.
    pub fn one_cell_y(base: &Scenario, x: &Axis, hold: &[(Param, f64)]) -> Axis {
        let order = match x.param.family() {
            Family::Poles => [Param::Im, Param::Zeta, Param::Re, Param::Wn, Param::Real].as_slice(),
            Family::Shape => [Param::A2, Param::A1, Param::Omega0].as_slice(),
            Family::Loop => [
                Param::Delay,
                Param::ControlRate,
                Param::MotorTau,
                Param::FixLatency,
                Param::ImuNoise,
            ]
            .as_slice(),
        };
        let taken = |p: Param| p == x.param || hold.iter().any(|(q, _)| *q == p);
        let param = order
            .iter()
            .copied()
            .find(|p| !taken(*p))
            .unwrap_or(order[0]);
        let v = Self::base_value(base, param);
        Axis {
            param,
            from: v,
            to: v,
            count: 1,
        }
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
    /// In the shape family: whichever of `omega0`, `a2`, `a1` is not given.
    /// None in the loop family (its cells fly the base's design as it is).
    pub fn from_base(&self) -> Vec<(Param, f64)> {
        let base = Coords::of(&self.base.controller.placement.x_theta);
        let given = self.given();
        let has = |p: Param, g: &[(Param, f64)]| g.iter().any(|(q, _)| *q == p);
        if self.family() == Family::Loop {
            return Vec::new();
        }
        if self.family() == Family::Shape {
            return [Param::Omega0, Param::A2, Param::A1]
                .into_iter()
                .filter(|p| !has(*p, &given))
                .map(|p| (p, base.get(p)))
                .collect();
        }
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
        if self.family() == Family::Loop {
            let d = self.base.controller.placement.x_theta;
            return Cell {
                ix,
                iy,
                design: Some(d),
                coords: Coords::of(&d),
            };
        }
        let mut known = vec![
            (self.x.param, self.x.value(ix)),
            (self.y.param, self.y.value(iy)),
        ];
        known.extend(self.hold.iter().copied());
        known.extend(self.from_base());

        let get = |p: Param| {
            known
                .iter()
                .find(|(q, _)| *q == p)
                .map_or(f64::NAN, |(_, v)| *v)
        };
        if self.family() == Family::Shape {
            let (w, a2, a1) = (get(Param::Omega0), get(Param::A2), get(Param::A1));
            let base = &self.base.controller.placement.x_theta;
            let b = Coords::of(base);
            let base_shape = a2.to_bits() == b.a2.to_bits() && a1.to_bits() == b.a1.to_bits();
            let resolved = if base_shape {
                shape::retime(base, w).ok().map(|d| (d, Coords::of(&d)))
            } else {
                Coords::shaped(w, a2, a1)
            };
            return Cell {
                ix,
                iy,
                design: resolved.map(|(d, _)| d),
                coords: resolved.map_or(
                    Coords {
                        omega0: w,
                        a2,
                        a1,
                        ..Coords::NAN
                    },
                    |(_, c)| c,
                ),
            };
        }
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
            None => Cell {
                ix,
                iy,
                design: None,
                coords: Coords {
                    real,
                    re: get(Param::Re),
                    im: get(Param::Im),
                    zeta: get(Param::Zeta),
                    wn: get(Param::Wn),
                    ..Coords::NAN
                },
            },
        }
    }

    /// Cell (ix, iy)'s scenario of a loop sweep: the base with the holds and
    /// the two axes' values set ([`loop_axes::set`]).
    pub fn loop_scenario(&self, ix: usize, iy: usize) -> Scenario {
        let mut sc = self.base.clone();
        for (p, v) in &self.hold {
            loop_axes::set(&mut sc, *p, *v);
        }
        loop_axes::set(&mut sc, self.x.param, self.x.value(ix));
        loop_axes::set(&mut sc, self.y.param, self.y.value(iy));
        sc
    }

    /// Run `index` of the sweep.
    pub fn job(&self, index: usize) -> Job {
        let c = self.cell(index);
        let mut params = vec![
            c.ix as f64,
            c.iy as f64,
            c.coords.real,
            c.coords.re,
            c.coords.im,
            c.coords.zeta,
            c.coords.wn,
            c.coords.omega0,
            c.coords.a2,
            c.coords.a1,
        ];
        if self.family() == Family::Loop {
            let sc = self.loop_scenario(c.ix, c.iy);
            params.extend(
                [
                    Param::ControlRate,
                    Param::Delay,
                    Param::MotorTau,
                    Param::FixLatency,
                    Param::ImuNoise,
                ]
                .map(|p| loop_axes::column(&sc, p)),
            );
            return Job {
                index,
                group: "sweep".into(),
                params,
                scenario: Ok(sc),
            };
        }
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
                    "cell ({}, {}): {} = {} and {} = {} name {}",
                    c.ix,
                    c.iy,
                    self.x.param,
                    self.x.value(c.ix),
                    self.y.param,
                    self.y.value(c.iy),
                    match self.family() {
                        Family::Poles => "no pole pair",
                        Family::Shape => "no Hurwitz design (a2 > 0, a1 > 0, a2·a1 > 1, ω0 > 0)",
                        Family::Loop => "no design",
                    }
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
