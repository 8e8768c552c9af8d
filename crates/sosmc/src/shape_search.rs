//! The optimum **shape** at a fixed speed ω0: what the paper's title claims
//! ("optimum characteristic equation"), asked so that speed cannot win it.
//!
//! Every candidate is the x–θ design μ³ + a2μ² + a1μ + 1 at ω0 (y–φ linked)
//! flown on the base scenario and priced by a weighted [`Cost`]. The search
//! starts from the cheapest of every prototype and preset shape at that ω0
//! and runs argmin's Nelder–Mead over the unconstrained
//!
//! ```text
//! u = (ln a2, ln(a2·a1 − 1)),   a2 = e^{u0},  a1 = (1 + e^{u1})/a2
//! ```
//!
//! which covers exactly the Hurwitz shapes (a2 > 0, a1 > 0, a2·a1 > 1), so no
//! candidate is unstable by construction. The caller passes the runner (as
//! for [`crate::optimize`]), so the core stays free of threads.
//!
//! Hard constraints, not penalties ([`Constraints`]: peak tilt, no ω² < 0,
//! every step settled): a design that breaks one is never the answer while
//! one that meets them all was seen. Nelder–Mead only orders its points, so
//! the search minimises the lexicographic order "feasible before infeasible,
//! then cost (feasible) or total violation v (infeasible)", written as one
//! number
//!
//! ```text
//! f = cost            feasible (a cost never reached: 1e99)
//! f = 1e100·(1 + v)   infeasible, v = Σ relative excess (fastest::violation)
//! ```
//!
//! which no feasible cost reaches, so no weight trades a breach for cost.
//! With no feasible design seen the answer is the least-violating one,
//! flagged `infeasible` with its breaches. Without constraints f = cost and
//! the search is the unconstrained one, bit for bit.

use crate::batch::{Row, Spec, Variant};
use crate::control::shape::{ShapeName, custom};
use crate::cost::Cost;
use crate::fastest::{Breach, Constraints, breaches, violation};
use crate::scenario::Scenario;
use argmin::core::{CostFunction, Error, Executor};
use argmin::solver::neldermead::NelderMead;
use std::cell::RefCell;

/// What to search.
#[derive(Clone, Debug)]
pub struct ShapeSearch {
    pub base: Scenario,
    pub omega0: f64,
    pub cost: Cost,
    /// Flights in all, the candidates' included.
    pub max_evals: usize,
    /// Hard constraints on every flight (none: the unconstrained search).
    pub constraints: Constraints,
}

/// One priced shape.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Priced {
    /// A prototype's or preset's name, or `search`.
    pub name: String,
    pub a2: f64,
    pub a1: f64,
    pub cost: f64,
    /// The constraints its flight breaks (empty: feasible).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub breaches: Vec<Breach>,
}

/// What no feasible cost reaches: the floor of an infeasible design's rank.
const INFEASIBLE: f64 = 1e100;

impl Priced {
    /// True when the flight meets every constraint.
    pub fn feasible(&self) -> bool {
        self.breaches.is_empty()
    }

    /// The number the search minimises (the module's f); `constrained`:
    /// some constraint is asked (without, f is the cost as it is, +∞ too).
    fn rank(&self, constrained: bool) -> f64 {
        if self.feasible() {
            if constrained && self.cost == f64::INFINITY {
                1e99
            } else {
                self.cost
            }
        } else {
            INFEASIBLE * (1.0 + violation(&self.breaches))
        }
    }
}

/// The result: the best shape found, and every candidate at the same ω0.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ShapeFound {
    pub omega0: f64,
    pub best: Priced,
    pub candidates: Vec<Priced>,
    pub evals: usize,
    /// True when no design seen met the constraints: `best` is then the
    /// least-violating one, its breaches say which and by how much.
    pub infeasible: bool,
    /// The constraints searched under.
    pub constraints: Constraints,
}

impl ShapeSearch {
    /// The scenario flying shape (a2, a1) at this ω0.
    pub fn scenario(&self, a2: f64, a1: f64) -> Result<Scenario, String> {
        let mut sc = self.base.clone();
        sc.controller.placement.x_theta = custom(a2, a1, self.omega0)?;
        sc.controller.placement.y_phi = None;
        Ok(sc)
    }
}

/// The answer as `sosmc optimize --omega0 W --json` prints it and
/// `sosmc.optimize(omega0=W)` returns it (one copy for both): the best
/// shape, its design λ³ + a2ω0 λ² + a1ω0² λ + ω0³ (polynomial, cubic,
/// poles), every candidate priced, the constraints and the `infeasible`
/// flag with the best's breaches (the least-violating design when set).
pub fn summary_json(s: &ShapeSearch, found: &ShapeFound) -> Result<serde_json::Value, String> {
    let design = s
        .scenario(found.best.a2, found.best.a1)?
        .controller
        .placement
        .x_theta;
    let cubic = design.cubic();
    Ok(serde_json::json!({
        "question": "optimum shape at fixed omega0",
        "omega0": s.omega0,
        "cost": s.cost.to_string(),
        "best": found.best,
        "polynomial": crate::table::polynomial(&cubic),
        "cubic": cubic,
        "poles": design.poles().map(crate::table::pole),
        "candidates": found.candidates,
        "evals": found.evals,
        "constraints": found.constraints,
        "infeasible": found.infeasible,
    }))
}

struct Search<'a> {
    s: &'a ShapeSearch,
    runner: &'a dyn Fn(&Spec) -> Vec<Row>,
    log: &'a RefCell<(usize, Priced)>,
}

impl Search<'_> {
    /// Flies (a2, a1); the priced design and its rank f.
    fn price(&self, a2: f64, a1: f64) -> Priced {
        let unflown = Priced {
            name: "search".into(),
            a2,
            a1,
            cost: f64::INFINITY,
            breaches: Vec::new(),
        };
        let Ok(sc) = self.s.scenario(a2, a1) else {
            return unflown;
        };
        let steps = sc.duration / sc.dt;
        let spec = Spec::List(vec![Variant {
            name: "shape".into(),
            scenario: sc,
        }]);
        let rows = (self.runner)(&spec);
        let p = match rows.first() {
            Some(r) => Priced {
                cost: self.s.cost.of_row(r),
                breaches: breaches(r, &self.s.constraints, steps),
                ..unflown
            },
            None => unflown,
        };
        let mut l = self.log.borrow_mut();
        l.0 += 1;
        let c = !self.s.constraints.none();
        if p.rank(c) < l.1.rank(c) {
            l.1 = p.clone();
        }
        p
    }
}

#[derive(Clone, Debug, PartialEq)]
struct U([f64; 2]);

impl argmin_math::ArgminAdd<U, U> for U {
    fn add(&self, o: &U) -> U {
        U([self.0[0] + o.0[0], self.0[1] + o.0[1]])
    }
}

impl argmin_math::ArgminSub<U, U> for U {
    fn sub(&self, o: &U) -> U {
        U([self.0[0] - o.0[0], self.0[1] - o.0[1]])
    }
}

impl argmin_math::ArgminMul<f64, U> for U {
    fn mul(&self, k: &f64) -> U {
        U([self.0[0] * k, self.0[1] * k])
    }
}

fn shape_of_u(u: &[f64; 2]) -> (f64, f64) {
    let a2 = libm::exp(u[0]);
    (a2, (1.0 + libm::exp(u[1])) / a2)
}

fn u_of_shape(a2: f64, a1: f64) -> [f64; 2] {
    [libm::log(a2), libm::log(a2 * a1 - 1.0)]
}

impl CostFunction for Search<'_> {
    type Param = U;
    type Output = f64;
    fn cost(&self, x: &U) -> Result<f64, Error> {
        if self.log.borrow().0 >= self.s.max_evals {
            // Out of budget: a cost no point can beat ends the simplex's moves.
            return Ok(f64::INFINITY);
        }
        let (a2, a1) = shape_of_u(&x.0);
        Ok(self.price(a2, a1).rank(!self.s.constraints.none()))
    }
}

/// Searches the optimum shape at `s.omega0`; refused when ω0 is not a
/// finite number > 0, a constraint cannot be met by any flight, or the
/// budget cannot price the candidates.
pub fn optimum_shape(
    s: &ShapeSearch,
    runner: &dyn Fn(&Spec) -> Vec<Row>,
) -> Result<ShapeFound, String> {
    if !(s.omega0.is_finite() && s.omega0 > 0.0) {
        return Err(format!(
            "omega0 must be a finite number > 0, got {}",
            s.omega0
        ));
    }
    s.constraints
        .validate()
        .map_err(|(k, m)| format!("{k}: {m}"))?;
    let names = ShapeName::all();
    if s.max_evals < names.len() + 3 {
        return Err(format!(
            "max_evals must be at least {} (the {} candidate shapes and a first simplex), got {}",
            names.len() + 3,
            names.len(),
            s.max_evals
        ));
    }
    let nobody = Priced {
        name: "search".into(),
        a2: f64::NAN,
        a1: f64::NAN,
        cost: f64::INFINITY,
        // Ranked below every design flown, constrained or not.
        breaches: vec![Breach {
            constraint: "flown".into(),
            by: f64::INFINITY,
            text: "nothing flown".into(),
        }],
    };
    let log = RefCell::new((0usize, nobody));
    let search = Search {
        s,
        runner,
        log: &log,
    };
    let mut candidates = Vec::new();
    for n in names {
        let [a2, a1] = n.coefficients();
        candidates.push(Priced {
            name: n.name().into(),
            ..search.price(a2, a1)
        });
    }
    let c = !s.constraints.none();
    let start = candidates
        .iter()
        .min_by(|a, b| a.rank(c).total_cmp(&b.rank(c)))
        .cloned()
        .ok_or("no candidate shape")?;
    let mut u0 = u_of_shape(start.a2, start.a1);
    let mut step = 0.3;
    while log.borrow().0 + 3 < s.max_evals && step > 1e-3 {
        let before = log.borrow().1.rank(c);
        let simplex = vec![U(u0), U([u0[0] + step, u0[1]]), U([u0[0], u0[1] + step])];
        let solver = NelderMead::new(simplex)
            .with_sd_tolerance(1e-9)
            .map_err(|e| e.to_string())?;
        let search = Search {
            s,
            runner,
            log: &log,
        };
        let _ = Executor::new(search, solver)
            .configure(|c| c.max_iters(s.max_evals as u64))
            .timer(false)
            .run();
        let l = log.borrow();
        if l.1.rank(c).is_finite() {
            u0 = u_of_shape(l.1.a2, l.1.a1);
        }
        // Restart from the best with a smaller simplex while that still helps.
        if l.1.rank(c) >= before {
            step *= 0.3;
        }
    }
    let (evals, mut best) = log.into_inner();
    // Where a candidate is the best found, name it.
    if let Some(named) = candidates.iter().find(|p| p.rank(c) <= best.rank(c)) {
        best = named.clone();
    }
    Ok(ShapeFound {
        omega0: s.omega0,
        infeasible: !best.feasible(),
        constraints: s.constraints,
        best,
        candidates,
        evals,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::batch::run_serial;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn the_optimum_at_a_fixed_speed_is_no_worse_than_every_prototype_and_preset() {
        let mut base = Scenario::default();
        base.duration = 20.0;
        base.dt = 0.002;
        let s = ShapeSearch {
            base: base.clone(),
            omega0: 2.0,
            cost: Cost::parse("itae.x + itae.y").expect("valid"),
            max_evals: 40,
            constraints: Constraints::default(),
        };
        let runner = |spec: &Spec| run_serial(spec, 0..spec.len());
        let found = optimum_shape(&s, &runner).expect("valid");
        assert!(found.evals <= 40, "{}", found.evals);
        // Recompute every candidate's cost independently of the search.
        for n in ShapeName::all() {
            let mut sc = base.clone();
            sc.controller.placement.x_theta = n.at(2.0).expect("valid");
            sc.controller.placement.y_phi = None;
            let m = crate::run(&sc).expect("runs").metrics;
            let c = m.itae.x + m.itae.y;
            assert!(
                found.best.cost <= c * (1.0 + 1e-12),
                "{} costs {c} < {}",
                n.name(),
                found.best.cost
            );
        }
        // And the best is what it says: fly it again.
        let sc = s.scenario(found.best.a2, found.best.a1).expect("Hurwitz");
        let m = crate::run(&sc).expect("runs").metrics;
        assert!((m.itae.x + m.itae.y - found.best.cost).abs() < 1e-9 * found.best.cost);
    }

    fn short() -> Scenario {
        let mut base = Scenario::default();
        base.duration = 20.0;
        base.dt = 0.002;
        base
    }

    fn search(constraints: Constraints) -> ShapeSearch {
        ShapeSearch {
            base: short(),
            omega0: 2.0,
            cost: Cost::parse("itae.x + itae.y").expect("valid"),
            max_evals: 30,
            constraints,
        }
    }

    /// The larger peak tilt of shape (a2, a1) at ω0 = 2, and its cost,
    /// flown here without the search.
    fn flown(a2: f64, a1: f64) -> (f64, f64) {
        let sc = search(Constraints::default())
            .scenario(a2, a1)
            .expect("Hurwitz");
        let m = crate::run(&sc).expect("runs").metrics;
        (m.peak_tilt.phi.max(m.peak_tilt.theta), m.itae.x + m.itae.y)
    }

    #[test]
    fn a_constraint_no_design_meets_gives_the_least_violating_flagged_infeasible() {
        let runner = |spec: &Spec| run_serial(spec, 0..spec.len());
        let bound = 1e-6;
        let s = search(Constraints {
            max_tilt: Some(bound),
            ..Constraints::default()
        });
        let found = optimum_shape(&s, &runner).expect("searched");
        assert!(found.infeasible);
        assert!(!found.best.feasible());
        assert!(found.candidates.iter().all(|c| !c.feasible()));
        assert_eq!(found.best.breaches[0].constraint, "max_tilt");
        // By how much, as its own flight says.
        let (tilt, cost) = flown(found.best.a2, found.best.a1);
        assert!((found.best.cost - cost).abs() <= 1e-9 * cost);
        let v = violation(&found.best.breaches);
        let worst = found.best.breaches.iter().map(|b| b.by).fold(0.0, f64::max);
        assert!(((tilt - bound) / bound - worst).abs() <= 1e-9 * worst);
        // The least violating of every candidate at this speed.
        for c in &found.candidates {
            assert!(v <= violation(&c.breaches), "{} violates less", c.name);
        }
    }

    #[test]
    fn a_loose_constraint_gives_the_optimum_found_without_it() {
        let runner = |spec: &Spec| run_serial(spec, 0..spec.len());
        let free = optimum_shape(&search(Constraints::default()), &runner).expect("searched");
        let loose = optimum_shape(
            &search(Constraints {
                max_tilt: Some(10.0),
                realisable: false,
                settled: false,
            }),
            &runner,
        )
        .expect("searched");
        assert!(!loose.infeasible);
        assert_eq!(free.best, loose.best);
        assert_eq!(free.evals, loose.evals);
    }

    #[test]
    fn a_binding_constraint_gives_a_feasible_optimum_no_worse_than_every_feasible_shape() {
        let runner = |spec: &Spec| run_serial(spec, 0..spec.len());
        let mut tilts: Vec<(f64, f64)> = ShapeName::all()
            .into_iter()
            .map(|n| {
                let [a2, a1] = n.coefficients();
                flown(a2, a1)
            })
            .collect();
        tilts.sort_by(|a, b| a.0.total_cmp(&b.0));
        // Between the shapes' tilts: some meet it, some do not.
        let k = tilts.len() / 2;
        let bound = 0.5 * (tilts[k - 1].0 + tilts[k].0);
        let s = search(Constraints {
            max_tilt: Some(bound),
            ..Constraints::default()
        });
        let found = optimum_shape(&s, &runner).expect("searched");
        assert!(!found.infeasible);
        let (tilt, cost) = flown(found.best.a2, found.best.a1);
        assert!(tilt <= bound, "the optimum tilts {tilt} > {bound}");
        assert!((found.best.cost - cost).abs() <= 1e-9 * cost);
        for (t, c) in tilts.iter().filter(|(t, _)| *t <= bound) {
            assert!(
                found.best.cost <= c * (1.0 + 1e-12),
                "a feasible shape (tilt {t}) costs {c} < {}",
                found.best.cost
            );
        }
        // And the candidates outside the bound were flagged as such.
        let outside = found.candidates.iter().filter(|c| !c.feasible()).count();
        assert_eq!(outside, tilts.iter().filter(|(t, _)| *t > bound).count());
    }

    #[test]
    fn bad_searches_are_refused() {
        let s = ShapeSearch {
            base: Scenario::default(),
            omega0: -1.0,
            cost: Cost::default(),
            max_evals: 100,
            constraints: Constraints::default(),
        };
        let runner = |spec: &Spec| run_serial(spec, 0..spec.len());
        assert!(optimum_shape(&s, &runner).unwrap_err().contains("omega0"));
        let s = ShapeSearch {
            omega0: 2.0,
            max_evals: 3,
            ..s
        };
        assert!(
            optimum_shape(&s, &runner)
                .unwrap_err()
                .contains("max_evals")
        );
    }
}
