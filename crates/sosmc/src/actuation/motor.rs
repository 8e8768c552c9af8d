//! Rotor dynamics: a first-order lag on each rotor's speed, with speed limits
//! and an optional slew limit. The mixer's ω² is what a motor is asked for;
//! the thrust and torques follow the ω² it delivers.
//!
//! Over one integration step the demand is held (it comes from the held
//! control), so each rotor obeys
//!
//! ```text
//! ω̇ = clamp((ω_d − ω)/τ, −r, r),   ω_d = clamp(√max(ω²_d, 0), ω_min, ω_max)
//! ```
//!
//! (r the slew limit, ∞ without one), solved here in closed form. With
//! Δ = ω_d − ω₀ and σ = sign Δ, the rate is clamped while |Δ|/τ > r: ω ramps
//! at σ·r until the gap has shrunk to r·τ, at t₁ = (|Δ| − r·τ)/r, and decays
//! exponentially after:
//!
//! ```text
//! |Δ| ≤ r·τ:        ω(t) = ω_d − Δ·e^{−t/τ}
//! |Δ| > r·τ, t ≤ t₁: ω(t) = ω₀ + σ·r·t
//! |Δ| > r·τ, t > t₁: ω(t) = ω_d − σ·r·τ·e^{−(t − t₁)/τ}
//! ```
//!
//! Being exact, this is stable for any τ > 0 however small against the step,
//! so τ → 0 approaches the instant rotors. The rotor speeds are part of the
//! simulated state, carried from step to step. Each rotor has its own τ
//! ([`Tau`]: one number for all four, or four). The plant's RK4 sees the mean
//! of the delivered ω²(t) over each half of the step ([`Lag::mean_sq`],
//! `super::Loop::step`), so the impulse of the thrust over the step is exact
//! however fast the lag.

pub use crate::loop_config::MotorConfig;
use crate::loop_config::Tau;

impl MotorConfig {
    /// Rotor `i`'s lag: its τ and the common slew limit.
    #[inline]
    pub fn rotor(&self, i: usize) -> Lag {
        Lag {
            tau: self.tau.get(i),
            slew: self.slew,
        }
    }
}

/// One rotor's lag: ω̇ = clamp((ω_d − ω)/τ, −r, r) (module doc).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lag {
    /// Time constant, s.
    pub tau: f64,
    /// Largest |ω̇|, rad/s² (`None`: unlimited).
    pub slew: Option<f64>,
}

impl Lag {
    /// ω(t) of the rotor from ω₀ at t = 0 towards a held `target` (module doc).
    #[inline]
    pub fn speed_at(&self, w0: f64, target: f64, t: f64) -> f64 {
        let tau = self.tau;
        let gap = target - w0;
        if let Some(r) = self.slew {
            let ramp_gap = r * tau;
            let mag = gap.abs();
            if mag > ramp_gap {
                let sigma = if gap < 0.0 { -1.0 } else { 1.0 };
                let t1 = (mag - ramp_gap) / r;
                if t <= t1 {
                    return w0 + sigma * r * t;
                }
                return target - sigma * ramp_gap * libm::exp(-(t - t1) / tau);
            }
        }
        target - gap * libm::exp(-t / tau)
    }

    /// The mean of ω(t)² over [a, b] (0 ≤ a < b), from ω₀ at t = 0 towards a
    /// held `target`: (P(b) − P(a))/(b − a) with P a primitive of ω², piecewise
    /// as ω is (module doc; G = σ·min(|Δ|, r·τ) the gap left at t₁):
    ///
    /// ```text
    /// ramp:        P(t) = ((ω₀ + σ·r·t)³ − ω₀³)/(3σ·r)
    /// exponential: P(t) = P(t₁) + E(t) − E(t₁),
    ///              E(t) = ω_d²·t + 2ω_d·G·τ·e^{−(t−t₁)/τ} − G²·(τ/2)·e^{−2(t−t₁)/τ}
    /// ```
    pub fn mean_sq(&self, w0: f64, target: f64, a: f64, b: f64) -> f64 {
        let tau = self.tau;
        let gap = target - w0;
        let sigma = if gap < 0.0 { -1.0 } else { 1.0 };
        // The ramp's rate and end, and the gap left when it ends.
        let (rate, t1, g) = match self.slew {
            Some(r) if gap.abs() > r * tau => (r, (gap.abs() - r * tau) / r, sigma * r * tau),
            _ => (0.0, 0.0, gap),
        };
        let ramp = |t: f64| {
            let w = w0 + sigma * rate * t;
            (w * w * w - w0 * w0 * w0) / (3.0 * sigma * rate)
        };
        let e = |t: f64| {
            let q = libm::exp(-(t - t1) / tau);
            target * target * t + 2.0 * target * g * tau * q - g * g * 0.5 * tau * q * q
        };
        let p = |t: f64| {
            if rate > 0.0 && t <= t1 {
                ramp(t)
            } else {
                let at_t1 = if rate > 0.0 { ramp(t1) } else { 0.0 };
                at_t1 + e(t) - e(t1)
            }
        };
        (p(b) - p(a)) / (b - a)
    }
}

/// The four rotors' delivered speeds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rotors {
    pub cfg: MotorConfig,
    /// Each rotor's lag (from `cfg`).
    lags: [Lag; 4],
    /// ω at the current step's start, rad/s.
    pub omega: [f64; 4],
    /// The held target speeds over the current step, rad/s.
    pub target: [f64; 4],
    /// False until the first demand sets the speeds.
    started: bool,
}

impl Rotors {
    /// Rotors that start at the speeds the first demand asks for: the run
    /// starts in the state the first command would hold, as the instant
    /// rotors do.
    pub fn new(cfg: MotorConfig) -> Self {
        Self {
            cfg,
            lags: std::array::from_fn(|i| cfg.rotor(i)),
            omega: [0.0; 4],
            target: [0.0; 4],
            started: false,
        }
    }

    /// Takes the demand ω²_d for the step starting now; returns the ω² delivered now.
    pub fn demand(&mut self, omega_sq: &[f64; 4]) -> [f64; 4] {
        self.target = omega_sq.map(|v| self.cfg.target(v));
        if !self.started {
            self.omega = self.target;
            self.started = true;
        }
        self.omega.map(|w| w * w)
    }

    /// Delivered ω² at `t` seconds into the step.
    pub fn omega_sq_at(&self, t: f64) -> [f64; 4] {
        std::array::from_fn(|i| {
            let w = self.lags[i].speed_at(self.omega[i], self.target[i], t);
            w * w
        })
    }

    /// Mean delivered ω² over [a, b] seconds into the step.
    pub fn mean_omega_sq(&self, a: f64, b: f64) -> [f64; 4] {
        std::array::from_fn(|i| self.lags[i].mean_sq(self.omega[i], self.target[i], a, b))
    }

    /// The mean delivered ω² over each half of a step of `h` seconds:
    /// [`Rotors::mean_omega_sq`] over [0, h/2] and [h/2, h], from `decay`'s
    /// constants (rotor i's in `decay[i]`) when they are of this `h` and there
    /// is no slew limit.
    pub fn half_step_means(&self, h: f64, decay: &[StepDecay; 4]) -> [[f64; 4]; 2] {
        if self.cfg.slew.is_some() || decay[0].h != h {
            return [
                self.mean_omega_sq(0.0, 0.5 * h),
                self.mean_omega_sq(0.5 * h, h),
            ];
        }
        let mut out = [[0.0; 4]; 2];
        for (i, dc) in decay.iter().enumerate() {
            let (wd, g) = (self.target[i], self.target[i] - self.omega[i]);
            let lin = 2.0 * wd * g * dc.tau;
            let quad = g * g * 0.5 * dc.tau;
            // (E(b) − E(a))/(h/2) less ω_d², E of `Lag::mean_sq`.
            out[0][i] = wd * wd + (lin * dc.d1 - quad * dc.d1_sq) * dc.inv_half;
            out[1][i] = wd * wd + (lin * dc.d2 - quad * dc.d2_sq) * dc.inv_half;
        }
        out
    }

    /// Moves the rotors to the end of a step of `h` seconds.
    pub fn advance(&mut self, h: f64) {
        for i in 0..4 {
            self.omega[i] = self.lags[i].speed_at(self.omega[i], self.target[i], h);
        }
    }

    /// [`Rotors::advance`] with `decay`'s constants when they apply (as in
    /// [`Rotors::half_step_means`]): ω(h) = ω_d − Δ·e^{−h/τ}, e^{−h/τ} = 1 + d1_sq.
    pub fn advance_step(&mut self, h: f64, decay: &[StepDecay; 4]) {
        if self.cfg.slew.is_some() || decay[0].h != h {
            return self.advance(h);
        }
        for (i, dc) in decay.iter().enumerate() {
            let e = 1.0 + dc.d1_sq;
            self.omega[i] = self.target[i] - (self.target[i] - self.omega[i]) * e;
        }
    }
}

/// The exponentials of one step of `h` under a lag τ without slew limit,
/// computed once per run: with q = e^{−h/(2τ)} (from expm1, exact near 1),
/// d1 = q − 1, d2 = q² − q (the changes of e^{−t/τ} over each half) and
/// d1_sq, d2_sq those of e^{−2t/τ}.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepDecay {
    h: f64,
    tau: f64,
    inv_half: f64,
    d1: f64,
    d2: f64,
    d1_sq: f64,
    d2_sq: f64,
}

impl StepDecay {
    /// The four rotors' constants, rotor i's from τ_i.
    pub fn per_rotor(tau: &Tau, h: f64) -> [Self; 4] {
        std::array::from_fn(|i| Self::new(tau.get(i), h))
    }

    pub fn new(tau: f64, h: f64) -> Self {
        let m = libm::expm1(-0.5 * h / tau);
        let q = 1.0 + m;
        let d2 = q * m;
        Self {
            h,
            tau,
            inv_half: 2.0 / h,
            d1: m,
            d2,
            // q² − 1 = m(2 + m); q⁴ − q² = q²·(q² − 1).
            d1_sq: m * (2.0 + m),
            d2_sq: q * q * m * (2.0 + m),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// Against a fine forward-Euler integration of ω̇ = clamp((ω_d − ω)/τ, −r, r),
    /// rising and falling, ramp-limited and not.
    #[test]
    fn the_closed_form_solves_the_lag_with_a_slew_limit() {
        let cfg = MotorConfig {
            slew: Some(500.0),
            ..MotorConfig::lag(0.02)
        };
        for (w0, wd) in [(0.0, 30.0), (30.0, 1.0), (5.0, 6.0), (6.0, 5.0)] {
            let mut w = w0;
            let h = 1e-6;
            for k in 1..=100_000 {
                w += h * ((wd - w) / cfg.tau.get(0)).clamp(-500.0, 500.0);
                if k % 10_000 == 0 {
                    let exact = cfg.rotor(0).speed_at(w0, wd, k as f64 * h);
                    assert!(
                        (exact - w).abs() < 2e-3,
                        "{w0}→{wd} at step {k}: {exact} vs {w}"
                    );
                }
            }
        }
    }

    /// A step in demand, carried over many steps: ω² at every step end is the
    /// lag's closed form (ω_d − (ω_d − ω₀)·e^{−t/τ})², and the stage values
    /// within a step lie on it too.
    #[test]
    fn the_delivered_omega_squared_follows_the_lag_for_a_step() {
        let tau = 0.02;
        let mut r = Rotors::new(MotorConfig::lag(tau));
        let w0 = [1.0, 2.0, 3.0, 4.0];
        r.demand(&w0.map(|w| w * w));
        let wd = [3.0, 1.0, 5.0, 0.5];
        let h = 1e-3;
        for k in 0..200 {
            let now = r.demand(&wd.map(|w| w * w));
            for i in 0..4 {
                let t = k as f64 * h;
                let want = wd[i] - (wd[i] - w0[i]) * libm::exp(-t / tau);
                assert!((now[i] - want * want).abs() < 1e-12, "k {k} rotor {i}");
                let mid = r.omega_sq_at(0.5 * h)[i];
                let want_mid = wd[i] - (wd[i] - w0[i]) * libm::exp(-(t + 0.5 * h) / tau);
                assert!(
                    (mid - want_mid * want_mid).abs() < 1e-12,
                    "k {k} rotor {i} mid"
                );
            }
            r.advance(h);
        }
        // After 10 τ the gap is e^{-10} of the step.
        for i in 0..4 {
            assert!((r.omega[i] - wd[i]).abs() < 5e-5 * (wd[i] - w0[i]).abs());
        }
    }

    /// The closed-form mean of ω² against a fine midpoint sum of ω(t)², over
    /// intervals within the ramp, across its end and in the exponential tail.
    #[test]
    fn the_mean_of_omega_squared_is_the_integral_of_the_closed_form() {
        for slew in [None, Some(500.0)] {
            let cfg = MotorConfig {
                slew,
                ..MotorConfig::lag(0.02)
            };
            for (w0, wd) in [(0.0, 30.0), (30.0, 1.0), (5.0, 6.0), (6.0, 5.0)] {
                for (a, b) in [(0.0, 0.01), (0.01, 0.05), (0.0, 0.2), (0.05, 0.2)] {
                    let m = 20_000;
                    let h = (b - a) / m as f64;
                    let sum: f64 = (0..m)
                        .map(|i| {
                            let w = cfg.rotor(0).speed_at(w0, wd, a + (i as f64 + 0.5) * h);
                            w * w
                        })
                        .sum();
                    let want = sum / m as f64;
                    let got = cfg.rotor(0).mean_sq(w0, wd, a, b);
                    assert!(
                        (got - want).abs() < 1e-6 * (1.0 + want),
                        "{slew:?} {w0}→{wd} over [{a}, {b}]: {got} vs {want}"
                    );
                }
            }
        }
    }

    /// The per-run constants give the means [`MotorConfig::mean_sq`] gives.
    #[test]
    fn the_precomputed_half_step_means_agree_with_the_closed_form() {
        for tau in [1e-5, 1e-3, 0.02, 5.0] {
            let h = 1e-3;
            let decay = StepDecay::per_rotor(&Tau::uniform(tau), h);
            let mut r = Rotors::new(MotorConfig::lag(tau));
            r.demand(&[1.0, 4.0, 9.0, 0.25]);
            r.demand(&[9.0, 1.0, 2.0, 0.0]);
            let fast = r.half_step_means(h, &decay);
            let slow = [r.mean_omega_sq(0.0, 0.5 * h), r.mean_omega_sq(0.5 * h, h)];
            // The general form loses ~1e-11 to cancellation when τ ≫ h; the
            // per-run constants (from expm1) do not.
            for (f, s) in fast.iter().flatten().zip(slow.iter().flatten()) {
                assert!(
                    (f - s).abs() <= 1e-10 * (1.0 + s.abs()),
                    "τ {tau}: {f} vs {s}"
                );
            }
            if tau == 5.0 {
                // ∫ (3 − 2e^{−t/5})² dt / (h/2) over [0, h/2], to 40 digits elsewhere.
                let exact = 1.000_200_006_665_833_4;
                assert!((fast[0][0] - exact).abs() < 4e-16, "{}", fast[0][0]);
            }
            let mut by_exp = r;
            by_exp.advance(h);
            r.advance_step(h, &decay);
            for (f, s) in r.omega.iter().zip(&by_exp.omega) {
                assert!(
                    (f - s).abs() <= 1e-14 * (1.0 + s.abs()),
                    "τ {tau}: {f} vs {s}"
                );
            }
        }
    }

    #[test]
    fn limits_clamp_the_target() {
        let cfg = MotorConfig {
            omega_min: Some(1.0),
            omega_max: Some(3.0),
            ..MotorConfig::lag(0.01)
        };
        assert_eq!(cfg.target(-4.0), 1.0);
        assert_eq!(cfg.target(16.0), 3.0);
        assert_eq!(cfg.target(4.0), 2.0);
        assert!(cfg.target(f64::NAN).is_nan(), "a NaN demand stays NaN");
        assert_eq!(cfg.rotor(0).speed_at(2.0, 2.0, 0.3), 2.0);
    }
}
