//! Rotations between the body and the world frame, as the plant's Z-Y-X
//! Euler angles and as a unit quaternion (the attitude filter's state), and
//! the map between Euler-angle rates and body rates (what a gyro measures).
//!
//! With R = Rz(ψ)·Ry(θ)·Rx(φ) taking body vectors to the world, the plant's
//! thrust direction R·e_z = (cφ sθ cψ + sφ sψ, cφ sθ sψ − sφ cψ, cφ cθ) is the
//! one of eq. 6. The body rates ω = (p, q, r) of Euler rates η̇ = (φ̇, θ̇, ψ̇):
//!
//! ```text
//! p = φ̇ − sθ ψ̇          φ̇ = p + (q sφ + r cφ) tθ
//! q = cφ θ̇ + sφ cθ ψ̇    θ̇ = q cφ − r sφ
//! r = −sφ θ̇ + cφ cθ ψ̇   ψ̇ = (q sφ + r cφ) / cθ
//! ```
//!
//! (the right column solves the left for η̇; it needs cθ ≠ 0, which the
//! simulation's tilt guard keeps far from 0).

/// A unit quaternion (w, x, y, z), body to world.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quat {
    pub w: f64,
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

impl Quat {
    /// The rotation Rz(ψ)·Ry(θ)·Rx(φ) of the Euler angles (φ, θ, ψ): the
    /// product of the three half-angle quaternions about z, y and x.
    pub fn from_euler(phi: f64, theta: f64, psi: f64) -> Self {
        let (sr, cr) = libm::sincos(0.5 * phi);
        let (sp, cp) = libm::sincos(0.5 * theta);
        let (sy, cy) = libm::sincos(0.5 * psi);
        Self {
            w: cy * cp * cr + sy * sp * sr,
            x: cy * cp * sr - sy * sp * cr,
            y: cy * sp * cr + sy * cp * sr,
            z: sy * cp * cr - cy * sp * sr,
        }
    }

    /// (φ, θ, ψ) with ψ in (−π, π] and θ in [−π/2, π/2].
    pub fn to_euler(&self) -> [f64; 3] {
        let Self { w, x, y, z } = *self;
        let phi = libm::atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
        let theta = libm::asin((2.0 * (w * y - z * x)).clamp(-1.0, 1.0));
        let psi = libm::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
        [phi, theta, psi]
    }

    /// Hamilton product self ⊗ o.
    pub fn mul(&self, o: &Self) -> Self {
        Self {
            w: self.w * o.w - self.x * o.x - self.y * o.y - self.z * o.z,
            x: self.w * o.x + self.x * o.w + self.y * o.z - self.z * o.y,
            y: self.w * o.y - self.x * o.z + self.y * o.w + self.z * o.x,
            z: self.w * o.z + self.x * o.y - self.y * o.x + self.z * o.w,
        }
    }

    /// The same rotation scaled back to unit length (drift of repeated products).
    pub fn normalized(&self) -> Self {
        let n = libm::sqrt(self.w * self.w + self.x * self.x + self.y * self.y + self.z * self.z);
        Self {
            w: self.w / n,
            x: self.x / n,
            y: self.y / n,
            z: self.z / n,
        }
    }

    /// The attitude after turning at the body rate ω for `h` seconds:
    /// q ⊗ exp(ω h / 2), exact for a rate constant over the interval
    /// (q̇ = ½ q ⊗ (0, ω)).
    pub fn advanced(&self, w: &[f64; 3], h: f64) -> Self {
        let n = libm::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
        let half = 0.5 * n * h;
        // sin(half)/n → h/2 as n → 0; below 1e-12 rad the first term is exact.
        let (s, c) = libm::sincos(half);
        let k = if half > 1e-12 { s / n } else { 0.5 * h };
        let d = Self {
            w: c,
            x: k * w[0],
            y: k * w[1],
            z: k * w[2],
        };
        self.mul(&d).normalized()
    }

    /// The world's up axis e_z seen in the body frame: Rᵀ·e_z, the third
    /// row of R.
    pub fn up_in_body(&self) -> [f64; 3] {
        let Self { w, x, y, z } = *self;
        [
            2.0 * (x * z - w * y),
            2.0 * (y * z + w * x),
            1.0 - 2.0 * (x * x + y * y),
        ]
    }

    /// R·v, a body vector in the world frame.
    pub fn rotate(&self, v: &[f64; 3]) -> [f64; 3] {
        let Self { w, x, y, z } = *self;
        // v + 2w(u×v) + 2u×(u×v), u = (x, y, z).
        let u = [x, y, z];
        let t = cross(&u, v).map(|c| 2.0 * c);
        let ut = cross(&u, &t);
        [
            v[0] + w * t[0] + ut[0],
            v[1] + w * t[1] + ut[1],
            v[2] + w * t[2] + ut[2],
        ]
    }

    /// Rᵀ·v, a world vector in the body frame.
    pub fn rotate_inverse(&self, v: &[f64; 3]) -> [f64; 3] {
        Self {
            w: self.w,
            x: -self.x,
            y: -self.y,
            z: -self.z,
        }
        .rotate(v)
    }
}

pub fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Body rates (p, q, r) of Euler rates (φ̇, θ̇, ψ̇) at the angles (φ, θ).
pub fn body_rates(phi: f64, theta: f64, eta_dot: &[f64; 3]) -> [f64; 3] {
    let (sp, cp) = libm::sincos(phi);
    let (st, ct) = libm::sincos(theta);
    let [dphi, dtheta, dpsi] = *eta_dot;
    [
        dphi - st * dpsi,
        cp * dtheta + sp * ct * dpsi,
        -sp * dtheta + cp * ct * dpsi,
    ]
}

/// Euler rates (φ̇, θ̇, ψ̇) of body rates (p, q, r) at the angles (φ, θ).
pub fn euler_rates(phi: f64, theta: f64, w: &[f64; 3]) -> [f64; 3] {
    let (sp, cp) = libm::sincos(phi);
    let (st, ct) = libm::sincos(theta);
    let [p, q, r] = *w;
    let a = q * sp + r * cp;
    [p + a * st / ct, q * cp - r * sp, a / ct]
}

/// `a` shifted by a whole number of turns to lie within π of `near`: keeps an
/// estimated yaw continuous like the plant's, which is not wrapped.
pub fn unwrap_near(a: f64, near: f64) -> f64 {
    use core::f64::consts::TAU;
    a + TAU * libm::round((near - a) / TAU)
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    fn close(a: &[f64], b: &[f64], tol: f64) -> bool {
        a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol)
    }

    #[test]
    fn euler_round_trip_and_thrust_axis_of_the_plant() {
        for (phi, theta, psi) in [(0.1, -0.2, 0.3), (-0.7, 0.4, -2.9), (0.0, 0.0, 3.0)] {
            let q = Quat::from_euler(phi, theta, psi);
            assert!(close(&q.to_euler(), &[phi, theta, psi], 1e-12));
            let (sp, cp) = libm::sincos(phi);
            let (st, ct) = libm::sincos(theta);
            let (ss, cs) = libm::sincos(psi);
            let thrust = [cp * st * cs + sp * ss, cp * st * ss - sp * cs, cp * ct];
            assert!(close(&q.rotate(&[0.0, 0.0, 1.0]), &thrust, 1e-12));
            // Rᵀ e_z is the third row of R, and Rᵀ undoes R.
            let up = q.up_in_body();
            assert!(close(&q.rotate(&up), &[0.0, 0.0, 1.0], 1e-12));
            let v = [0.3, -1.2, 2.0];
            assert!(close(&q.rotate_inverse(&q.rotate(&v)), &v, 1e-12));
        }
    }

    #[test]
    fn body_and_euler_rates_invert_and_integrate_like_the_angles() {
        let (phi, theta) = (0.3, -0.5);
        let eta = [0.2, -0.7, 1.1];
        let w = body_rates(phi, theta, &eta);
        assert!(close(&euler_rates(phi, theta, &w), &eta, 1e-12));
        // Turning at ω for a short time moves the Euler angles by η̇·h.
        let h = 1e-6;
        let q = Quat::from_euler(phi, theta, 0.4).advanced(&w, h);
        let e = q.to_euler();
        let moved = [(e[0] - phi) / h, (e[1] - theta) / h, (e[2] - 0.4) / h];
        assert!(close(&moved, &eta, 1e-5), "{moved:?}");
    }

    #[test]
    fn unwrap_keeps_yaw_continuous() {
        use core::f64::consts::PI;
        assert!((unwrap_near(-PI + 0.1, PI - 0.1) - (PI + 0.1)).abs() < 1e-12);
        assert!((unwrap_near(0.2, 12.6) - (0.2 + 4.0 * PI)).abs() < 1e-12);
    }
}
