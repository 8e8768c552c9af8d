//! Fixed-step classic RK4 (the paper's ODE4) and adaptive Dormand–Prince RK45.
//!
//! Both integrate the plant over one control interval with the input held
//! (zero-order hold), so a step of the simulation is `x(t+dt) = Φ(x(t), u)`.

use crate::params::Derived;
use crate::plant::{Wrench, derivative};
use crate::state::{Inputs, N_STATES, State, Trig};
use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// Classic fixed-step Runge–Kutta 4 at dt.
    #[default]
    Rk4,
    /// Dormand–Prince 5(4) with step-size control inside each control interval.
    Rk45,
}

/// Tolerances of the adaptive method.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Rk45Tolerances {
    pub rtol: f64,
    pub atol: f64,
}

impl Default for Rk45Tolerances {
    fn default() -> Self {
        Self {
            rtol: 1e-8,
            atol: 1e-10,
        }
    }
}

#[inline]
fn axpy(x: &State, h: f64, k: &State) -> State {
    let mut y = *x;
    for i in 0..N_STATES {
        y[i] += h * k[i];
    }
    y
}

/// One classic RK4 step of eq. 6 with held `u` and `w`:
/// x⁺ = x + h/6 (k1 + 2k2 + 2k3 + k4). `trig` is sin/cos of `x`'s angles,
/// already computed for the controller, and reused for k1.
#[inline]
pub fn rk4_step(d: &Derived, x: &State, trig: &Trig, u: &Inputs, w: &Wrench, h: f64) -> State {
    let k1 = derivative(d, x, trig, u, w);
    let x2 = axpy(x, 0.5 * h, &k1);
    let k2 = derivative(d, &x2, &trig.shifted(x, &x2), u, w);
    let x3 = axpy(x, 0.5 * h, &k2);
    let k3 = derivative(d, &x3, &trig.shifted(x, &x3), u, w);
    let x4 = axpy(x, h, &k3);
    let k4 = derivative(d, &x4, &trig.shifted(x, &x4), u, w);
    let mut y = *x;
    let h6 = h / 6.0;
    for i in 0..N_STATES {
        y[i] += h6 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    y
}

/// Generic classic RK4 step for any system ẏ = f(t, y): used by the
/// convergence test on a problem with a known solution.
pub fn rk4_generic<const N: usize>(
    f: &impl Fn(f64, &[f64; N]) -> [f64; N],
    t: f64,
    y: &[f64; N],
    h: f64,
) -> [f64; N] {
    let add = |a: &[f64; N], s: f64, k: &[f64; N]| {
        let mut o = *a;
        for i in 0..N {
            o[i] += s * k[i];
        }
        o
    };
    let k1 = f(t, y);
    let k2 = f(t + 0.5 * h, &add(y, 0.5 * h, &k1));
    let k3 = f(t + 0.5 * h, &add(y, 0.5 * h, &k2));
    let k4 = f(t + h, &add(y, h, &k3));
    let mut o = *y;
    for i in 0..N {
        o[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    o
}

// Dormand–Prince 5(4) tableau (autonomous system: the nodes c_i are not needed).
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// 5th-order weights (= last row of A, FSAL) and the 4th-order embedded ones.
const B5: [f64; 7] = [
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
    0.0,
];
const B4: [f64; 7] = [
    5179.0 / 57600.0,
    0.0,
    7571.0 / 16695.0,
    393.0 / 640.0,
    -92097.0 / 339200.0,
    187.0 / 2100.0,
    1.0 / 40.0,
];

/// Integrates over [0, span] with Dormand–Prince 5(4), error per component
/// scaled by atol + rtol·|y|. Returns the end state and the number of
/// accepted substeps, or None if the step size collapses.
pub fn rk45_interval(
    d: &Derived,
    x: &State,
    u: &Inputs,
    w: &Wrench,
    span: f64,
    tol: &Rk45Tolerances,
) -> Option<(State, u32)> {
    let f = |y: &State| derivative(d, y, &Trig::of(y), u, w);
    let mut y = *x;
    let mut t = 0.0;
    let mut h = span;
    let mut accepted = 0u32;
    let h_min = span * 1e-9;
    let mut k = [[0.0; N_STATES]; 7];
    k[0] = f(&y);
    while t < span {
        h = h.min(span - t);
        for s in 1..7 {
            let mut ys = y;
            for (j, kj) in k.iter().enumerate().take(s) {
                let a = A[s][j];
                if a != 0.0 {
                    for i in 0..N_STATES {
                        ys[i] += h * a * kj[i];
                    }
                }
            }
            k[s] = f(&ys);
        }
        let mut y5 = y;
        let mut err = 0.0f64;
        for i in 0..N_STATES {
            let mut s5 = 0.0;
            let mut s4 = 0.0;
            for s in 0..7 {
                s5 += B5[s] * k[s][i];
                s4 += B4[s] * k[s][i];
            }
            y5[i] += h * s5;
            let sc = tol.atol + tol.rtol * y[i].abs().max(y5[i].abs());
            err = err.max((h * (s5 - s4)).abs() / sc);
        }
        if !err.is_finite() {
            return None;
        }
        if err <= 1.0 {
            t += h;
            y = y5;
            k[0] = k[6];
            accepted += 1;
        }
        let factor = if err == 0.0 {
            5.0
        } else {
            (0.9 * libm::pow(err, -0.2)).clamp(0.2, 5.0)
        };
        h *= factor;
        if h < h_min && t < span {
            return None;
        }
    }
    Some((y, accepted))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// y'' = −y, y(0)=1, y'(0)=0: y = cos t. Halving h must cut the error ~16×.
    #[test]
    fn rk4_is_fourth_order() {
        let f = |_t: f64, y: &[f64; 2]| [y[1], -y[0]];
        let err = |n: usize| {
            let h = 2.0 / n as f64;
            let mut y = [1.0, 0.0];
            for i in 0..n {
                y = rk4_generic(&f, i as f64 * h, &y, h);
            }
            (y[0] - libm::cos(2.0)).abs()
        };
        let (e1, e2, e3) = (err(20), err(40), err(80));
        let o1 = libm::log2(e1 / e2);
        let o2 = libm::log2(e2 / e3);
        assert!((o1 - 4.0).abs() < 0.15 && (o2 - 4.0).abs() < 0.15, "orders {o1} {o2}");
    }
}
