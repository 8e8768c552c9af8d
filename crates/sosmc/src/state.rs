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
/// shared by the controller and the first RK4 stage (they dominate the cost).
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
    /// wasm32 builds give bit-identical trajectories.
    #[inline]
    pub fn of(x: &State) -> Self {
        let (sphi, cphi) = libm::sincos(x[idx::PHI]);
        let (stheta, ctheta) = libm::sincos(x[idx::THETA]);
        let (spsi, cpsi) = libm::sincos(x[idx::PSI]);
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

/// sin δ and cos δ by their Taylor series, for |δ| ≤ [`SMALL_ANGLE`]: the first
/// omitted terms are below 1e-20, so the result is as accurate as `libm`'s,
/// and it is plain arithmetic, identical on every target.
#[inline]
fn sincos_small(d: f64) -> (f64, f64) {
    const S3: f64 = -1.0 / 6.0;
    const S5: f64 = 1.0 / 120.0;
    const S7: f64 = -1.0 / 5040.0;
    const C2: f64 = -0.5;
    const C4: f64 = 1.0 / 24.0;
    const C6: f64 = -1.0 / 720.0;
    const C8: f64 = 1.0 / 40320.0;
    let d2 = d * d;
    let s = d + d * d2 * (S3 + d2 * (S5 + d2 * S7));
    let c = 1.0 + d2 * (C2 + d2 * (C4 + d2 * (C6 + d2 * C8)));
    (s, c)
}

/// Largest angle increment handled by the angle-addition path of [`Trig::shifted`].
pub const SMALL_ANGLE: f64 = 1e-2;

impl Trig {
    /// sin/cos of `x`'s angles, where `x`'s angles are `base_x`'s plus small increments.
    ///
    /// An RK stage's angles differ from the step start's by h·(rate), typically
    /// 1e-4 rad; sin(a+δ) = sin a·cos δ + cos a·sin δ with a short series for δ
    /// costs a fraction of three fresh sincos calls. Falls back to [`Trig::of`]
    /// when an increment is not small.
    #[inline]
    pub fn shifted(&self, base_x: &State, x: &State) -> Self {
        let dp = x[idx::PHI] - base_x[idx::PHI];
        let dt = x[idx::THETA] - base_x[idx::THETA];
        let ds = x[idx::PSI] - base_x[idx::PSI];
        if dp.abs() > SMALL_ANGLE || dt.abs() > SMALL_ANGLE || ds.abs() > SMALL_ANGLE {
            return Self::of(x);
        }
        let rot = |s0: f64, c0: f64, d: f64| {
            let (sd, cd) = sincos_small(d);
            (s0 * cd + c0 * sd, c0 * cd - s0 * sd)
        };
        let (sphi, cphi) = rot(self.sphi, self.cphi, dp);
        let (stheta, ctheta) = rot(self.stheta, self.ctheta, dt);
        let (spsi, cpsi) = rot(self.spsi, self.cpsi, ds);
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

    #[test]
    fn shifted_trig_matches_direct() {
        let base = [0.3, 0.0, -0.7, 0.0, 2.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let t0 = Trig::of(&base);
        for d in [0.0, 1e-7, -3e-4, 5e-3, -9.9e-3] {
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
