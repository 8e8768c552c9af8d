//! The super-twisting law ([`crate::control::super_twisting`]) on four runs
//! at once: the SOSMC's surfaces on the lanes ([`Sosmc4::law`]) with the
//! super-twisting's reaching term, and each lane's integral term v advanced
//! after the law as the scalar `Controller::compute` advances it:
//!
//! ```text
//! R_i = k1_i·√|s_i|·sign(s_i) − v_i        (the reaching term, in u)
//! v_i ← v_i + (−k2_i·sign(s_i))·dt          (after the output is made)
//! ```
//!
//! The same IEEE operations in the same order as the scalar law: √ is
//! correctly rounded everywhere ([`F4::sqrt`]), and sign is a choice between
//! 1, −1 and 0 made by the scalar function's comparisons (`sign4`).

use super::lanes::{F4, M4, State4};
use super::sosmc::{Output4, Reach4, Ref4, Sosmc4, sign4};
use super::trig::Trig4;
use crate::control::super_twisting::SuperTwisting;

/// Each lane's super-twisting law: the surfaces, k1, k2 and the integrals v.
#[derive(Clone, Copy, Debug, Default)]
pub struct SuperTwisting4 {
    surfaces: Sosmc4,
    k1: [F4; 4],
    k2: [F4; 4],
    v: [F4; 4],
}

/// The reaching term of the super-twisting's surfaces.
struct Twist4<'a> {
    k1: &'a [F4; 4],
    v: &'a [F4; 4],
}

impl Reach4 for Twist4<'_> {
    #[inline(always)]
    fn term(&self, i: usize, s: F4) -> F4 {
        self.k1[i] * s.abs().sqrt() * sign4(s) - self.v[i]
    }
}

impl SuperTwisting4 {
    /// Puts one run's law into lane `j`, its integrals at zero (the scalar
    /// run's `reset`).
    pub fn set_lane(&mut self, j: usize, law: &SuperTwisting) {
        self.surfaces.set_lane(j, law.surfaces());
        let g = law.gains();
        for i in 0..4 {
            self.k1[i].0[j] = g.k1[i];
            self.k2[i].0[j] = g.k2[i];
            self.v[i].0[j] = 0.0;
        }
    }

    /// Every lane's output at the step's start, then the integrals of the
    /// lanes in `commit` (those whose law samples at this step) advanced over
    /// the control period `dt`.
    #[inline(always)]
    pub fn compute(&mut self, x: &State4, t: &Trig4, r: &Ref4, dt: F4, commit: M4) -> Output4 {
        let out = self.surfaces.law(
            x,
            t,
            r,
            &Twist4 {
                k1: &self.k1,
                v: &self.v,
            },
        );
        let all = commit.all();
        for i in 0..4 {
            let rate = -self.k2[i] * sign4(out.s[i]);
            let next = self.v[i] + rate * dt;
            self.v[i] = if all {
                next
            } else {
                commit.select(next, self.v[i])
            };
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::sosmc::sat;
    use crate::lockstep::LANES;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// The lanes' sign and square root are the scalar functions bit for bit,
    /// NaN, ±0, ±∞ and subnormals included.
    #[test]
    fn sign_and_sqrt_are_the_scalar_functions() {
        let vals = [
            f64::NAN,
            0.0,
            -0.0,
            f64::MIN_POSITIVE / 4.0,
            -f64::MIN_POSITIVE / 4.0,
            1e-300,
            -2.5e-7,
            0.3,
            -0.3,
            7.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        for i in 0..vals.len() {
            let s = F4::from_fn(|j| vals[(i + j) % vals.len()]);
            let (sg, sq) = (sign4(s), s.abs().sqrt());
            for j in 0..LANES {
                let v = s.0[j];
                assert_eq!(sg.0[j].to_bits(), sat(v, 0.0).to_bits(), "sign({v})");
                assert_eq!(sq.0[j].to_bits(), v.abs().sqrt().to_bits(), "sqrt(|{v}|)");
            }
        }
    }
}
