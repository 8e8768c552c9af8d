//! The scenario's `sensors` section: what the vehicle measures and how the
//! controller's estimate is made from it. Absent, the controller sees the
//! true state (the paper's ideal loop).
//!
//! The defaults describe a small quadrotor of the Crazyflie 2.x class flown
//! under motion capture:
//! - IMU read at 1 kHz. Noise densities are the Bosch BMI088's datasheet
//!   figures (gyro 0.014 °/s/√Hz = 2.44e-4 rad/s/√Hz; accelerometer
//!   175 µg/√Hz = 1.72e-3 m/s²/√Hz). Datasheets give no bias random walk;
//!   1e-5 rad/s/√s and 1e-4 m/s²/√s are chosen as the order of a consumer MEMS
//!   part's in-run drift (over the paper's 50 s they move the biases by
//!   7e-5 rad/s and 7e-4 m/s²). Turn-on biases default to 0; the BMI088's
//!   stated offsets are up to ±1 °/s and ±20 mg, set them to see the filters
//!   remove them. Real airframes add vibration far above these white
//!   noises: raise the densities to model a soft-mounted or a stiff IMU.
//! - Position (and yaw) from motion capture at 100 Hz with 10 ms latency,
//!   1 mm and 0.005 rad of noise: the order of a camera system plus its radio link.
//! - The filters' gains are this project's choices, tuned on the paper's
//!   scenario (see `docs/model.md`).

use serde::{Deserialize, Serialize};

/// The `sensors` section.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SensorsConfig {
    /// Seed of the sensors' noise and bias walks (streams apart from `noise`'s).
    pub seed: u64,
    pub imu: ImuConfig,
    pub position: PositionConfig,
    pub attitude: AttitudeConfig,
    pub kalman: KalmanConfig,
}

impl Default for SensorsConfig {
    fn default() -> Self {
        Self {
            seed: 1,
            imu: ImuConfig::default(),
            position: PositionConfig::default(),
            attitude: AttitudeConfig::default(),
            kalman: KalmanConfig::default(),
        }
    }
}

/// Gyro and accelerometer.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ImuConfig {
    /// Reads per second (a whole number of steps apart).
    pub rate: f64,
    /// Gyro white-noise density, rad/s/√Hz.
    pub gyro_noise: f64,
    /// Gyro bias random walk, rad/s/√s.
    pub gyro_bias_walk: f64,
    /// Gyro turn-on bias (p, q, r), rad/s.
    pub gyro_bias: [f64; 3],
    /// Accelerometer white-noise density, m/s²/√Hz.
    pub accel_noise: f64,
    /// Accelerometer bias random walk, m/s²/√s.
    pub accel_bias_walk: f64,
    /// Accelerometer turn-on bias (body x, y, z), m/s².
    pub accel_bias: [f64; 3],
}

impl Default for ImuConfig {
    fn default() -> Self {
        Self {
            rate: 1000.0,
            gyro_noise: 2.44e-4,
            gyro_bias_walk: 1e-5,
            gyro_bias: [0.0; 3],
            accel_noise: 1.72e-3,
            accel_bias_walk: 1e-4,
            accel_bias: [0.0; 3],
        }
    }
}

/// The position sensor (motion capture or GNSS-like): position and yaw.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PositionConfig {
    /// Fixes per second (a whole number of steps apart).
    pub rate: f64,
    /// Age of a fix when it arrives, s (rounded to whole steps).
    pub latency: f64,
    /// Standard deviation of each position coordinate, m.
    pub sigma_position: f64,
    /// Standard deviation of the yaw, rad.
    pub sigma_yaw: f64,
}

impl Default for PositionConfig {
    fn default() -> Self {
        Self {
            rate: 100.0,
            latency: 0.01,
            sigma_position: 1e-3,
            sigma_yaw: 5e-3,
        }
    }
}

/// The attitude filter (Mahony's: gyro integrated on the rotation, corrected
/// towards the accelerometer's "up" and the position sensor's yaw; `ki` = 0
/// is the plain complementary filter).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AttitudeConfig {
    /// Proportional gain on the accelerometer's tilt error, rad/s per rad.
    pub kp: f64,
    /// Integral gain (the gyro bias estimate), 1/s².
    pub ki: f64,
    /// Proportional gain on the yaw error to the position sensor's yaw, 1/s.
    pub k_yaw: f64,
}

impl Default for AttitudeConfig {
    fn default() -> Self {
        Self {
            kp: 0.3,
            ki: 0.05,
            k_yaw: 1.0,
        }
    }
}

/// The linear Kalman filter of position, velocity and accelerometer bias
/// per world axis, driven by the accelerometer rotated by the attitude estimate.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct KalmanConfig {
    /// Spectral density of the acceleration's error (accelerometer noise plus
    /// what the attitude estimate's error puts into the rotated specific
    /// force), (m/s²)²/Hz.
    pub accel_psd: f64,
    /// Spectral density of the bias's walk, (m/s²)²/s.
    pub bias_psd: f64,
}

impl Default for KalmanConfig {
    fn default() -> Self {
        Self {
            accel_psd: 0.02,
            bias_psd: 1e-4,
        }
    }
}
