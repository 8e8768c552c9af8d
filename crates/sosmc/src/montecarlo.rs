//! Monte Carlo robustness: the same controllers flown on plants drawn around
//! nominal.
//!
//! Draw d scales the plant's mass, three inertias and six drag coefficients by
//! independent factors uniform in [1 − s, 1 + s] (s the spread), optionally
//! adds a constant horizontal wind force uniform over the disc of radius W, and
//! optionally a fresh measurement-noise seed. The controller keeps its nominal
//! model (`controller.model`), which is the point: it is designed for one
//! plant and flies another.
//!
//! Every variant (a preset, a controller) flies every draw: run k is draw
//! ⌊k / V⌋ of variant k mod V, so the variants meet the same plants. Draw d's
//! numbers come from PCG32 stream d of the master seed alone, so any run can
//! be recomputed on its own (a shard, a worker, a click in the lab) and a
//! different spread or wind leaves the other draws' random numbers as they were.
//!
//! With a motor-τ spread s_τ > 0 each rotor's lag τ_i is scaled too, by its
//! own factor uniform in [1 − s_τ, 1 + s_τ]. Those four numbers are drawn
//! after all the others of the draw, so a study without it (s_τ = 0, the
//! default) draws and flies exactly what it did before the option existed,
//! and its rows carry no τ columns ([`MonteCarlo::param_columns`]).
//! The loop's other spreads (an extra delay, a factor on the sensors'
//! noises, the control period) are drawn after those, in that order, for
//! the same reason.
//!
//! The control period's spread models a fleet of flight controllers whose
//! loops do not all run at the design rate (another board, another load):
//! draw d's period is the scenario's k steps scaled by a factor uniform in
//! [1 − s_T, 1 + s_T] and rounded to a whole number of steps,
//! k_d = max(round(k·f), k_min), because the sampled loop holds its output
//! over whole integration steps (`mixer.control_period`); k_min is 1, or
//! the least whole period longer than the scenario's jitter, which must stay
//! shorter than the period.

use crate::job::{Job, Variant};
use crate::noise::Pcg32;
use serde::{Deserialize, Serialize};

/// Largest spread, %: beyond it a factor 1 − s could make a mass or inertia
/// vanish.
pub const MAX_SPREAD_PCT: f64 = 90.0;

/// Most runs (draws × variants) in one study.
pub const MAX_RUNS: usize = 10_000_000;

/// The parameter columns of a Monte Carlo row, in order.
pub const PARAM_COLUMNS: [&str; 14] = [
    "draw",
    "m",
    "jx",
    "jy",
    "jz",
    "k1",
    "k2",
    "k3",
    "k4",
    "k5",
    "k6",
    "wind_x",
    "wind_y",
    "noise_seed",
];

/// The columns a motor-τ spread adds after [`PARAM_COLUMNS`]: each rotor's drawn τ, s.
pub const TAU_COLUMNS: [&str; 4] = ["tau1", "tau2", "tau3", "tau4"];

/// The column a delay spread adds: the draw's delay, s.
pub const DELAY_COLUMN: &str = "delay";

/// The column a sensor-noise spread adds: the draw's factor on the sensors' noises.
pub const SENSOR_NOISE_COLUMN: &str = "sensor_noise";

/// The column a control-period spread adds: the draw's control period, s.
pub const CONTROL_PERIOD_COLUMN: &str = "control_period";

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// A draw's control period: the scenario's `t` (k whole steps of `dt`)
/// scaled by `factor` and rounded to whole steps, at least one step and
/// longer than the `jitter` (module doc).
fn drawn_period(t: f64, dt: f64, jitter: f64, factor: f64) -> f64 {
    let k = (t / dt).round();
    let least = ((jitter / dt).floor() + 1.0).max(1.0);
    let steps = (k * factor).round().max(least);
    steps * dt
}

/// A Monte Carlo study.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MonteCarlo {
    /// Plants drawn.
    pub draws: usize,
    /// ± % of nominal for mass, inertias and drag.
    pub spread_pct: f64,
    /// Master seed.
    pub seed: u64,
    /// Largest horizontal wind force drawn, N (0: none added).
    pub wind: f64,
    /// Give each draw its own measurement-noise seed (matters only when the
    /// scenario's noise is on).
    pub vary_noise: bool,
    /// What flies each draw, in the order of their rows.
    pub variants: Vec<Variant>,
    /// ± % of each rotor's lag τ_i, drawn per rotor (0: the scenarios' own τ;
    /// left out of the JSON then, so a study's fingerprint is as before).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub motor_tau_pct: f64,
    /// Largest extra computation delay drawn, s: each draw adds one uniform in
    /// [0, D) to the scenario's `mixer.delay` (0: none; left out of the JSON).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub delay_spread: f64,
    /// ± % of the sensors' noises (the IMU's densities and the fixes' σ, one
    /// factor per draw; needs `sensors`; 0: none, left out of the JSON).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub sensor_noise_pct: f64,
    /// ± % of the control period, rounded per draw to whole integration
    /// steps (module doc; needs a sampled loop, `mixer.control_period`; 0:
    /// none, left out of the JSON).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub control_period_pct: f64,
}

/// One draw's plant changes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Draw {
    /// Factors on m, Jx, Jy, Jz, K1…K6.
    pub factors: [f64; 10],
    /// Horizontal wind force (x, y), N.
    pub wind: [f64; 2],
    /// The noise seed drawn for it.
    pub noise_seed: u32,
    /// Factors on the rotors' τ_1…τ_4 (all 1 without a motor-τ spread).
    pub tau_factors: [f64; 4],
    /// The delay added, s (0 without a delay spread).
    pub extra_delay: f64,
    /// The factor on the sensors' noises (1 without a sensor-noise spread).
    pub sensor_noise: f64,
    /// The factor on the control period before rounding to whole steps (1
    /// without a control-period spread).
    pub period_factor: f64,
}

impl MonteCarlo {
    /// A study of `variants` with no wind and the scenarios' own noise seeds.
    pub fn new(draws: usize, spread_pct: f64, seed: u64, variants: Vec<Variant>) -> Self {
        Self {
            draws,
            spread_pct,
            seed,
            wind: 0.0,
            vary_noise: false,
            variants,
            motor_tau_pct: 0.0,
            delay_spread: 0.0,
            sensor_noise_pct: 0.0,
            control_period_pct: 0.0,
        }
    }

    /// The per-run parameter columns: [`PARAM_COLUMNS`], then [`TAU_COLUMNS`]
    /// when τ is drawn.
    pub fn param_columns(&self) -> Vec<String> {
        let tau: &[&str] = if self.motor_tau_pct > 0.0 {
            &TAU_COLUMNS
        } else {
            &[]
        };
        let delay: &[&str] = if self.delay_spread > 0.0 {
            &[DELAY_COLUMN]
        } else {
            &[]
        };
        let noise: &[&str] = if self.sensor_noise_pct > 0.0 {
            &[SENSOR_NOISE_COLUMN]
        } else {
            &[]
        };
        let period: &[&str] = if self.control_period_pct > 0.0 {
            &[CONTROL_PERIOD_COLUMN]
        } else {
            &[]
        };
        PARAM_COLUMNS
            .iter()
            .chain(tau)
            .chain(delay)
            .chain(noise)
            .chain(period)
            .map(|s| s.to_string())
            .collect()
    }

    /// Refuses a study that cannot run, naming the setting: (setting, problem).
    pub fn validate(&self) -> Result<(), (&'static str, String)> {
        if self.draws == 0 {
            return Err(("runs", "must be at least 1".into()));
        }
        if !(self.spread_pct.is_finite() && (0.0..=MAX_SPREAD_PCT).contains(&self.spread_pct)) {
            return Err((
                "spread",
                format!(
                    "{} is outside 0..={MAX_SPREAD_PCT} %",
                    crate::scenario::readable(self.spread_pct)
                ),
            ));
        }
        if !(self.wind.is_finite() && self.wind >= 0.0) {
            return Err(("wind", "must be a force of 0 N or more".into()));
        }
        let tau = self.motor_tau_pct;
        if !(tau.is_finite() && (0.0..=MAX_SPREAD_PCT).contains(&tau)) {
            return Err((
                "motor-tau-spread",
                format!(
                    "{} is outside 0..={MAX_SPREAD_PCT} %",
                    crate::scenario::readable(tau)
                ),
            ));
        }
        if tau > 0.0
            && let Some(v) = self
                .variants
                .iter()
                .find(|v| v.scenario.mixer.motor.is_none())
        {
            return Err((
                "motor-tau-spread",
                format!(
                    "`{}` has instant rotors (no mixer.motor): there is no τ to spread; give it a motor lag (--motor-tau)",
                    v.name
                ),
            ));
        }
        let d = self.delay_spread;
        if !(d.is_finite() && (0.0..=1.0).contains(&d)) {
            return Err((
                "delay-spread",
                format!("{} s is outside 0..=1 s", crate::scenario::readable(d)),
            ));
        }
        let sn = self.sensor_noise_pct;
        if !(sn.is_finite() && (0.0..=MAX_SPREAD_PCT).contains(&sn)) {
            return Err((
                "sensor-noise-spread",
                format!(
                    "{} is outside 0..={MAX_SPREAD_PCT} %",
                    crate::scenario::readable(sn)
                ),
            ));
        }
        if sn > 0.0
            && let Some(v) = self.variants.iter().find(|v| v.scenario.sensors.is_none())
        {
            return Err((
                "sensor-noise-spread",
                format!(
                    "`{}` has no sensors (the law sees the true state): there is no noise to spread; give it sensors (--estimator kalman)",
                    v.name
                ),
            ));
        }
        let sp = self.control_period_pct;
        if !(sp.is_finite() && (0.0..=MAX_SPREAD_PCT).contains(&sp)) {
            return Err((
                "control-rate-spread",
                format!(
                    "{} is outside 0..={MAX_SPREAD_PCT} %",
                    crate::scenario::readable(sp)
                ),
            ));
        }
        if sp > 0.0
            && let Some(v) = self
                .variants
                .iter()
                .find(|v| v.scenario.mixer.control_period.is_none())
        {
            return Err((
                "control-rate-spread",
                format!(
                    "`{}` runs its law every integration step (no mixer.control_period): there is no period to spread; give it a control rate (--control-rate)",
                    v.name
                ),
            ));
        }
        if self.variants.is_empty() {
            return Err(("variants", "there is nothing to fly".into()));
        }
        if self.draws.saturating_mul(self.variants.len()) > MAX_RUNS {
            return Err((
                "runs",
                format!(
                    "{} runs × {} variants is more than {MAX_RUNS} runs",
                    self.draws,
                    self.variants.len()
                ),
            ));
        }
        for v in &self.variants {
            if let Err(e) = v.scenario.validate() {
                return Err(("scenario", format!("{}: {e}", v.name)));
            }
        }
        Ok(())
    }

    /// Runs in the study: draws × variants.
    pub fn len(&self) -> usize {
        self.draws * self.variants.len()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Draw `d`'s random numbers, always drawn in the same order (factors,
    /// wind radius and angle, noise seed, the four τ factors, the extra delay,
    /// the sensor-noise factor) whatever
    /// is used.
    pub fn draw(&self, d: usize) -> Draw {
        let mut rng = Pcg32::new(self.seed, d as u64);
        let s = self.spread_pct / 100.0;
        let mut factors = [1.0; 10];
        for f in &mut factors {
            // u ∈ (0, 1] → factor ∈ (1 − s, 1 + s]; exactly 1 when s = 0.
            *f = 1.0 + s * (2.0 * rng.next_f64() - 1.0);
        }
        // Uniform over the disc: radius W·√u1, angle 2π·u2.
        let r = self.wind * libm::sqrt(rng.next_f64());
        let (sa, ca) = libm::sincos(2.0 * core::f64::consts::PI * rng.next_f64());
        let noise_seed = rng.next_u32();
        let st = self.motor_tau_pct / 100.0;
        let mut tau_factors = [1.0; 4];
        for f in &mut tau_factors {
            *f = 1.0 + st * (2.0 * rng.next_f64() - 1.0);
        }
        // After every other number of the draw, so that they stay as before.
        let extra_delay = self.delay_spread * (1.0 - rng.next_f64());
        let sensor_noise = 1.0 + self.sensor_noise_pct / 100.0 * (2.0 * rng.next_f64() - 1.0);
        let period_factor = 1.0 + self.control_period_pct / 100.0 * (2.0 * rng.next_f64() - 1.0);
        Draw {
            factors,
            wind: if self.wind > 0.0 {
                [r * ca, r * sa]
            } else {
                [0.0; 2]
            },
            noise_seed,
            tau_factors,
            extra_delay,
            sensor_noise,
            period_factor,
        }
    }

    /// Run `index`: variant `index mod V` on draw `index / V`.
    pub fn job(&self, index: usize) -> Job {
        let v = &self.variants[index % self.variants.len()];
        let d = index / self.variants.len();
        let draw = self.draw(d);
        let mut sc = v.scenario.clone();
        let p = &mut sc.plant;
        let f = draw.factors;
        p.m *= f[0];
        p.jx *= f[1];
        p.jy *= f[2];
        p.jz *= f[3];
        for i in 0..6 {
            p.drag[i] *= f[4 + i];
        }
        sc.disturbance.wind_force[0] += draw.wind[0];
        sc.disturbance.wind_force[1] += draw.wind[1];
        if self.vary_noise {
            sc.noise.seed = u64::from(draw.noise_seed);
            // The sensors' noises and walks draw from the same seed.
            if let Some(se) = sc.sensors.as_mut() {
                se.seed = u64::from(draw.noise_seed);
            }
        }
        if self.motor_tau_pct > 0.0
            && let Some(m) = sc.mixer.motor.as_mut()
        {
            m.tau = m.tau.scaled(&draw.tau_factors);
        }
        if self.delay_spread > 0.0 {
            sc.mixer.delay += draw.extra_delay;
        }
        if self.sensor_noise_pct > 0.0
            && let Some(s) = sc.sensors.as_mut()
        {
            let f = draw.sensor_noise;
            s.imu.gyro_noise *= f;
            s.imu.accel_noise *= f;
            s.position.sigma_position *= f;
            s.position.sigma_yaw *= f;
        }
        if self.control_period_pct > 0.0
            && let Some(t) = sc.mixer.control_period
        {
            sc.mixer.control_period =
                Some(drawn_period(t, sc.dt, sc.mixer.jitter, draw.period_factor));
        }
        let p = &sc.plant;
        let mut params = vec![d as f64, p.m, p.jx, p.jy, p.jz];
        params.extend(p.drag);
        params.extend([
            sc.disturbance.wind_force[0],
            sc.disturbance.wind_force[1],
            sc.noise.seed as f64,
        ]);
        if self.motor_tau_pct > 0.0 {
            let tau = sc.mixer.motor.map_or([f64::NAN; 4], |m| m.tau.0);
            params.extend(tau);
        }
        if self.delay_spread > 0.0 {
            params.push(sc.mixer.delay);
        }
        if self.sensor_noise_pct > 0.0 {
            params.push(draw.sensor_noise);
        }
        if self.control_period_pct > 0.0 {
            params.push(sc.mixer.control_period.unwrap_or(sc.dt));
        }
        Job {
            index,
            group: v.name.clone(),
            params,
            scenario: Ok(sc),
        }
    }
}
