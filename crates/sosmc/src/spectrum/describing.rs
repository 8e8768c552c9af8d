//! Chattering, predicted: the limit cycle of one sliding channel by the
//! describing function, on the loop linearised at hover (derivation in
//! docs/model.md, "Chattering predicted").
//!
//! Split at the switching term v = ε·sat(s/Φ) of one channel (x–θ: s3 into
//! u3; y–φ: s4 into u2), everything else is linear at hover: Ẋ = A0·X + B·u_a,
//! u = K·X + e_i·g·v, s = C·X (A0, B, K by central differences as in
//! [`crate::margins`]; the other channels' switching terms linear with slope
//! ε/Φ, or left out when Φ = 0). Between the law and the rotors every input
//! passes through
//!
//! ```text
//! a(jω) = Z(jω)·e^{−jωD}/(1 + jωτ),   Z(jω) = (1 − e^{−jωT})/(jωT)
//! ```
//!
//! (T the control period, whose zero-order hold Z is the sampled law's first
//! harmonic; D the delay; τ the rotor lag, linearised: δω² lags δω²_d as δω
//! lags δω_d; with a τ per rotor, their mean ¼·Σ τ_i). With M(jω) = jωI − A0 − a·B·K the signal v sees
//!
//! ```text
//! s = −P(jω)·v,   P(jω) = −a(jω)·(g·C)·M(jω)⁻¹·b_i
//! ```
//!
//! (for the ideal loop at low frequency P = 1/(jω + n), the reaching law's
//! own ṡ = −n·s − v). A sinusoid s = A·sin ωt through the nonlinearity has
//! the first harmonic N(A)·A·sin ωt, and the harmonic balance 1 + P(jω)·N(A) = 0
//! asks for P real and negative (N is real for both nonlinearities):
//!
//! ```text
//! relay (Φ = 0):       N(A) = 4ε/(πA)                 ⇒  A = 4ε·|P(jω_c)|/π
//! saturation (Φ > 0):  N(A) = k                        (A ≤ Φ, k = ε/Φ)
//!                      N(A) = (2k/π)(asin r + r√(1 − r²)),  r = Φ/A  (A > Φ)
//!                      ⇒ N(A) = 1/|P(jω_c)|, a cycle only if k·|P(jω_c)| > 1
//! ```
//!
//! at a phase crossover ω_c (Im P = 0, Re P < 0), searched on 4,000
//! log-spaced frequencies from 0.05 Hz up to the control rate's Nyquist π/T
//! and bisected; of several, the one with the largest |P| (the outer
//! intersection, the stable cycle). A sampled loop cannot cycle faster than
//! twice its period: when the phase of P has not reached −π by π/T, the
//! prediction is the half-rate cycle at π/T (`half_rate`), its amplitude
//! from |P(jπ/T)|. The commanded u_i's first harmonic is
//! |g·(1 + a·K_i·M⁻¹·b_i)|·N(A)·A.
//!
//! **Relay, all harmonics.** The describing function keeps the first
//! harmonic only. For the relay the switching condition can be written with
//! all of them (Tsypkin's): v = ε·sign(s) is the square wave
//! (4ε/π)·Σ_{k odd} sin(kωt)/k, so s = −P·v is zero at the switching instant
//! t = 0 when
//!
//! ```text
//! Σ_{k odd} Im P(jkω)/k = 0      (k = 1 alone: the describing function's Im P = 0)
//! ```
//!
//! which is exact for the continuous loop; `exact` is its zero nearest the
//! describing function's (searched within a factor 2 of it), with the first harmonic's amplitudes there.
//!
//! Assumptions, as in any describing-function analysis: the loop filters
//! the harmonics (the motors' lag does), the channel is alone (at ψ ≠ 0 the
//! x–θ and y–φ chains couple and each chatters into the other's loop), the
//! motors stay off their limits, and the sampled law is read as its ZOH's
//! first harmonic (a sampled relay's half-period is a whole number of
//! periods, which the continuous prediction ignores).

use crate::control::sosmc::Sosmc;
use crate::linearize::HoverPoint;
use crate::margins::split_loop;
use crate::scenario::{ControllerKind, Scenario, ScenarioError};
use nalgebra::{Complex as C64, DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// The channels predicted: name, input index (u2 = 1, u3 = 2), sliding
/// variable index (s3 = 2, s4 = 3), reaching-law gain index (ε3 = 2, ε4 = 3).
pub const CHANNELS: [(&str, usize, usize, usize); 2] = [("x-theta", 2, 2, 2), ("y-phi", 1, 3, 3)];

/// A predicted limit cycle.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Cycle {
    /// Frequency, Hz, and ω = 2πf, rad/s.
    pub freq: f64,
    pub omega: f64,
    /// First-harmonic amplitude A of the sliding variable.
    pub amplitude_s: f64,
    /// First-harmonic amplitude of the commanded input (u3 or u2).
    pub amplitude_u: f64,
    /// True when the prediction is the half-rate cycle at π/T (module doc).
    pub half_rate: bool,
}

/// One channel's prediction.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Prediction {
    /// `x-theta` or `y-phi`.
    pub channel: String,
    /// `relay` (Φ = 0) or `saturation`.
    pub nonlinearity: String,
    /// The phase crossover used, Hz, and |P| there (None: no crossover below π/T).
    pub crossover: Option<f64>,
    pub gain: Option<f64>,
    /// The limit cycle, or None when the linear part never meets −1/N(A).
    pub cycle: Option<Cycle>,
    /// The relay's cycle by Tsypkin's condition, all odd harmonics kept
    /// (module doc); None for the saturation and the half-rate cycle.
    #[serde(default)]
    pub exact: Option<Cycle>,
}

/// The predictions for both channels, at hover on `pose`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Predicted {
    /// (x, y, z, ψ) of the hover point.
    pub pose: [f64; 4],
    pub x_theta: Prediction,
    pub y_phi: Prediction,
}

/// The actuator path a(jω) of the module doc: period `t`, delay `d`, lag `tau` (s).
pub fn actuator(w: f64, t: f64, d: f64, tau: f64) -> C64<f64> {
    let j = C64::new(0.0, 1.0);
    let zoh = if w * t > 0.0 {
        (C64::new(1.0, 0.0) - (-j * w * t).exp()) / (j * w * t)
    } else {
        C64::new(1.0, 0.0)
    };
    zoh * (-j * w * d).exp() / (C64::new(1.0, 0.0) + j * w * tau)
}

/// The linear part seen by one channel's switching term.
pub struct Channel {
    a0: DMatrix<f64>,
    b: DMatrix<f64>,
    k: DMatrix<f64>,
    /// g·C, the row ∂u_i/∂X of the switching term at unit slope.
    gc: DVector<f64>,
    /// g = ∂u_i/∂v.
    g: f64,
    input: usize,
    t: f64,
    d: f64,
    tau: f64,
}

impl Channel {
    /// P(jω) and u_i/v at ω (module doc); None where M is singular.
    pub fn response(&self, w: f64) -> Option<(C64<f64>, C64<f64>)> {
        let n = self.a0.nrows();
        let a = actuator(w, self.t, self.d, self.tau);
        let bk = &self.b * &self.k;
        let m = DMatrix::from_fn(n, n, |i, j| {
            let d = if i == j {
                C64::new(0.0, w)
            } else {
                C64::new(0.0, 0.0)
            };
            d - C64::new(self.a0[(i, j)], 0.0) - a * bk[(i, j)]
        });
        let bi = DVector::from_fn(n, |r, _| C64::new(self.b[(r, self.input)], 0.0));
        let x = m.lu().solve(&bi)?;
        let dot = |row: &dyn Fn(usize) -> f64| {
            (0..n).fold(C64::new(0.0, 0.0), |acc, j| acc + x[j] * row(j))
        };
        let p = -a * dot(&|j| self.gc[j]);
        let u =
            C64::new(self.g, 0.0) * (C64::new(1.0, 0.0) + a * dot(&|j| self.k[(self.input, j)]));
        Some((p, u))
    }
}

/// The loop seen by channel `ch` (an index of [`CHANNELS`]) of a validated
/// SOSMC scenario at hover on `pose`.
pub fn channel(sc: &Scenario, pose: [f64; 4], ch: usize) -> Result<Channel, ScenarioError> {
    let (_, input, si, ei) = CHANNELS[ch];
    let phi = sc.controller.gains.boundary_layer;
    // K without this channel's switching; the others' linear (Φ > 0) or left out.
    let mut without = sc.clone();
    let gains = &mut without.controller.gains;
    if phi > 0.0 {
        gains.eps[ei] = 0.0;
    } else {
        gains.eps = [0.0; 4];
        gains.boundary_layer = 1.0;
    }
    // The same with this channel's switching at slope 1: ε_i = Φ (Φ = 1 when
    // it was 0), so that the rows differ by g·C.
    let mut with = without.clone();
    with.controller.gains.eps[ei] = with.controller.gains.boundary_layer;
    let l0 = split_loop(&without, pose)?;
    let l1 = split_loop(&with, pose)?;
    let n = l0.n();
    let gc = DVector::from_fn(n, |j, _| l1.k[input][j] - l0.k[input][j]);
    // C by central differences of the law's s_i; g = (g·C)·C / |C|².
    let c = &without.controller;
    let mut ctl = Sosmc::new(&c.model, c.gains, c.placement);
    let hp = HoverPoint::new(&without, &ctl, pose);
    let h = 1e-6;
    let cvec: Vec<f64> = (0..n)
        .map(|j| {
            let (mut xp, mut xm) = (hp.x0.clone(), hp.x0.clone());
            xp[j] += h;
            xm[j] -= h;
            (hp.sliding(&mut ctl, &xp)[si] - hp.sliding(&mut ctl, &xm)[si]) / (2.0 * h)
        })
        .collect();
    let cc: f64 = cvec.iter().map(|v| v * v).sum();
    let g = if cc > 0.0 {
        (0..n).map(|j| gc[j] * cvec[j]).sum::<f64>() / cc
    } else {
        0.0
    };
    let m = &sc.mixer;
    let lp = crate::actuation::Loop::new(sc);
    let (t, d) = match &lp {
        Some(l) => (l.period as f64 * sc.dt, l.delay as f64 * sc.dt),
        None => (sc.dt, 0.0),
    };
    Ok(Channel {
        a0: DMatrix::from_fn(n, n, |i, j| l0.a0[i][j]),
        b: DMatrix::from_fn(n, 4, |i, j| l0.b[i][j]),
        k: DMatrix::from_fn(4, n, |i, j| l0.k[i][j]),
        gc,
        g,
        input,
        t,
        d,
        // Unequal rotors: the mean lag (the channel mixes all four).
        tau: m.motor.map_or(0.0, |mo| mo.tau.mean()),
    })
}

/// N(A) of ε·sat(s/Φ) (the relay when Φ = 0), module doc.
pub fn describing_gain(eps: f64, phi: f64, a: f64) -> f64 {
    if phi <= 0.0 {
        return 4.0 * eps / (core::f64::consts::PI * a);
    }
    let k = eps / phi;
    if a <= phi {
        return k;
    }
    let r = phi / a;
    2.0 * k / core::f64::consts::PI * (libm::asin(r) + r * libm::sqrt(1.0 - r * r))
}

/// The amplitude A with N(A) = `target` for the saturation (N falls from k
/// at A = Φ towards 0), by bisection on log A; None when target ≥ k.
fn saturation_amplitude(eps: f64, phi: f64, target: f64) -> Option<f64> {
    if target >= eps / phi || target <= 0.0 {
        return None;
    }
    let (mut lo, mut hi) = (phi, phi);
    while describing_gain(eps, phi, hi) > target {
        hi *= 2.0;
        if hi > 1e12 * phi {
            return None;
        }
    }
    for _ in 0..200 {
        let mid = libm::sqrt(lo * hi);
        if describing_gain(eps, phi, mid) > target {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-13 * hi {
            break;
        }
    }
    Some(libm::sqrt(lo * hi))
}

/// Odd harmonics kept in Tsypkin's sum (its terms fall as 1/k³ once past
/// the lag's and the hold's corners: at 250 Hz with τ = 30 ms the frequency
/// moves by less than 0.01 Hz past k = 21).
pub const TSYPKIN_HARMONICS: usize = 61;

/// Σ_{k odd ≤ 61} Im P(jkω)/k: zero at a relay's symmetric cycle.
fn tsypkin_sum(l: &Channel, w: f64) -> Option<f64> {
    (1..=TSYPKIN_HARMONICS)
        .step_by(2)
        .map(|k| l.response(k as f64 * w).map(|(p, _)| p.im / k as f64))
        .sum()
}

/// The zero of Tsypkin's sum nearest (in log ω) to the describing
/// function's ω `near`, searched on 200 log-spaced points over
/// [near/2, min(2·near, `w_hi`)] and bisected.
fn tsypkin_omega(l: &Channel, w_hi: f64, near: f64) -> Option<f64> {
    let f = |w: f64| tsypkin_sum(l, w).unwrap_or(0.0);
    let (lo, hi) = (0.5 * near, (2.0 * near).min(w_hi));
    let ws: Vec<f64> = (0..200)
        .map(|i| lo * libm::pow(hi / lo, f64::from(i) / 199.0))
        .collect();
    let mut best: Option<f64> = None;
    let mut prev = f(ws[0]);
    for i in 1..ws.len() {
        let cur = f(ws[i]);
        if (cur > 0.0) != (prev > 0.0) {
            let (mut a, mut b) = (ws[i - 1], ws[i]);
            let fa = prev > 0.0;
            for _ in 0..100 {
                let m = libm::sqrt(a * b);
                if (f(m) > 0.0) == fa {
                    a = m;
                } else {
                    b = m;
                }
                if b - a <= 1e-12 * b {
                    break;
                }
            }
            let w = libm::sqrt(a * b);
            let far = |x: f64| libm::log(x / near).abs();
            if best.is_none_or(|bw| far(w) < far(bw)) {
                best = Some(w);
            }
        }
        prev = cur;
    }
    best
}

/// Frequencies searched: from 0.05 Hz, 4,000 log-spaced points up to π/T.
const GRID: usize = 4000;
const F_LO: f64 = 0.05;

/// The prediction for channel `ch` of a validated SOSMC scenario.
pub fn predict_channel(
    sc: &Scenario,
    pose: [f64; 4],
    ch: usize,
) -> Result<Prediction, ScenarioError> {
    let l = channel(sc, pose, ch)?;
    let gains = &sc.controller.gains;
    let (name, _, _, ei) = CHANNELS[ch];
    let (eps, phi) = (gains.eps[ei], gains.boundary_layer);
    let w_lo = 2.0 * core::f64::consts::PI * F_LO;
    let w_hi = core::f64::consts::PI / l.t;
    let ws: Vec<f64> = (0..GRID)
        .map(|i| w_lo * libm::pow(w_hi / w_lo, i as f64 / (GRID - 1) as f64))
        .collect();
    let im = |w: f64| l.response(w).map_or(0.0, |(p, _)| p.im);
    let mut best: Option<(f64, f64)> = None; // (ω, |P|)
    let mut prev = l.response(ws[0]).map(|r| r.0);
    for i in 1..GRID {
        let cur = l.response(ws[i]).map(|r| r.0);
        if let (Some(p), Some(q)) = (prev, cur)
            && (p.im > 0.0) != (q.im > 0.0)
        {
            let (mut a, mut b) = (ws[i - 1], ws[i]);
            let fa = p.im > 0.0;
            for _ in 0..100 {
                let m = libm::sqrt(a * b);
                if (im(m) > 0.0) == fa {
                    a = m;
                } else {
                    b = m;
                }
                if b - a <= 1e-12 * b {
                    break;
                }
            }
            let w = libm::sqrt(a * b);
            if let Some((pw, _)) = l.response(w)
                && pw.re < 0.0
                && best.is_none_or(|(_, g)| pw.re.abs() > g)
            {
                best = Some((w, pw.re.abs()));
            }
        }
        prev = cur;
    }
    let two_pi = 2.0 * core::f64::consts::PI;
    let (w, gain, half_rate) = match best {
        Some((w, g)) => (w, g, false),
        None => match l.response(w_hi) {
            Some((p, _)) => (w_hi, p.norm(), true),
            None => (w_hi, 0.0, true),
        },
    };
    let amp = if phi <= 0.0 {
        (gain > 0.0).then(|| 4.0 * eps * gain / core::f64::consts::PI)
    } else {
        saturation_amplitude(eps, phi, 1.0 / gain)
    };
    let cycle = amp.and_then(|a| {
        let (_, u) = l.response(w)?;
        Some(Cycle {
            freq: w / two_pi,
            omega: w,
            amplitude_s: a,
            amplitude_u: u.norm() * describing_gain(eps, phi, a) * a,
            half_rate,
        })
    });
    let exact = match cycle {
        Some(c) if phi <= 0.0 && !c.half_rate => tsypkin_omega(&l, w_hi, c.omega).and_then(|w| {
            let (p, u) = l.response(w)?;
            let a = 4.0 * eps * p.norm() / core::f64::consts::PI;
            Some(Cycle {
                freq: w / two_pi,
                omega: w,
                amplitude_s: a,
                amplitude_u: u.norm() * describing_gain(eps, 0.0, a) * a,
                half_rate: false,
            })
        }),
        _ => None,
    };
    Ok(Prediction {
        channel: name.into(),
        nonlinearity: if phi > 0.0 { "saturation" } else { "relay" }.into(),
        crossover: best.map(|(w, _)| w / two_pi),
        gain: best.map(|(_, g)| g),
        cycle,
        exact,
    })
}

/// Both channels' predictions for a SOSMC scenario at hover on `pose`; None
/// for another controller (no switching term to describe).
pub fn predict(sc: &Scenario, pose: [f64; 4]) -> Result<Option<Predicted>, ScenarioError> {
    sc.validate()?;
    if sc.controller.kind != ControllerKind::Sosmc {
        return Ok(None);
    }
    Ok(Some(Predicted {
        pose,
        x_theta: predict_channel(sc, pose, 0)?,
        y_phi: predict_channel(sc, pose, 1)?,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    const HOVER: [f64; 4] = [0.6, 0.6, 0.5, 0.0];

    /// The ideal loop's channel is the reaching law itself: P(jω)·(jω + n) =
    /// Z(jω) (the step's hold), so within 1e-4 of 1 at 1 rad/s; and g is
    /// ∂u3/∂v = Jy/(l·c3) with c3 = 1.
    #[test]
    fn the_ideal_channel_is_the_reaching_law() {
        let sc = Scenario::default();
        let l = channel(&sc, HOVER, 0).expect("valid");
        let (p, _) = l.response(1.0).expect("regular");
        let n = sc.controller.gains.n[2];
        let r = p * C64::new(n, 1.0);
        assert!((r - C64::new(1.0, 0.0)).norm() < 1e-4, "{r}");
        let m = &sc.controller.model;
        assert!((l.g - m.jy / m.l).abs() < 1e-6 * l.g, "{}", l.g);
    }

    /// The relay's N(A)·A is the square wave's fundamental 4ε/π, and the
    /// saturation's N runs from k at A = Φ to the relay's far above it.
    #[test]
    fn describing_gains() {
        let pi = core::f64::consts::PI;
        assert!((describing_gain(0.5, 0.0, 2.0) * 2.0 - 2.0 / pi).abs() < 1e-15);
        assert_eq!(describing_gain(0.5, 0.05, 0.01), 10.0);
        let far = describing_gain(0.5, 0.05, 500.0);
        assert!((far / describing_gain(0.5, 0.0, 500.0) - 1.0).abs() < 1e-6);
        let a = saturation_amplitude(0.5, 0.05, 5.0).expect("below k");
        assert!((describing_gain(0.5, 0.05, a) - 5.0).abs() < 1e-9);
        assert!(saturation_amplitude(0.5, 0.05, 10.0).is_none());
    }

    /// The ideal loop: with Φ = 0 the half-rate cycle (500 Hz at dt = 1 ms),
    /// with Φ = 0.05 none.
    #[test]
    fn the_ideal_loop_predicts_the_half_rate_flip_only_for_the_relay() {
        let mut sc = Scenario::default();
        sc.controller.gains.boundary_layer = 0.0;
        let p = predict(&sc, HOVER).expect("valid").expect("sosmc");
        let c = p.x_theta.cycle.expect("a cycle");
        assert!((c.freq - 500.0).abs() < 5.0, "{c:?}");
        // The relay's fundamental through the law's gain g = Jy/l: 4·ε3·g/π.
        let m = &sc.controller.model;
        let want = 4.0 * 0.5 * m.jy / m.l / core::f64::consts::PI;
        assert!((c.amplitude_u - want).abs() < 0.01 * want, "{c:?}");
        sc.controller.gains.boundary_layer = 0.05;
        let p = predict(&sc, HOVER).expect("valid").expect("sosmc");
        assert!(p.x_theta.cycle.is_none(), "{p:?}");
    }
}
