//! The 12 plant states and the 4 inputs, in the paper's order.

/// Number of states.
pub const N_STATES: usize = 12;

/// State vector `X = [φ, φ̇, θ, θ̇, ψ, ψ̇, x, ẋ, y, ẏ, z, ż]` (paper eq. 6).
/// Angles in rad (roll φ, pitch θ, yaw ψ; Z-Y-X), positions in the world frame, m.
pub type State = [f64; N_STATES];

/// Inputs `[u1, u2, u3, u4]`: total thrust (N) and the three moment inputs.
pub type Inputs = [f64; 4];

/// Indices into [`State`].
pub mod idx {
    pub const PHI: usize = 0;
    pub const DPHI: usize = 1;
    pub const THETA: usize = 2;
    pub const DTHETA: usize = 3;
    pub const PSI: usize = 4;
    pub const DPSI: usize = 5;
    pub const X: usize = 6;
    pub const DX: usize = 7;
    pub const Y: usize = 8;
    pub const DY: usize = 9;
    pub const Z: usize = 10;
    pub const DZ: usize = 11;
}

/// Column names of the state, in order (used by the CSV and JSON outputs).
pub const STATE_NAMES: [&str; N_STATES] = [
    "phi", "dphi", "theta", "dtheta", "psi", "dpsi", "x", "dx", "y", "dy", "z", "dz",
];

/// sin and cos of the three Euler angles, computed once per evaluation and
/// shared by the controller and the first RK4 stage when there is no
/// measurement noise (they dominate the cost).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trig {
    pub sphi: f64,
    pub cphi: f64,
    pub stheta: f64,
    pub ctheta: f64,
    pub spsi: f64,
    pub cpsi: f64,
}

impl Trig {
    /// sin/cos of φ, θ, ψ of `x`. Uses the `libm` crate so that native and
    /// wasm32 builds can give bit-identical trajectories (checked on the paper run).
    #[inline]
    pub fn of(x: &State) -> Self {
        Self::of_angles(&[x[idx::PHI], x[idx::THETA], x[idx::PSI]])
    }

    /// sin/cos of (φ, θ, ψ).
    #[inline]
    pub fn of_angles(a: &[f64; 3]) -> Self {
        let (sphi, cphi) = libm::sincos(a[0]);
        let (stheta, ctheta) = libm::sincos(a[1]);
        let (spsi, cpsi) = libm::sincos(a[2]);
        Self {
            sphi,
            cphi,
            stheta,
            ctheta,
            spsi,
            cpsi,
        }
    }
}

/// sin δ and cos δ by their Taylor series, for |δ| ≤ [`SMALL_ANGLE`]:
/// sin δ = δ − δ³/6 + δ⁵/120 and cos δ = 1 − δ²/2 + δ⁴/24, whose first omitted
/// terms (δ⁷/5040 ≈ 2.5e-23 and δ⁶/720 ≈ 9e-20 at |δ| = 2e-3) are far below one
/// ulp of sin δ and of cos δ. Plain IEEE arithmetic, so identical on every target.
#[inline(always)]
pub(crate) fn sincos_small(d: f64) -> (f64, f64) {
    const S3: f64 = -1.0 / 6.0;
    const S5: f64 = 1.0 / 120.0;
    const C2: f64 = -0.5;
    const C4: f64 = 1.0 / 24.0;
    let d2 = d * d;
    let s = d + d * d2 * (S3 + d2 * S5);
    let c = 1.0 + d2 * (C2 + d2 * C4);
    (s, c)
}

/// sin δ ≈ δ − δ³/6 and cos δ ≈ 1 − δ²/2, for |δ| ≤ [`TINY_ANGLE`]: the terms
/// [`sincos_small`] adds, δ⁵/120 ≤ 8.4e-23 (relative to sin δ ≤ 8.4e-19, far
/// below 2⁻⁵³) and δ⁴/24 ≤ 4.2e-18 (0.04 ulp of cos δ), change the rounded
/// result at most by one ulp, and rarely. Half the operations: the RK4 stages
/// and the step starts rotate twelve angles per step, most by less than 1e-4 rad.
#[inline(always)]
pub(crate) fn sincos_tiny(d: f64) -> (f64, f64) {
    const S3: f64 = -1.0 / 6.0;
    const C2: f64 = -0.5;
    let d2 = d * d;
    (d + d * d2 * S3, 1.0 + d2 * C2)
}

/// Largest angle increment for `sincos_tiny` (dt·rate at dt = 1 ms and 0.1 rad/s).
pub const TINY_ANGLE: f64 = 1e-4;

/// Largest angle increment handled by the angle-addition path of [`Trig::shifted`]
/// (one RK4 step moves an angle by dt·rate: 1e-3 rad at 1 rad/s and dt = 1 ms).
pub const SMALL_ANGLE: f64 = 2e-3;

impl Trig {
    #[cold]
    #[inline(never)]
    fn of_angles_cold(a: &[f64; 3]) -> Self {
        Self::of_angles(a)
    }

    /// sin/cos of `x`'s angles, where `x`'s angles are `base_x`'s plus small increments.
    ///
    /// An RK stage's angles differ from the step start's by h·(rate), typically
    /// 1e-4 rad; sin(a+δ) = sin a·cos δ + cos a·sin δ with a short series for δ
    /// costs a fraction of three fresh sincos calls. Falls back to [`Trig::of`]
    /// when an increment is not small.
    #[inline(always)]
    pub fn shifted(&self, base_x: &State, x: &State) -> Self {
        self.shifted_by(
            x[idx::PHI] - base_x[idx::PHI],
            x[idx::THETA] - base_x[idx::THETA],
            x[idx::PSI] - base_x[idx::PSI],
            &[x[idx::PHI], x[idx::THETA], x[idx::PSI]],
        )
    }

    /// As [`Trig::shifted`], with the increments (dp, dt, ds) and the new angles given.
    #[inline(always)]
    pub fn shifted_by(&self, dp: f64, dt: f64, ds: f64, angles: &[f64; 3]) -> Self {
        self.shifted_from(&[dp, dt, ds], || *angles)
    }

    /// As [`Trig::shifted_by`], with the new angles made only when an increment
    /// is not small (an RK4 stage needs its angles for nothing else: making
    /// them on the common path cost nine additions a step).
    #[inline(always)]
    pub fn shifted_from(&self, inc: &[f64; 3], angles: impl FnOnce() -> [f64; 3]) -> Self {
        let [dp, dt, ds] = *inc;
        // Not short-circuited: one branch for the three tests.
        if (dp.abs() > SMALL_ANGLE) | (dt.abs() > SMALL_ANGLE) | (ds.abs() > SMALL_ANGLE) {
            return Self::of_angles_cold(&angles());
        }
        let rot = |s0: f64, c0: f64, (sd, cd): (f64, f64)| (s0 * cd + c0 * sd, c0 * cd - s0 * sd);
        let tiny = (dp.abs() <= TINY_ANGLE) & (dt.abs() <= TINY_ANGLE) & (ds.abs() <= TINY_ANGLE);
        let ((sphi, cphi), (stheta, ctheta), (spsi, cpsi)) = if tiny {
            (
                rot(self.sphi, self.cphi, sincos_tiny(dp)),
                rot(self.stheta, self.ctheta, sincos_tiny(dt)),
                rot(self.spsi, self.cpsi, sincos_tiny(ds)),
            )
        } else {
            (
                rot(self.sphi, self.cphi, sincos_small(dp)),
                rot(self.stheta, self.ctheta, sincos_small(dt)),
                rot(self.spsi, self.cpsi, sincos_small(ds)),
            )
        };
        Self {
            sphi,
            cphi,
            stheta,
            ctheta,
            spsi,
            cpsi,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn shifted_trig_matches_direct() {
        let base = [0.3, 0.0, -0.7, 0.0, 2.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let t0 = Trig::of(&base);
        for d in [0.0, 1e-7, -3e-4, 1.5e-3, -1.99e-3, 5e-3, -9.9e-3] {
            let mut x = base;
            x[idx::PHI] += d;
            x[idx::THETA] -= d;
            x[idx::PSI] += 0.5 * d;
            let a = t0.shifted(&base, &x);
            let b = Trig::of(&x);
            for (u, v) in [
                (a.sphi, b.sphi),
                (a.cphi, b.cphi),
                (a.stheta, b.stheta),
                (a.ctheta, b.ctheta),
                (a.spsi, b.spsi),
                (a.cpsi, b.cpsi),
            ] {
                assert!((u - v).abs() <= 4.0 * f64::EPSILON, "δ={d}: {u} vs {v}");
            }
        }
    }
}
