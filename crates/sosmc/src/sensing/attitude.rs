//! Mahony's attitude filter on the rotation: the gyro integrated on a unit
//! quaternion, corrected towards the accelerometer's "up" and towards the
//! position sensor's yaw, with the gyro's bias estimated by the integral term.
//!
//! At each IMU read (period h), with â the measured specific force's
//! direction and v̂ = R̂ᵀ·e_z the up axis the estimate predicts, both in the body:
//!
//! ```text
//! e   = â × v̂                          (the rotation that brings v̂ to â, small-angle)
//! b̂  ← b̂ − k_i·e·h
//! ω̂  = ω_gyro − b̂
//! q̂  ← q̂ ⊗ exp((ω̂ + k_p·e)·h / 2)
//! ```
//!
//! and at each position fix, the yaw error e_ψ (the fix against the estimate
//! of the fix's own time) is removed at the rate k_yaw over the fix period
//! T_f by a turn about the world's vertical: q̂ ← exp(e_z·k_yaw·T_f·e_ψ / 2) ⊗ q̂.
//!
//! On a multirotor the accelerometer measures thrust and drag, not gravity:
//! in an accelerating flight â is the body's z axis whatever the tilt, and
//! the correction pulls the estimate towards level. The gain k_p sets how
//! fast that error grows (time constant 1/k_p): a known limit of this filter,
//! which the position filter's fixes do not undo. `docs/model.md` shows its
//! size on the paper's flight.

use super::config::AttitudeConfig;
use super::frames::{Quat, cross};

#[derive(Clone, Debug)]
pub struct AttitudeFilter {
    pub q: Quat,
    /// Gyro bias estimate, rad/s.
    pub bias: [f64; 3],
    cfg: AttitudeConfig,
}

impl AttitudeFilter {
    pub fn new(q: Quat, cfg: &AttitudeConfig) -> Self {
        Self {
            q,
            bias: [0.0; 3],
            cfg: *cfg,
        }
    }

    /// One IMU read; returns the bias-corrected body rate ω̂.
    pub fn update(&mut self, gyro: &[f64; 3], accel: &[f64; 3], h: f64) -> [f64; 3] {
        let n = libm::sqrt(accel[0] * accel[0] + accel[1] * accel[1] + accel[2] * accel[2]);
        // In free fall (or a read of zero) there is no "up" to correct towards.
        let e = if n > 1e-6 {
            cross(&accel.map(|a| a / n), &self.q.up_in_body())
        } else {
            [0.0; 3]
        };
        let (kp, ki) = (self.cfg.kp, self.cfg.ki);
        for i in 0..3 {
            self.bias[i] -= ki * e[i] * h;
        }
        let w: [f64; 3] = std::array::from_fn(|i| gyro[i] - self.bias[i]);
        let turn: [f64; 3] = std::array::from_fn(|i| w[i] + kp * e[i]);
        self.q = self.q.advanced(&turn, h);
        w
    }

    /// A yaw error `e_psi` (rad) seen by a fix every `period` seconds.
    pub fn correct_yaw(&mut self, e_psi: f64, period: f64) {
        let a = 0.5 * self.cfg.k_yaw * period * e_psi;
        let (s, c) = libm::sincos(a);
        let turn = Quat {
            w: c,
            x: 0.0,
            y: 0.0,
            z: s,
        };
        self.q = turn.mul(&self.q).normalized();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn a_wrong_tilt_and_a_gyro_bias_are_removed_at_rest() {
        let cfg = AttitudeConfig::default();
        let mut f = AttitudeFilter::new(Quat::from_euler(0.2, -0.15, 0.0), &cfg);
        let bias = [0.01, -0.02, 0.0];
        let up = [0.0, 0.0, 9.81];
        for _ in 0..60_000 {
            f.update(&bias, &up, 1e-3);
        }
        let e = f.q.to_euler();
        assert!(e[0].abs() < 1e-4 && e[1].abs() < 1e-4, "{e:?}");
        assert!((f.bias[0] - bias[0]).abs() < 1e-4, "{:?}", f.bias);
        assert!((f.bias[1] - bias[1]).abs() < 1e-4, "{:?}", f.bias);
    }

    #[test]
    fn yaw_fixes_pull_the_heading() {
        let cfg = AttitudeConfig::default();
        let mut f = AttitudeFilter::new(Quat::from_euler(0.0, 0.0, 0.3), &cfg);
        for _ in 0..1_000 {
            let e = 0.0 - f.q.to_euler()[2];
            f.correct_yaw(e, 0.01);
        }
        // k_yaw = 1 per s over 10 s: e^−10 of the error is left.
        assert!(f.q.to_euler()[2].abs() < 0.3 * 1e-4, "{:?}", f.q.to_euler());
    }
}
