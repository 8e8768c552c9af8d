//! Fixed-step classic RK4 (the paper's ODE4) and adaptive Dormand–Prince RK45.
//!
//! Both integrate the plant over one control interval with the input held
//! (zero-order hold), so a step of the simulation is `x(t+dt) = Φ(x(t), u)`.

use crate::params::Derived;
use crate::plant::{Drive, Wrench, accelerations, accelerations_staged, derivative};
use crate::state::{Inputs, N_STATES, State, Trig, idx};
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

/// One classic RK4 step of eq. 6 with held `u` and `w`:
/// x⁺ = x + h/6 (k1 + 2k2 + 2k3 + k4). `trig` is sin/cos of `x`'s angles,
/// already computed for the controller, and reused for k1.
///
/// The stages carry only angles, rates and velocities: positions never enter
/// eq. 6's right-hand side, and a position's stage derivative is the stage's
/// velocity. The stage sums and the final combination are the textbook form's;
/// the stages' sin/cos come from [`Trig::shifted_by`] (angle addition) instead of
/// fresh calls, so the result can differ from [`rk4_step_reference`] in the last
/// bits (on the paper run by at most 5.6e-17 before increments under 1e-4 rad
/// took the two-term series; the test allows 1e-15·(1 + |x|)).
///
/// Always inlined into the simulation loop: called out of line, the held u goes
/// through memory, stored as u1, (u2, u3), u4 and reloaded as (u1, u2), (u3, u4):
/// a 16-byte load spanning two stores that cannot be forwarded, on the critical
/// path of every step: inlining made the paper run 8-9 % faster (measured).
#[inline(always)]
pub fn rk4_step(d: &Derived, x: &State, trig: &Trig, u: &Inputs, w: &Wrench, h: f64) -> State {
    let ang0 = [x[idx::PHI], x[idx::THETA], x[idx::PSI]];
    let rate0 = [x[idx::DPHI], x[idx::DTHETA], x[idx::DPSI]];
    let pos0 = [x[idx::X], x[idx::Y], x[idx::Z]];
    let vel0 = [x[idx::DX], x[idx::DY], x[idx::DZ]];
    let add =
        |a: &[f64; 3], s: f64, k: &[f64; 3]| [a[0] + s * k[0], a[1] + s * k[1], a[2] + s * k[2]];
    // A stage's angles are ang0 + s·rate: the rotation takes the increment
    // s·rate itself (one operation sooner than ang − ang0, and exact), and
    // the angles are only made where the rotation falls back to sincos.
    let ang_at = |s: f64, rate: &[f64; 3]| {
        let inc = [s * rate[0], s * rate[1], s * rate[2]];
        trig.shifted_from(&inc, || {
            [ang0[0] + inc[0], ang0[1] + inc[1], ang0[2] + inc[2]]
        })
    };

    let dr = Drive::new(d, u, w);
    // k1
    let (aa1, la1) = accelerations(d, &dr, &rate0, &vel0, trig);
    // k2 at x + h/2·k1
    let hh = 0.5 * h;
    let trig2 = ang_at(hh, &rate0);
    let rate2 = add(&rate0, hh, &aa1);
    let vel2 = add(&vel0, hh, &la1);
    let (aa2, la2) = accelerations_staged(d, &dr, &rate2, &vel2, &trig2);
    // k3 at x + h/2·k2
    let trig3 = ang_at(hh, &rate2);
    let rate3 = add(&rate0, hh, &aa2);
    let vel3 = add(&vel0, hh, &la2);
    let (aa3, la3) = accelerations_staged(d, &dr, &rate3, &vel3, &trig3);
    // k4 at x + h·k3
    let trig4 = ang_at(h, &rate3);
    let rate4 = add(&rate0, h, &aa3);
    let vel4 = add(&vel0, h, &la3);
    let (aa4, la4) = accelerations_staged(d, &dr, &rate4, &vel4, &trig4);

    let h6 = h / 6.0;
    // y + h/6·(k1 + 2k2 + 2k3) + h/6·k4: the last stage's slope, the last to
    // arrive, is two operations from the result instead of three.
    let comb =
        |y: f64, k1: f64, k2: f64, k3: f64, k4: f64| y + h6 * (k1 + 2.0 * k2 + 2.0 * k3) + h6 * k4;
    let mut y = [0.0; N_STATES];
    for i in 0..3 {
        y[2 * i] = comb(ang0[i], rate0[i], rate2[i], rate3[i], rate4[i]);
        y[2 * i + 1] = comb(rate0[i], aa1[i], aa2[i], aa3[i], aa4[i]);
        y[6 + 2 * i] = comb(pos0[i], vel0[i], vel2[i], vel3[i], vel4[i]);
        y[6 + 2 * i + 1] = comb(vel0[i], la1[i], la2[i], la3[i], la4[i]);
    }
    y
}

/// One RK4 step with the control evaluated at every stage (`control_update:
/// "stage"`): stage 1 uses `u0` (the step-start command the simulation already
/// has), stages 2–4 call `u_at(t, y)` at t + h/2, t + h/2 and t + h with the
/// stage's state, as a continuous controller block under a fixed-step ODE4
/// solver is evaluated. The disturbance is held over the step.
pub fn rk4_stage_step(
    d: &Derived,
    x: &State,
    t: f64,
    u0: Inputs,
    u_at: &mut impl FnMut(f64, &State) -> Inputs,
    w: &Wrench,
    h: f64,
) -> State {
    let f = |y: &State, u: &Inputs| derivative(d, y, &Trig::of(y), u, w);
    let add = |a: &State, k: &State, s: f64| -> State { std::array::from_fn(|i| a[i] + s * k[i]) };
    let k1 = f(x, &u0);
    let y2 = add(x, &k1, 0.5 * h);
    let k2 = f(&y2, &u_at(t + 0.5 * h, &y2));
    let y3 = add(x, &k2, 0.5 * h);
    let k3 = f(&y3, &u_at(t + 0.5 * h, &y3));
    let y4 = add(x, &k3, h);
    let k4 = f(&y4, &u_at(t + h, &y4));
    std::array::from_fn(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

/// The textbook RK4 step on the full 12-state derivative, with fresh sin/cos at
/// every stage; [`rk4_step`] must agree with it to rounding (the test
/// `specialised_rk4_matches_textbook` allows 1e-15·(1 + |x|) per component).
pub fn rk4_step_reference(d: &Derived, x: &State, u: &Inputs, w: &Wrench, h: f64) -> State {
    let f = |_t: f64, y: &State| derivative(d, y, &Trig::of(y), u, w);
    rk4_generic(&f, 0.0, x, h)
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

/// Substeps (accepted or rejected) tried in one control interval before the
/// step size is said to have collapsed. A smooth interval takes one to a few;
/// without a cap a command of 1e16 took minutes to fail the h_min test.
pub const RK45_MAX_TRIES: u32 = 10_000;

/// Integrates over [0, span] with Dormand–Prince 5(4), error per component
/// scaled by atol + rtol·|y|. Returns the end state and the number of
/// accepted substeps, or None if the step size collapses (below span·1e-9, or
/// more than [`RK45_MAX_TRIES`] substeps tried).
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
    let mut tries = 0u32;
    let h_min = span * 1e-9;
    let mut k = [[0.0; N_STATES]; 7];
    k[0] = f(&y);
    while t < span {
        tries += 1;
        if tries > RK45_MAX_TRIES {
            return None;
        }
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
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// The specialised step must agree with the textbook one to rounding.
    #[test]
    fn specialised_rk4_matches_textbook() {
        let d = crate::params::QuadParams::default().derived();
        let x = [
            0.05, 0.3, -0.04, 0.2, 0.5, 0.1, 0.2, 0.4, 0.3, -0.2, 0.5, 0.1,
        ];
        let u = [11.0, 0.05, -0.03, 0.02];
        let w = Wrench {
            force: [0.1, 0.0, -0.2],
            torque: [0.0, 0.01, 0.0],
        };
        let a = rk4_step(&d, &x, &Trig::of(&x), &u, &w, 1e-3);
        let b = rk4_step_reference(&d, &x, &u, &w, 1e-3);
        for i in 0..N_STATES {
            assert!(
                (a[i] - b[i]).abs() <= 1e-15 * (1.0 + b[i].abs()),
                "state {i}: {} vs {}",
                a[i],
                b[i]
            );
        }
    }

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
        assert!(
            (o1 - 4.0).abs() < 0.15 && (o2 - 4.0).abs() < 0.15,
            "orders {o1} {o2}"
        );
    }
}
