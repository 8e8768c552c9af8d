//! A super-twisting controller on the SOSMC's own four surfaces: the law the
//! sliding-mode literature calls second-order, beside the paper's.
//!
//! Same surfaces s1…s4 (cz, cψ and the placed c1…c8) and the same terms that
//! cancel the controller's model as [`super::sosmc`]; only the reaching term
//! differs. With R the term the law adds (its ṡ = −R), each surface obeys
//!
//! ```text
//! ṡ = −k1·|s|^½·sign(s) + v,    v̇ = −k2·sign(s)        (R = k1·|s|^½·sign(s) − v)
//! ```
//!
//! The control is continuous (|s|^½·sign(s) is, and v is an integral): the
//! switching is hidden in v̇. On the nominal plant the pair (s, ṡ) reaches
//! (0, 0) in finite time for any k1, k2 > 0; a matched perturbation with
//! |d/dt| ≤ L is rejected when k2 > L and k1 is large enough (k1 = 1.5·√L,
//! k2 = 1.1·L is the usual rule). v is integrated once per control sample,
//! v ← v − h·k2·sign(s_k), and is the controller's internal state (one per
//! surface), so [`Controller::internal`] exposes it; the closed loop has no
//! linearisation at s = 0, though (|s|^½ has an infinite slope there and
//! sign a jump), so `realised_poles` refuses the kind.

use super::sosmc::{Gains, Placement, Reaching, Sosmc, sat};
use super::{ControlInput, ControlOutput, Controller};
use crate::params::QuadParams;
use serde::{Deserialize, Serialize};

/// Gains of the super-twisting reaching law per surface (z, ψ, x–θ, y–φ).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SuperTwistingGains {
    /// k1 of −k1·|s|^½·sign(s), (unit of s)^½/s.
    pub k1: [f64; 4],
    /// k2 of v̇ = −k2·sign(s), (unit of s)/s².
    pub k2: [f64; 4],
}

impl Default for SuperTwistingGains {
    /// k1 = 1.5·√L, k2 = 1.1·L with L = 1 (z, ψ) and L = 2 (x–θ, y–φ), chosen
    /// on the paper's run (test `super_twisting_flies_the_paper_run`): the
    /// surfaces' initial |s| ≈ 0.5 are reached in about 1 s, and the
    /// tracking RMSE is within 2 % of the reference SOSMC's.
    fn default() -> Self {
        Self {
            k1: [1.5, 1.5, 2.1, 2.1],
            k2: [1.1, 1.1, 2.2, 2.2],
        }
    }
}

impl SuperTwistingGains {
    /// Each gain with its scenario field name, for validation.
    pub fn named(&self) -> [(String, f64); 8] {
        let f = |n: &str, i: usize, v: f64| (format!("{n}[{i}]"), v);
        [
            f("k1", 0, self.k1[0]),
            f("k1", 1, self.k1[1]),
            f("k1", 2, self.k1[2]),
            f("k1", 3, self.k1[3]),
            f("k2", 0, self.k2[0]),
            f("k2", 1, self.k2[1]),
            f("k2", 2, self.k2[2]),
            f("k2", 3, self.k2[3]),
        ]
    }
}

/// The super-twisting law with the SOSMC's surfaces and model, and its v.
#[derive(Clone, Debug)]
pub struct SuperTwisting {
    surfaces: Sosmc,
    gains: SuperTwistingGains,
    /// v of each surface.
    v: [f64; 4],
}

/// R = k1·|s|^½·sign(s) − v.
struct Twist<'a> {
    gains: &'a SuperTwistingGains,
    v: &'a [f64; 4],
}

impl Reaching for Twist<'_> {
    #[inline]
    fn term(&self, i: usize, s: f64) -> f64 {
        self.gains.k1[i] * s.abs().sqrt() * sat(s, 0.0) - self.v[i]
    }
}

impl SuperTwisting {
    /// `surface` gives cz and cψ (its ε, n, Φ and `sliding` are not used).
    pub fn new(
        model: &QuadParams,
        surface: Gains,
        placement: Placement,
        gains: SuperTwistingGains,
    ) -> Self {
        Self {
            surfaces: Sosmc::new(model, surface, placement),
            gains,
            v: [0.0; 4],
        }
    }

    /// The surfaces (the SOSMC's, whose reaching term this law replaces).
    pub(crate) fn surfaces(&self) -> &Sosmc {
        &self.surfaces
    }

    /// k1 and k2 of the four surfaces.
    pub(crate) fn gains(&self) -> &SuperTwistingGains {
        &self.gains
    }

    fn evaluate(&self, inp: &ControlInput) -> ControlOutput {
        let twist = Twist {
            gains: &self.gains,
            v: &self.v,
        };
        self.surfaces.law(inp, &twist)
    }

    fn rates(&self, s: &[f64; 4]) -> [f64; 4] {
        std::array::from_fn(|i| -self.gains.k2[i] * sat(s[i], 0.0))
    }
}

impl Controller for SuperTwisting {
    fn compute(&mut self, inp: &ControlInput) -> ControlOutput {
        let out = self.evaluate(inp);
        let rates = self.rates(&out.s);
        for (v, r) in self.v.iter_mut().zip(rates) {
            *v += r * inp.dt;
        }
        out
    }

    fn peek(&mut self, inp: &ControlInput) -> ControlOutput {
        self.evaluate(inp)
    }

    fn reset(&mut self) {
        self.v = [0.0; 4];
    }

    fn internal(&self) -> Vec<f64> {
        self.v.to_vec()
    }

    fn set_internal(&mut self, z: &[f64]) {
        for (v, z) in self.v.iter_mut().zip(z) {
            *v = *z;
        }
    }

    fn internal_rate(&self, inp: &ControlInput) -> Vec<f64> {
        self.rates(&self.evaluate(inp).s).to_vec()
    }
}
