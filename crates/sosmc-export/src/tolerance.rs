//! How far the f32 firmware may be from the f64 core, per command.
//!
//! f32's unit roundoff is ε = 2⁻²⁴ ≈ 6.0e-8: every input and gain is rounded to
//! f32 (relative ε each) and every operation adds ε relative to its result. A
//! sum of terms then errs by about (number of operations)·ε·Σ|terms|, so the
//! tolerance is what Σ|terms| can be against the command itself:
//!
//! - u1 = m·N/max(cφcθ, 0.1) and u4 = Jz·(…): a few terms of the size of the
//!   command (N is g plus corrections); ~20 operations. Tolerance 2⁹·ε·(1 + |u|).
//! - u2, u3: (J/l)·[c1·(ẍ_d − ẍ) + c2·ė − c4·θ̇ + …] with c1 = p1/g_x; ẍ is itself
//!   (u1/m)·(cφ sθ cψ + sφ sψ), so at a large tilt the bracket is a small difference
//!   of terms (J/l)·p1·|ẍ|/g_x ≈ 5.8·12·(1/0.1) ≈ 700 times the inputs' size, over
//!   ~40 operations. Tolerance 2¹³·ε·(1 + |u|) ≈ 4.9e-4·(1 + |u|).
//!
//! Measured (200,000 draws, every preset, yaw frame and drag-aware on and off),
//! in units of ε·(1 + |u|), for u1…u4: up to tilts of 0.96 rad and rates of
//! 3 rad/s 61, 1254, 1887, 93; near the paper's flight (tilts ≤ 0.1 rad, rates
//! ≤ 0.5 rad/s) 9, 227, 198, 62. A wrong gain moves a command by far more (a 5 %
//! change of ε3 moves u3 by 0.025·Jy/l ≈ 0.15 at sat = 1).

/// f32's unit roundoff, 2⁻²⁴.
pub const UNIT_ROUNDOFF: f64 = f32::EPSILON as f64 / 2.0;

/// The multiples of ε·(1 + |u|) allowed for u1…u4.
pub const FACTOR: [f64; 4] = [512.0, 8192.0, 8192.0, 512.0];

/// The largest |u_f32 − u_f64| accepted for command `i` (0 = u1) whose f64 value is `u`.
pub fn u_tolerance(i: usize, u: f64) -> f64 {
    FACTOR[i.min(3)] * UNIT_ROUNDOFF * (1.0 + u.abs())
}

/// The same for ω² demand `i` of the rotors: ω² = M⁻¹u mixes u1/b with u2/b, u3/b
/// and u4/k, each with its own tolerance, so the tolerance is theirs carried through
/// the mixer: (tol(u1)/b + tol(u2 or u3)/b + tol(u4)/k)/4 (rows of M⁻¹ have |entries| ≤ 1/(4b), 1/(2b), 1/(4k)).
pub fn omega_sq_tolerance(u: &[f64; 4], b: f64, k: f64) -> f64 {
    let t = |i: usize| u_tolerance(i, u[i]);
    (t(0) / b + 2.0 * t(1).max(t(2)) / b + t(3) / k) / 4.0 + UNIT_ROUNDOFF * 16.0
}
