//! Refusals for the `sensors` section, each naming its field.

use super::{Scenario, ScenarioError, all_finite, invalid, non_negative, positive, readable};
use crate::loop_config::grid::whole_steps;

/// Longest accepted fix latency, s: the history it needs is one entry per step.
pub const MAX_LATENCY: f64 = 1.0;

/// A sensor's rate: positive, no faster than the step, a whole number of steps apart.
fn rate(field: &str, hz: f64, dt: f64) -> Result<(), ScenarioError> {
    positive(field, hz)?;
    let period = 1.0 / hz;
    if whole_steps(period, dt).is_none() {
        return Err(invalid(
            field,
            format!(
                "{} Hz is not a whole number of steps of dt = {} s apart (1/rate = {} steps; at most {} Hz)",
                readable(hz),
                readable(dt),
                readable(period / dt),
                readable(1.0 / dt)
            ),
        ));
    }
    Ok(())
}

/// Validates the sensors of a scenario whose `dt` is valid.
pub fn validate(sc: &Scenario) -> Result<(), ScenarioError> {
    let Some(s) = &sc.sensors else {
        return Ok(());
    };
    if sc.noise.is_active() {
        return Err(invalid(
            "noise",
            "with a sensors section the sensors' own noises apply: set noise's sigmas to 0, or remove sensors",
        ));
    }
    let i = &s.imu;
    rate("sensors.imu.rate", i.rate, sc.dt)?;
    non_negative("sensors.imu.gyro_noise", i.gyro_noise)?;
    non_negative("sensors.imu.gyro_bias_walk", i.gyro_bias_walk)?;
    all_finite("sensors.imu.gyro_bias", &i.gyro_bias)?;
    non_negative("sensors.imu.accel_noise", i.accel_noise)?;
    non_negative("sensors.imu.accel_bias_walk", i.accel_bias_walk)?;
    all_finite("sensors.imu.accel_bias", &i.accel_bias)?;
    let p = &s.position;
    rate("sensors.position.rate", p.rate, sc.dt)?;
    non_negative("sensors.position.latency", p.latency)?;
    if p.latency > MAX_LATENCY {
        return Err(invalid(
            "sensors.position.latency",
            format!("{} s is more than {MAX_LATENCY} s", readable(p.latency)),
        ));
    }
    non_negative("sensors.position.sigma_position", p.sigma_position)?;
    non_negative("sensors.position.sigma_yaw", p.sigma_yaw)?;
    let a = &s.attitude;
    non_negative("sensors.attitude.kp", a.kp)?;
    non_negative("sensors.attitude.ki", a.ki)?;
    non_negative("sensors.attitude.k_yaw", a.k_yaw)?;
    // The yaw correction turns by k_yaw·T_f·e_ψ per fix: more than the whole
    // error would overshoot it.
    let turn = a.k_yaw / p.rate;
    if turn > 1.0 {
        return Err(invalid(
            "sensors.attitude.k_yaw",
            format!(
                "{} 1/s removes more than the whole yaw error per fix at {} Hz (k_yaw/rate = {}, at most 1)",
                readable(a.k_yaw),
                readable(p.rate),
                readable(turn)
            ),
        ));
    }
    positive("sensors.kalman.accel_psd", s.kalman.accel_psd)?;
    non_negative("sensors.kalman.bias_psd", s.kalman.bias_psd)?;
    Ok(())
}
