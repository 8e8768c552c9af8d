//! The fastest design of a shape within the actuator and tilt bounds: what
//! a user flying the paper's law wants to know of "optimum", as the other
//! half of [`crate::shape_search`] (the best shape at a fixed speed).
//!
//! For a shape μ³ + a2μ² + a1μ + 1 the design at speed ω0 is
//! λ³ + a2ω0 λ² + a1ω0² λ + ω0³; a faster design tracks closer but tilts
//! more and asks the rotors for more. For each shape the largest ω0 in
//! [lo, hi] at which the flight stays within the bounds is found by
//! bisection (flights of one step are batched through the caller's runner,
//! so the core stays free of threads). Hard constraints, not penalties: a
//! speed is inside when the run flies the whole duration, its peak |φ| and
//! |θ| are at most `max_tilt`, (with `realisable`) no step asks a rotor
//! for ω² < 0 (`unrealisable_steps` = 0), and (with `settled`) every x, y
//! step settles to 2 % before the next. The same checks ([`Constraints`],
//! [`breaches`]) are the shape search's hard constraints.

use crate::batch::{Cell, Row, Spec, Status, Variant};
use crate::control::shape::custom;
use crate::scenario::Scenario;

/// The bounds a speed must meet.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    /// Largest peak |φ|, |θ|, rad.
    pub max_tilt: f64,
    /// Refuse any step that needs ω² < 0.
    pub realisable: bool,
    /// Refuse a flight in which some x or y step never settles to 2 %
    /// before the next one (`settling_time` never reached).
    pub settled: bool,
}

impl Default for Bounds {
    fn default() -> Self {
        Self {
            max_tilt: 0.1,
            realisable: false,
            settled: false,
        }
    }
}

impl Bounds {
    /// The bounds of [`Constraints`] as `--fastest` reads them: the tilt
    /// bound is always on (the default 0.1 rad when not given), since an
    /// unbounded tilt lets the fastest speed be the range's end.
    pub fn of(c: &Constraints) -> Self {
        Self {
            max_tilt: c.max_tilt.unwrap_or(Self::default().max_tilt),
            realisable: c.realisable,
            settled: c.settled,
        }
    }

    /// The same bounds as [`Constraints`], the form the shape search shares.
    pub fn constraints(&self) -> Constraints {
        Constraints {
            max_tilt: Some(self.max_tilt),
            realisable: self.realisable,
            settled: self.settled,
        }
    }
}

/// Hard constraints on a design's flight, shared by both questions of
/// "optimum" ([`fastest`] and [`crate::shape_search`]): a design that breaks
/// one is never the answer while one that meets them all was seen. Each is
/// off unless given, so a search without them is the unconstrained one.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Constraints {
    /// Largest peak |φ|, |θ|, rad.
    pub max_tilt: Option<f64>,
    /// No step may ask a rotor for ω² < 0 (`unrealisable_steps` = 0).
    pub realisable: bool,
    /// Every x and y step settles to 2 % before the next one.
    pub settled: bool,
}

impl Constraints {
    /// True when no constraint is asked for.
    pub fn none(&self) -> bool {
        self.max_tilt.is_none() && !self.realisable && !self.settled
    }

    /// Refuses a bound that cannot be met by any flight: (setting, problem).
    pub fn validate(&self) -> Result<(), (&'static str, String)> {
        match self.max_tilt {
            Some(t) if !(t.is_finite() && t > 0.0) => Err((
                "max-tilt",
                format!("must be a finite angle > 0 rad, got {t}"),
            )),
            _ => Ok(()),
        }
    }

    /// One line naming what is asked: `peak |φ|, |θ| ≤ 0.1 rad, no ω² < 0`.
    pub fn text(&self) -> String {
        let mut v = Vec::new();
        if let Some(t) = self.max_tilt {
            v.push(format!("peak |φ|, |θ| ≤ {} rad", crate::table::number(t)));
        }
        if self.realisable {
            v.push("no step needing ω² < 0".into());
        }
        if self.settled {
            v.push("every x, y step settled to 2 % within the step".into());
        }
        if v.is_empty() {
            "none".into()
        } else {
            v.join(", ")
        }
    }
}

/// One broken constraint of one flight.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Breach {
    /// `flown`, `max_tilt`, `realisable` or `settled`.
    pub constraint: String,
    /// How far past it, relative, so breaches of different kinds add up:
    /// tilt (peak − bound)/bound, realisable the fraction of the steps that
    /// need ω² < 0, settled the fraction of the stepped x, y axes that never
    /// settled, +∞ for a flight that did not complete or was not measured.
    pub by: f64,
    /// For a reader: `peak_tilt.phi 0.12 rad above 0.1 rad`.
    pub text: String,
}

/// Every constraint of `c` that `row` breaks, in the order flown, tilt
/// (φ, θ), realisable, settled; `steps` is the flight's number of steps
/// (duration/dt), the scale of [`Breach::by`] for `realisable`. A row that
/// did not fly breaks `flown` only when some constraint is asked.
pub fn breaches(row: &Row, c: &Constraints, steps: f64) -> Vec<Breach> {
    let mut out = Vec::new();
    if c.none() {
        return out;
    }
    let mut push = |constraint: &str, by: f64, text: String| {
        out.push(Breach {
            constraint: constraint.into(),
            by,
            text,
        })
    };
    if row.status != Status::Ok {
        push(
            "flown",
            f64::INFINITY,
            format!("{}: {}", row.status.name(), row.reason),
        );
        return out;
    }
    let get = |k: &str| row.value(k);
    if let Some(bound) = c.max_tilt {
        for k in ["peak_tilt.phi", "peak_tilt.theta"] {
            match get(k) {
                Some(v) if v <= bound => {}
                Some(v) => push(
                    "max_tilt",
                    (v - bound) / bound,
                    format!(
                        "{k} {} rad above {} rad",
                        crate::table::number(v),
                        crate::table::number(bound)
                    ),
                ),
                None => push("max_tilt", f64::INFINITY, format!("{k} not measured")),
            }
        }
    }
    if c.realisable {
        match get("unrealisable_steps") {
            Some(0.0) => {}
            Some(n) => push(
                "realisable",
                if steps > 0.0 {
                    n / steps
                } else {
                    f64::INFINITY
                },
                format!("{n} steps need ω² < 0"),
            ),
            None => push(
                "realisable",
                f64::INFINITY,
                "unrealisable_steps not measured".into(),
            ),
        }
    }
    if c.settled {
        let never: Vec<&str> = ["x", "y"]
            .into_iter()
            .filter(|a| row.metric(&format!("settling_time.{a}")) == Some(Cell::Never))
            .collect();
        if !never.is_empty() {
            push(
                "settled",
                never.len() as f64 / 2.0,
                format!(
                    "a step on {} never settled to 2 % before the next",
                    never.join(" and ")
                ),
            );
        }
    }
    out
}

/// The total of the breaches' relative amounts: 0 for a feasible flight,
/// the measure by which the least-violating design is chosen.
pub fn violation(b: &[Breach]) -> f64 {
    b.iter().map(|b| b.by).sum()
}

/// With `settled`, a shape outside at `lo` is probed at lo + k(hi − lo)/GRID,
/// k = 1 … GRID − 1, before the bisection (settling breaks at slow speeds).
pub const SETTLE_GRID: usize = 8;

/// The search's range and resolution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    pub lo: f64,
    pub hi: f64,
    /// Bisection steps after the two ends are tried.
    pub steps: usize,
}

impl Default for Range {
    fn default() -> Self {
        Self {
            lo: 0.25,
            hi: 8.0,
            steps: 8,
        }
    }
}

/// One shape's answer.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Fastest {
    pub name: String,
    pub a2: f64,
    pub a1: f64,
    /// The largest speed found inside the bounds (None: not even `lo`).
    pub omega0: Option<f64>,
    /// The smallest speed found outside (None: inside up to `hi`).
    pub outside: Option<f64>,
    /// What broke the bounds at `outside` (or at `lo`).
    pub why: String,
    /// RMSE x, y at `omega0` (the flight inside), m: how well the fastest
    /// design within the bounds tracks, the shapes compared at equal tilt.
    pub rmse: Option<[f64; 2]>,
    /// When even `lo` is outside: how far ([`violation`] of its breaches),
    /// so the least-violating shape can be named.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub violation: Option<f64>,
}

/// RMSE x, y of a row that has them, m.
pub fn rmse_of(row: &Row) -> Option<[f64; 2]> {
    Some([row.value("rmse.x")?, row.value("rmse.y")?])
}

/// Why `row` breaks `b` (None: inside): the first of [`breaches`].
pub fn breach(row: &Row, b: &Bounds) -> Option<String> {
    breaches(row, &b.constraints(), 1.0)
        .into_iter()
        .next()
        .map(|b| b.text)
}

/// Refuses bounds and ranges that cannot be searched: (setting, problem).
pub fn validate(b: &Bounds, r: &Range) -> Result<(), (&'static str, String)> {
    if !(b.max_tilt.is_finite() && b.max_tilt > 0.0) {
        return Err((
            "max-tilt",
            format!("must be a finite angle > 0 rad, got {}", b.max_tilt),
        ));
    }
    if !(r.lo.is_finite() && r.hi.is_finite() && 0.0 < r.lo && r.lo < r.hi) {
        return Err((
            "range",
            format!("needs 0 < lo < hi, finite, got lo {} and hi {}", r.lo, r.hi),
        ));
    }
    if r.steps > 40 {
        return Err((
            "steps",
            format!("at most 40 bisection steps, got {}", r.steps),
        ));
    }
    Ok(())
}

/// The index of the answer to "the fastest design within the bounds": the
/// shape with the largest ω0 inside (ties: the lower RMSE x + y there), and
/// false; with none inside, the least-violating shape at `lo`, and true
/// (infeasible). None for no shapes.
pub fn fastest_of(found: &[Fastest]) -> Option<(usize, bool)> {
    let rmse = |f: &Fastest| f.rmse.map_or(f64::INFINITY, |[x, y]| x + y);
    let inside = found
        .iter()
        .enumerate()
        .filter(|(_, f)| f.omega0.is_some())
        .max_by(|(_, a), (_, b)| {
            a.omega0
                .unwrap_or(0.0)
                .total_cmp(&b.omega0.unwrap_or(0.0))
                .then(rmse(b).total_cmp(&rmse(a)))
        });
    if let Some((i, _)) = inside {
        return Some((i, false));
    }
    found
        .iter()
        .enumerate()
        .min_by(|(_, a), (_, b)| {
            let v = |f: &Fastest| f.violation.unwrap_or(f64::INFINITY);
            v(a).total_cmp(&v(b))
        })
        .map(|(i, _)| (i, true))
}

/// Every prototype and preset shape by name, (a2, a1): the shapes the
/// question "the fastest design within the bounds" compares.
pub fn all_shapes() -> Vec<(String, [f64; 2])> {
    crate::control::shape::ShapeName::all()
        .into_iter()
        .map(|n| (n.name().to_string(), n.coefficients()))
        .collect()
}

/// The answer as `sosmc optimize --fastest --json` prints it and
/// `sosmc.optimize(fastest=True)` returns it (one copy for both): the
/// bounds, the range searched, every shape's fastest ω0, the answer's name
/// ([`fastest_of`]) and `infeasible` when not even `lo` met the bounds.
pub fn summary_json(b: &Bounds, r: &Range, found: &[Fastest]) -> serde_json::Value {
    let answer = fastest_of(found);
    serde_json::json!({
        "question": "fastest design within the bounds",
        "max_tilt": b.max_tilt,
        "realisable": b.realisable,
        "settled": b.settled,
        "infeasible": answer.is_some_and(|(_, inf)| inf),
        "answer": answer.map(|(i, _)| found[i].name.clone()),
        "range": [r.lo, r.hi],
        "steps": r.steps,
        "shapes": found,
    })
}

/// The fastest speed of each named shape (a2, a1) on `base` (y–φ linked).
pub fn fastest(
    base: &Scenario,
    shapes: &[(String, [f64; 2])],
    b: &Bounds,
    r: &Range,
    runner: &dyn Fn(&Spec) -> Vec<Row>,
) -> Result<Vec<Fastest>, String> {
    validate(b, r).map_err(|(k, m)| format!("--{k}: {m}"))?;
    let fly = |sc_of: &[(usize, f64)]| -> Result<Vec<Row>, String> {
        let mut variants = Vec::new();
        for (i, w) in sc_of {
            let (name, [a2, a1]) = &shapes[*i];
            let mut sc = base.clone();
            sc.controller.placement.x_theta =
                custom(*a2, *a1, *w).map_err(|e| format!("{name}: {e}"))?;
            sc.controller.placement.y_phi = None;
            sc.record_every = u32::MAX;
            variants.push(Variant {
                name: name.clone(),
                scenario: sc,
            });
        }
        let spec = Spec::List(variants);
        let rows = runner(&spec);
        if rows.len() != spec.len() {
            return Err(format!(
                "the search's batch returned {} of {} runs",
                rows.len(),
                spec.len()
            ));
        }
        Ok(rows)
    };
    let mut out: Vec<Fastest> = shapes
        .iter()
        .map(|(name, [a2, a1])| Fastest {
            name: name.clone(),
            a2: *a2,
            a1: *a1,
            omega0: None,
            outside: None,
            why: String::new(),
            rmse: None,
            violation: None,
        })
        .collect();
    // Both ends first.
    let ends: Vec<(usize, f64)> = (0..shapes.len())
        .flat_map(|i| [(i, r.lo), (i, r.hi)])
        .collect();
    let rows = fly(&ends)?;
    let mut open = Vec::new();
    for (i, f) in out.iter_mut().enumerate() {
        let (lo, hi) = (&rows[2 * i], &rows[2 * i + 1]);
        match (breach(lo, b), breach(hi, b)) {
            (Some(why), _) => {
                f.outside = Some(r.lo);
                f.why = why;
                f.violation = Some(violation(&breaches(
                    lo,
                    &b.constraints(),
                    base.duration / base.dt,
                )));
            }
            (None, None) => {
                f.omega0 = Some(r.hi);
                f.rmse = rmse_of(hi);
            }
            (None, Some(why)) => {
                f.omega0 = Some(r.lo);
                f.rmse = rmse_of(lo);
                f.outside = Some(r.hi);
                f.why = why;
                open.push(i);
            }
        }
    }
    // Settling breaks at slow speeds, not fast ones: with `settled`, a
    // shape outside at lo may be inside further up. Probe a coarse grid
    // lo + k(hi − lo)/GRID for it and bisect above the largest speed inside
    // (between it and the next grid speed). Without `settled` every bound
    // breaks only faster, and nothing here runs.
    const GRID: usize = SETTLE_GRID;
    let stuck: Vec<usize> = (0..shapes.len())
        .filter(|&i| b.settled && out[i].omega0.is_none())
        .collect();
    if !stuck.is_empty() {
        let w = |k: usize| r.lo + (r.hi - r.lo) * k as f64 / GRID as f64;
        let probes: Vec<(usize, f64)> = stuck
            .iter()
            .flat_map(|&i| (1..GRID).map(move |k| (i, w(k))))
            .collect();
        let grid = fly(&probes)?;
        for (n, &i) in stuck.iter().enumerate() {
            let at = &grid[n * (GRID - 1)..(n + 1) * (GRID - 1)];
            let Some(j) = (0..GRID - 1).rev().find(|&j| breach(&at[j], b).is_none()) else {
                continue;
            };
            let f = &mut out[i];
            f.omega0 = Some(w(j + 1));
            f.rmse = rmse_of(&at[j]);
            f.violation = None;
            match at.get(j + 1).map(|row| breach(row, b)) {
                Some(Some(why)) => {
                    f.outside = Some(w(j + 2));
                    f.why = why;
                    open.push(i);
                }
                // The grid's top is inside: hi (flown first) decides.
                _ => match breach(&rows[2 * i + 1], b) {
                    Some(why) => {
                        f.outside = Some(r.hi);
                        f.why = why;
                        open.push(i);
                    }
                    None => {
                        f.omega0 = Some(r.hi);
                        f.rmse = rmse_of(&rows[2 * i + 1]);
                        f.outside = None;
                        f.why = String::new();
                    }
                },
            }
        }
    }
    for _ in 0..r.steps {
        let probes: Vec<(usize, f64)> = open
            .iter()
            .filter_map(|i| {
                let f = &out[*i];
                Some((*i, 0.5 * (f.omega0? + f.outside?)))
            })
            .collect();
        if probes.is_empty() {
            break;
        }
        let rows = fly(&probes)?;
        for ((i, w), row) in probes.iter().zip(&rows) {
            match breach(row, b) {
                None => {
                    out[*i].omega0 = Some(*w);
                    out[*i].rmse = rmse_of(row);
                }
                Some(why) => {
                    out[*i].outside = Some(*w);
                    out[*i].why = why;
                }
            }
        }
    }
    Ok(out)
}
