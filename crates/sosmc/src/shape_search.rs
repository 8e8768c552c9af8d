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

use crate::batch::{Row, Spec, Variant};
use crate::control::shape::{ShapeName, custom};
use crate::cost::Cost;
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
}

/// One priced shape.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Priced {
    /// A prototype's or preset's name, or `search`.
    pub name: String,
    pub a2: f64,
    pub a1: f64,
    pub cost: f64,
}

/// The result: the best shape found, and every candidate at the same ω0.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ShapeFound {
    pub omega0: f64,
    pub best: Priced,
    pub candidates: Vec<Priced>,
    pub evals: usize,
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

struct Search<'a> {
    s: &'a ShapeSearch,
    runner: &'a dyn Fn(&Spec) -> Vec<Row>,
    log: &'a RefCell<(usize, Priced)>,
}

impl Search<'_> {
    fn price(&self, a2: f64, a1: f64) -> f64 {
        let Ok(sc) = self.s.scenario(a2, a1) else {
            return f64::INFINITY;
        };
        let spec = Spec::List(vec![Variant {
            name: "shape".into(),
            scenario: sc,
        }]);
        let rows = (self.runner)(&spec);
        let c = rows
            .first()
            .map_or(f64::INFINITY, |r| self.s.cost.of_row(r));
        let mut l = self.log.borrow_mut();
        l.0 += 1;
        if c < l.1.cost {
            l.1 = Priced {
                name: "search".into(),
                a2,
                a1,
                cost: c,
            };
        }
        c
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
        Ok(self.price(a2, a1))
    }
}

/// Searches the optimum shape at `s.omega0`; refused when ω0 is not a
/// finite number > 0 or the budget cannot price the candidates.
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
        let cost = search.price(a2, a1);
        candidates.push(Priced {
            name: n.name().into(),
            a2,
            a1,
            cost,
        });
    }
    let start = candidates
        .iter()
        .min_by(|a, b| a.cost.total_cmp(&b.cost))
        .cloned()
        .ok_or("no candidate shape")?;
    let mut u0 = u_of_shape(start.a2, start.a1);
    let mut step = 0.3;
    while log.borrow().0 + 3 < s.max_evals && step > 1e-3 {
        let before = log.borrow().1.cost;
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
        if l.1.cost.is_finite() {
            u0 = u_of_shape(l.1.a2, l.1.a1);
        }
        // Restart from the best with a smaller simplex while that still helps.
        if l.1.cost >= before {
            step *= 0.3;
        }
    }
    let (evals, mut best) = log.into_inner();
    // Where a candidate is the best found, name it.
    if let Some(c) = candidates.iter().find(|c| c.cost <= best.cost) {
        best = c.clone();
    }
    Ok(ShapeFound {
        omega0: s.omega0,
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

    #[test]
    fn bad_searches_are_refused() {
        let s = ShapeSearch {
            base: Scenario::default(),
            omega0: -1.0,
            cost: Cost::default(),
            max_evals: 100,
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
