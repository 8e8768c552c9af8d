//! The rotor mixer (paper eq. 7, l counted once) and the rotors' limits.
//!
//! ```text
//! [u1]   [ b  b  b  b] [ω1²]
//! [u2] = [ b  0 −b  0] [ω2²]
//! [u3]   [ 0 −b  0  b] [ω3²]
//! [u4]   [−k  k −k  k] [ω4²]
//! ```
//! Inverted in closed form: with A = (u1/b − u4/k)/2 = ω1² + ω3² and
//! B = (u1/b + u4/k)/2 = ω2² + ω4², ω1² = (A + u2/b)/2, ω3² = (A − u2/b)/2,
//! ω4² = (B + u3/b)/2, ω2² = (B − u3/b)/2 (the core's `mixer.rs`, same grouping).

use crate::real::Real;

/// The rotors' limits. The rotor command is always clamped to [0, ω²max]: a
/// motor cannot spin at a negative ω². `saturate` says whether the lab's plant
/// was flown with that clamp (then the realised u is M·clamped ω²).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits<F> {
    pub saturate: bool,
    pub omega_sq_max: F,
}

/// ω² = M⁻¹ u.
#[inline(always)]
pub fn omega_sq<F: Real>(b: F, k: F, u: &[F; 4]) -> [F; 4] {
    let [u1, u2, u3, u4] = *u;
    let half = F::of(0.5);
    let (ib, ik) = (F::ONE / b, F::ONE / k);
    let a = half * (u1 * ib - u4 * ik);
    let bb = half * (u1 * ib + u4 * ik);
    [
        half * (a + u2 * ib),
        half * (bb - u3 * ib),
        half * (a - u2 * ib),
        half * (bb + u3 * ib),
    ]
}

/// u = M ω².
#[inline(always)]
pub fn inputs_from_omega_sq<F: Real>(b: F, k: F, w: &[F; 4]) -> [F; 4] {
    [
        b * (w[0] + w[1] + w[2] + w[3]),
        b * (w[0] - w[2]),
        b * (w[3] - w[1]),
        k * (-w[0] + w[1] - w[2] + w[3]),
    ]
}
