//! The loop's sweep parameters (`control_rate`, `delay`, `motor_tau`): each
//! sets the scenario field its CLI flag sets, so a cell is the single run with
//! that flag:
//!
//! ```text
//! control_rate = f (Hz):  mixer.control_period = 1/f
//! delay = D (s):          mixer.delay = D
//! motor_tau = τ (s):      mixer.motor.tau = τ for all four rotors
//!                         (a lag without limits if the base has no motor)
//! fix_latency = L (s):    sensors.position.latency = L
//! imu_noise = m (×):      sensors.imu.gyro_noise, .accel_noise = m × the defaults
//!                         (both: the default sensors if the base has none)
//! ```
//!
//! A base without sensors has no value of the last two (NaN): every cell of
//! such an axis flies the estimator, none the true state.
//!
//! A base without motors has τ = 0 (instant rotors, the limit of the lag as
//! τ → 0), so an axis from 0 starts at the base's own rotors. A value equal
//! to the base's own (to the bit) leaves the field as the base has it, so the one-cell axis a line along x gets ([`super::Sweep::one_cell_y`])
//! flies the base itself: an ideal base at `control_rate` = 1/dt stays ideal.

use super::Param;
use crate::actuation::MotorConfig;
use crate::scenario::Scenario;
use crate::sensing::{ImuConfig, SensorsConfig};

/// The base's value of loop parameter `p`: its rate 1/T (1/dt without a
/// control period), its delay, its motors' τ (the mean of unequal ones; 0
/// without motors). NaN for a design parameter.
pub fn value(sc: &Scenario, p: Param) -> f64 {
    let m = &sc.mixer;
    match p {
        Param::ControlRate => 1.0 / m.control_period.unwrap_or(sc.dt),
        Param::Delay => m.delay,
        Param::MotorTau => m
            .motor
            .map_or(0.0, |mo| mo.tau.common().unwrap_or_else(|| mo.tau.mean())),
        Param::FixLatency => sc.sensors.map_or(f64::NAN, |s| s.position.latency),
        Param::ImuNoise => sc.sensors.map_or(f64::NAN, |s| {
            s.imu.gyro_noise / ImuConfig::default().gyro_noise
        }),
        _ => f64::NAN,
    }
}

/// A row's column of loop parameter `p`: its [`value`], with 0 for the
/// sensors' parameters of a scenario without sensors (the true state: no
/// latency, no noise), so that rows stay comparable numbers.
pub fn column(sc: &Scenario, p: Param) -> f64 {
    match p {
        Param::FixLatency | Param::ImuNoise if sc.sensors.is_none() => 0.0,
        _ => value(sc, p),
    }
}

/// Sets loop parameter `p` of `sc` to `v` (module doc); nothing when `v` is
/// the scenario's own value or `p` is a design parameter.
pub fn set(sc: &mut Scenario, p: Param, v: f64) {
    if v.to_bits() == value(sc, p).to_bits() {
        return;
    }
    let m = &mut sc.mixer;
    match p {
        Param::ControlRate => m.control_period = Some(1.0 / v),
        Param::Delay => m.delay = v,
        Param::MotorTau => {
            m.motor = Some(match m.motor {
                Some(mo) => MotorConfig {
                    tau: v.into(),
                    ..mo
                },
                None => MotorConfig::lag(v),
            })
        }
        Param::FixLatency => {
            sc.sensors
                .get_or_insert_with(SensorsConfig::default)
                .position
                .latency = v;
        }
        Param::ImuNoise => {
            let base = ImuConfig::default();
            let imu = &mut sc.sensors.get_or_insert_with(SensorsConfig::default).imu;
            imu.gyro_noise = v * base.gyro_noise;
            imu.accel_noise = v * base.accel_noise;
        }
        _ => {}
    }
}
