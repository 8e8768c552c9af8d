//! The inertial measurement unit: a three-axis gyro and accelerometer in the
//! body frame, each with white noise and a bias that walks.
//!
//! A sensor of noise density N (unit/√Hz) read at rate f has a white
//! noise of σ = N·√f per sample; a bias random walk of density B
//! (unit·√Hz, i.e. unit/s per √(1/s)) moves the bias by N(0, B²·Δt) per
//! sample of period Δt:
//!
//! ```text
//! gyro  = ω_body + b_g + σ_g·n,    b_g ← b_g + B_g·√Δt·n'
//! accel = Rᵀ·(a_world + g·e_z) + b_a + σ_a·n″   (specific force)
//! ```
//!
//! The accelerometer sees the mean acceleration over its sample period (the
//! true velocity's change over it), as a sensor that integrates between reads does.

use super::config::ImuConfig;
use super::frames::{Quat, body_rates};
use crate::noise::Pcg32;
use crate::state::{State, idx};

/// One read of the IMU.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ImuRead {
    /// Body rates (p, q, r), rad/s.
    pub gyro: [f64; 3],
    /// Specific force in the body frame, m/s².
    pub accel: [f64; 3],
}

/// The IMU over one run: its biases and its random stream.
#[derive(Clone, Debug)]
pub struct Imu {
    cfg: ImuConfig,
    /// Seconds between reads.
    pub period: f64,
    gyro_bias: [f64; 3],
    accel_bias: [f64; 3],
    rng: Pcg32,
    /// The true velocity at the previous read (none before the first).
    last_velocity: Option<[f64; 3]>,
}

impl Imu {
    pub fn new(cfg: &ImuConfig, period: f64, seed: u64) -> Self {
        Self {
            cfg: *cfg,
            period,
            gyro_bias: cfg.gyro_bias,
            accel_bias: cfg.accel_bias,
            rng: Pcg32::new(seed, 1),
            last_velocity: None,
        }
    }

    /// Reads the sensor on the true state `x` (gravity `g`).
    pub fn read(&mut self, x: &State, g: f64) -> ImuRead {
        let (phi, theta, psi) = (x[idx::PHI], x[idx::THETA], x[idx::PSI]);
        let w = body_rates(phi, theta, &[x[idx::DPHI], x[idx::DTHETA], x[idx::DPSI]]);
        let v = [x[idx::DX], x[idx::DY], x[idx::DZ]];
        // Before the first read the vehicle is taken at rest (on the ground
        // or held): zero acceleration, specific force g upwards.
        let a = match self.last_velocity {
            Some(v0) => std::array::from_fn(|i| (v[i] - v0[i]) / self.period),
            None => [0.0; 3],
        };
        self.last_velocity = Some(v);
        let f = Quat::from_euler(phi, theta, psi).rotate_inverse(&[a[0], a[1], a[2] + g]);
        let root_f = libm::sqrt(1.0 / self.period);
        let root_dt = libm::sqrt(self.period);
        let c = &self.cfg;
        let mut out = ImuRead::default();
        for i in 0..3 {
            out.gyro[i] =
                w[i] + self.gyro_bias[i] + c.gyro_noise * root_f * self.rng.next_gaussian();
            out.accel[i] =
                f[i] + self.accel_bias[i] + c.accel_noise * root_f * self.rng.next_gaussian();
        }
        for i in 0..3 {
            self.gyro_bias[i] += c.gyro_bias_walk * root_dt * self.rng.next_gaussian();
            self.accel_bias[i] += c.accel_bias_walk * root_dt * self.rng.next_gaussian();
        }
        out
    }
}
