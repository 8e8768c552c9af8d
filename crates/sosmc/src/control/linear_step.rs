//! The step response of the linear on-surface loop of one under-actuated
//! channel, and its IAE, ISE and ITAE by quadrature; the shapes that minimise
//! them.
//!
//! On s3 = 0 and for small angles the x–θ channel is
//! x‴ + p2 ẍ + p1 ẋ + p0 x = p1 ẋ_d + p0 x_d ([`super::placement`]), so the loop
//! from the reference the controller is given to x is
//!
//! ```text
//! T(s) = (p1·s·[ẋ_d fed] + p0) / (s³ + p2 s² + p1 s + p0)
//! ```
//!
//! Two cases, as [`Loop`] names them:
//! - [`Loop::Held`]: a held setpoint step, whose derivative the controller is
//!   not given (ẋ_d = 0: the paper's waypoints). T(s) = p0/den, no zero; the
//!   error e = x_d − x after a unit step is the free response of
//!   e‴ + p2 ë + p1 ė + p0 e = 0 from (e, ė, ë) = (1, 0, 0).
//! - [`Loop::FedForward`]: the step's derivative fed forward (an ideal
//!   impulse in ẋ_d): T(s) = (p1 s + p0)/den, a zero at −p0/p1; the impulse
//!   gives ẍ(0⁺) = p1, so the free response starts at (1, 0, −p1).
//!
//! Both are homogeneous, so with time scaled by ω0 = p0^(1/3) they depend on
//! the shape alone: IAE(ω0) = IAE(1)/ω0, ISE(ω0) = ISE(1)/ω0,
//! ITAE(ω0) = ITAE(1)/ω0². The optimal shapes are therefore the same at
//! every speed, and [`optimal_shape`] searches them at ω0 = 1.
//!
//! Quadrature (derived here, not taken from elsewhere): the state
//! (e, ė, ë) and the three integrals ∫|e|, ∫e², ∫t|e| are advanced together
//! by classic RK4 at h = 1/500 of the time unit 1/ω0, until the slowest mode
//! has decayed by e^−40 (40/σ, σ the smallest |Re λ|). |e| has kinks at
//! the error's zero crossings, where RK4's local error is O(h²) instead of
//! O(h⁵): a handful per response, far below the differences the optimiser
//! and the tests compare.

use super::placement::Cubic;
use argmin::core::{CostFunction, Error, Executor};
use argmin::solver::neldermead::NelderMead;

/// Which loop's step the integrals are of (see the module doc).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Loop {
    /// A held setpoint step (no derivative fed forward): T(s) = p0/den.
    Held,
    /// The step's derivative fed forward: T(s) = (p1 s + p0)/den.
    FedForward,
}

/// The integrals of |e|, e² and t·|e| over the unit step's response.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepIntegrals {
    pub iae: f64,
    pub ise: f64,
    pub itae: f64,
}

/// Steps of RK4 per time unit 1/ω0.
const STEPS_PER_UNIT: f64 = 500.0;
/// Decay (in units of the slowest mode's time constant) integrated over.
const DECAYS: f64 = 40.0;
/// At most this many RK4 steps (a shape with a pole near the axis is not worth more).
const MAX_STEPS: usize = 2_000_000;

/// The RK4 step h and the number of steps for the free response of `c` at
/// `per_unit` steps per time unit 1/ω0 (ω0 = p0^(1/3)), until the slowest
/// mode has decayed by e^−40: n = ⌈(40/σ)/h⌉, σ the smallest |Re λ|, at most
/// [`MAX_STEPS`]. None when `c` is not Hurwitz (the response never decays).
fn horizon(c: &Cubic, per_unit: f64) -> Option<(f64, usize)> {
    if !c.is_hurwitz() {
        return None;
    }
    let sigma = c
        .roots()
        .iter()
        .map(|r| -r.re)
        .fold(f64::INFINITY, f64::min);
    let w0 = libm::cbrt(c.p0);
    let h = 1.0 / (per_unit * w0);
    let n = ((DECAYS / sigma) / h).ceil();
    if !(n.is_finite() && sigma > 0.0) {
        return None;
    }
    Some((h, (n as usize).min(MAX_STEPS)))
}

/// The error's start (e, ė, ë) after a unit step of `loop_`: (1, 0, 0) held,
/// (1, 0, −p1) with the derivative fed forward (see the module doc).
fn start(c: &Cubic, loop_: Loop) -> [f64; 3] {
    [
        1.0,
        0.0,
        match loop_ {
            Loop::Held => 0.0,
            Loop::FedForward => -c.p1,
        },
    ]
}

/// d/dt (e, ė, ë) of the free response e‴ + p2 ë + p1 ė + p0 e = 0.
fn free(c: &Cubic, y: &[f64]) -> [f64; 3] {
    [y[1], y[2], -c.p2 * y[2] - c.p1 * y[1] - c.p0 * y[0]]
}

/// One classic RK4 step of ẏ = f(t, y) from t over h, in place.
fn rk4<const N: usize>(f: impl Fn(f64, &[f64; N]) -> [f64; N], t: f64, h: f64, y: &mut [f64; N]) {
    let add = |y: &[f64; N], k: &[f64; N], s: f64| -> [f64; N] {
        std::array::from_fn(|i| y[i] + s * k[i])
    };
    let k1 = f(t, y);
    let k2 = f(t + 0.5 * h, &add(y, &k1, 0.5 * h));
    let k3 = f(t + 0.5 * h, &add(y, &k2, 0.5 * h));
    let k4 = f(t + h, &add(y, &k3, h));
    for j in 0..N {
        y[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
    }
}

/// IAE, ISE and ITAE of the unit step of `loop_` with polynomial `c`; None
/// when `c` is not Hurwitz (the integrals diverge).
pub fn step_integrals(c: &Cubic, loop_: Loop) -> Option<StepIntegrals> {
    let (h, n) = horizon(c, STEPS_PER_UNIT)?;
    // y = [e, ė, ë, ∫|e|, ∫e², ∫t|e|]; the integrands depend on t and e only.
    let f = |t: f64, y: &[f64; 6]| -> [f64; 6] {
        let [de, dde, ddde] = free(c, y);
        let e = y[0];
        [de, dde, ddde, e.abs(), e * e, t * e.abs()]
    };
    let [e, de, dde] = start(c, loop_);
    let mut y = [e, de, dde, 0.0, 0.0, 0.0];
    for i in 0..n {
        rk4(f, i as f64 * h, h, &mut y);
    }
    Some(StepIntegrals {
        iae: y[3],
        ise: y[4],
        itae: y[5],
    })
}

/// The overshoot and settling of a unit step of the linear loop: what the
/// paper's "its step response is better" can mean of the characteristic
/// equation itself, before any flight.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepShape {
    /// How far the output passes the step, % of the step (0 when it never does).
    pub overshoot_pct: f64,
    /// The time after which |e| stays within 5 % of the step, s.
    pub settling_5pct: f64,
    /// The same within 2 %.
    pub settling_2pct: f64,
}

/// Steps of RK4 per time unit 1/ω0 for [`step_shape`]: the band crossings
/// are interpolated linearly between steps, so 2000 per unit puts them within
/// ~1e-6 of a time unit.
const SHAPE_STEPS_PER_UNIT: f64 = 2000.0;

/// Overshoot and 5 %, 2 % settling of the unit step of `loop_` with
/// polynomial `c` (None when `c` is not Hurwitz). The error e = 1 − y is
/// integrated as in [`step_integrals`] (the same free response from (1, 0, 0)
/// or (1, 0, −p1)) until the slowest mode has decayed by e^−40; the output
/// passes the step where e < 0, and a band's settling time is the last
/// crossing of |e| = band, placed by linear interpolation within its step.
pub fn step_shape(c: &Cubic, loop_: Loop) -> Option<StepShape> {
    let (h, n) = horizon(c, SHAPE_STEPS_PER_UNIT)?;
    let f = |_: f64, y: &[f64; 3]| free(c, y);
    let mut y = start(c, loop_);
    let bands = [0.05, 0.02];
    // The last time |e| was above each band (0 if it starts inside: it never is, e(0) = 1).
    let mut last_out = [0.0f64; 2];
    let mut peak = 0.0f64;
    for i in 0..n {
        let t = i as f64 * h;
        let e0 = y[0].abs();
        rk4(f, t, h, &mut y);
        peak = peak.max(-y[0]);
        let e1 = y[0].abs();
        for (b, band) in bands.iter().enumerate() {
            if e0 > *band && e1 <= *band {
                last_out[b] = t + h * (e0 - band) / (e0 - e1);
            } else if e1 > *band {
                last_out[b] = t + h;
            }
        }
    }
    Some(StepShape {
        overshoot_pct: 100.0 * peak,
        settling_5pct: last_out[0],
        settling_2pct: last_out[1],
    })
}

/// The criterion an optimal shape minimises.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Criterion {
    Iae,
    Itae,
}

/// The criterion's value for the shape (a2, a1) at ω0 = 1, or +∞ when the
/// shape is not Hurwitz (a2 > 0, a1 > 0, a2·a1 > 1).
pub fn shape_cost(a2: f64, a1: f64, loop_: Loop, crit: Criterion) -> f64 {
    let c = Cubic {
        p2: a2,
        p1: a1,
        p0: 1.0,
    };
    match step_integrals(&c, loop_) {
        Some(s) => match crit {
            Criterion::Iae => s.iae,
            Criterion::Itae => s.itae,
        },
        None => f64::INFINITY,
    }
}

/// Two numbers with the vector arithmetic Nelder–Mead needs.
#[derive(Clone, Debug, PartialEq)]
struct P2([f64; 2]);

impl argmin_math::ArgminAdd<P2, P2> for P2 {
    fn add(&self, o: &P2) -> P2 {
        P2([self.0[0] + o.0[0], self.0[1] + o.0[1]])
    }
}

impl argmin_math::ArgminSub<P2, P2> for P2 {
    fn sub(&self, o: &P2) -> P2 {
        P2([self.0[0] - o.0[0], self.0[1] - o.0[1]])
    }
}

impl argmin_math::ArgminMul<f64, P2> for P2 {
    fn mul(&self, k: &f64) -> P2 {
        P2([self.0[0] * k, self.0[1] * k])
    }
}

struct ShapeCost(Loop, Criterion);

impl CostFunction for ShapeCost {
    type Param = P2;
    type Output = f64;
    fn cost(&self, x: &P2) -> Result<f64, Error> {
        Ok(shape_cost(x.0[0], x.0[1], self.0, self.1))
    }
}

/// The shape (a2, a1) minimising `crit` for `loop_`: argmin's Nelder–Mead
/// from `start`, restarted from its best point with a smaller simplex until
/// a restart no longer improves. Returns the shape and its cost.
pub fn optimal_shape(loop_: Loop, crit: Criterion, start: [f64; 2]) -> ([f64; 2], f64) {
    let mut x = start;
    let mut best = shape_cost(x[0], x[1], loop_, crit);
    let mut step = 0.3;
    for _ in 0..6 {
        let simplex = vec![
            P2(x),
            P2([x[0] * (1.0 + step), x[1]]),
            P2([x[0], x[1] * (1.0 + step)]),
        ];
        let Ok(solver) = NelderMead::new(simplex).with_sd_tolerance(1e-12) else {
            break;
        };
        let Ok(res) = Executor::new(ShapeCost(loop_, crit), solver)
            .configure(|s| s.max_iters(300))
            .timer(false)
            .run()
        else {
            break;
        };
        let st = res.state();
        let (Some(p), c) = (st.best_param.clone(), st.best_cost) else {
            break;
        };
        let improved = c < best;
        if improved {
            x = p.0;
            best = c;
        }
        step *= 0.3;
        if !improved && step < 1e-3 {
            break;
        }
    }
    (x, best)
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// (λ+ω)³ held: e = e^{−ωt}(1 + ωt + (ωt)²/2), so IAE = 3/ω,
    /// ITAE = (1 + 2 + 3)/ω² = 6/ω², ISE = (1/2 + 2/4 + 2·2/8 + 6/16 + 24/128)/ω = 2.0625/ω.
    #[test]
    fn binomial_held_step_matches_its_closed_form() {
        for w in [1.0, 2.0, 0.7] {
            let c = Cubic {
                p2: 3.0 * w,
                p1: 3.0 * w * w,
                p0: w * w * w,
            };
            let s = step_integrals(&c, Loop::Held).expect("Hurwitz");
            assert!((s.iae - 3.0 / w).abs() < 1e-7, "iae {} at ω {w}", s.iae);
            assert!((s.itae - 6.0 / (w * w)).abs() < 1e-7, "itae {}", s.itae);
            assert!((s.ise - 2.0625 / w).abs() < 1e-7, "ise {}", s.ise);
        }
    }

    /// (λ+1)³ fed forward: E(s) = s(s+3)/(s+1)³, e = e^{−t}(1 + t − t²),
    /// which changes sign once at t* = (1+√5)/2; G(t) = e^{−t}(t² + t) has
    /// G′ = e, G(0) = G(∞) = 0, so IAE = G(t*) − (0 − G(t*)) = 2·G(t*).
    #[test]
    fn binomial_fed_forward_matches_its_closed_form() {
        let c = Cubic {
            p2: 3.0,
            p1: 3.0,
            p0: 1.0,
        };
        let s = step_integrals(&c, Loop::FedForward).expect("Hurwitz");
        let ts = 0.5 * (1.0 + libm::sqrt(5.0));
        let g = libm::exp(-ts) * (ts * ts + ts);
        assert!(
            (s.iae - 2.0 * g).abs() < 1e-6,
            "iae {} vs {}",
            s.iae,
            2.0 * g
        );
    }

    /// Overshoot and settling against an independent computation: the
    /// output of T(s) in controllable canonical form (z‴ = u − p2 z̈ − p1 ż −
    /// p0 z, y = p0 z + [p1 ż]), integrated by the midpoint rule at a step 20×
    /// finer, its extremes and band exits read sample by sample.
    #[test]
    fn step_shape_matches_a_fine_simulation_of_the_transfer_function() {
        let shapes = [
            Cubic {
                p2: 6.0,
                p1: 12.0,
                p0: 8.0,
            },
            Cubic {
                p2: 5.0,
                p1: 12.0,
                p0: 5.0,
            },
            Cubic {
                p2: 4.9,
                p1: 11.88,
                p0: 4.84,
            },
            Cubic {
                p2: 4.9,
                p1: 7.04,
                p0: 2.42,
            },
            Cubic {
                p2: 2.0,
                p1: 2.0,
                p0: 1.0,
            },
        ];
        for c in shapes {
            for loop_ in [Loop::Held, Loop::FedForward] {
                let got = step_shape(&c, loop_).expect("Hurwitz");
                let h = 1e-5;
                let mut z = [0.0f64; 3];
                let out = |z: &[f64; 3]| match loop_ {
                    Loop::Held => c.p0 * z[0],
                    Loop::FedForward => c.p0 * z[0] + c.p1 * z[1],
                };
                let d = |z: &[f64; 3]| [z[1], z[2], 1.0 - c.p2 * z[2] - c.p1 * z[1] - c.p0 * z[0]];
                let (mut peak, mut s5, mut s2) = (0.0f64, 0.0, 0.0);
                let mut t = 0.0;
                while t < 60.0 {
                    let k1 = d(&z);
                    let mid = std::array::from_fn(|i| z[i] + 0.5 * h * k1[i]);
                    let k2 = d(&mid);
                    for i in 0..3 {
                        z[i] += h * k2[i];
                    }
                    t += h;
                    let y = out(&z);
                    peak = peak.max(y - 1.0);
                    if (1.0 - y).abs() > 0.05 {
                        s5 = t;
                    }
                    if (1.0 - y).abs() > 0.02 {
                        s2 = t;
                    }
                }
                let what = format!("{c:?} {loop_:?}: {got:?} against {peak}, {s5}, {s2}");
                assert!((got.overshoot_pct - 100.0 * peak).abs() < 1e-4, "{what}");
                assert!((got.settling_5pct - s5).abs() < 1e-4, "{what}");
                assert!((got.settling_2pct - s2).abs() < 1e-4, "{what}");
            }
        }
        // The held (λ+2)³ never overshoots; the zero of T(s) makes it overshoot.
        let r = Cubic {
            p2: 6.0,
            p1: 12.0,
            p0: 8.0,
        };
        assert_eq!(
            step_shape(&r, Loop::Held).expect("Hurwitz").overshoot_pct,
            0.0
        );
        assert!(
            step_shape(&r, Loop::FedForward)
                .expect("Hurwitz")
                .overshoot_pct
                > 10.0
        );
    }

    #[test]
    fn a_shape_that_is_not_hurwitz_has_no_integrals() {
        let c = Cubic {
            p2: 1.0,
            p1: 0.5,
            p0: 1.0,
        };
        assert!(step_integrals(&c, Loop::Held).is_none());
        assert_eq!(
            shape_cost(1.0, 0.5, Loop::Held, Criterion::Itae),
            f64::INFINITY
        );
    }
}
