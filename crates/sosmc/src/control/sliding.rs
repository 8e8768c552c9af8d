//! How the SOSMC's reaching law ṡ = −ε·sat(s/Φ) − n·s is discretised at the
//! control period h: explicitly (the paper's, and the default) or implicitly.
//!
//! Each law is `u = (terms that cancel the model) + R`, R the reaching term
//! (the law's ṡ is −R, so R = −ṡ_wanted). Explicit: R is the law at the
//! sample, R = ε·sat(s_k/Φ) + n·s_k, held over [t_k, t_k + h). With Φ = 0 one
//! sample moves s by about −h·ε·sign(s_k), so once s is within h·ε of 0 it is
//! pushed across: s and u flip sign at every sample (numerical chattering of
//! amplitude h·ε that no continuous-time argument sees).
//!
//! Implicit: the law is evaluated at the *end* of the sample, the set-valued
//! Sign solved exactly,
//!
//! ```text
//! s_{k+1} = s_k − h·ε·v − h·n·s_{k+1},   v ∈ Sat(s_{k+1}/Φ)   (Sign(s_{k+1}) when Φ = 0)
//! ```
//!
//! Solved for v: with d = Φ·(1 + h·n) + h·ε,
//!
//! ```text
//! v = clamp(s_k/d, −1, 1),   s_{k+1} = (s_k − h·ε·v)/(1 + h·n)
//! ```
//!
//! (|s_k| ≤ d: s_{k+1} = s_k/(1 + h·n + h·ε/Φ) inside the layer, and exactly 0
//! when Φ = 0; beyond it v = sign(s_k) and s_{k+1} keeps s_k's sign.) The
//! reaching term that moves s from s_k to s_{k+1} over the sample is
//! R = (s_k − s_{k+1})/h = ε·v + n·s_{k+1}, which simplifies to
//!
//! ```text
//! R = (ε·v + n·s_k)/(1 + h·n)
//! ```
//!
//! With Φ = 0 and |s_k| ≤ h·ε that is R = s_k/h: the sample removes what is
//! left of s (to first order in h; the plant's drift within the sample leaves
//! an O(h²) residue that the next sample removes), so s stays at 0 and u is
//! smooth instead of switching. Far from the surface (|s_k| > d) R differs
//! from the explicit term only by the factor 1/(1 + h·n) on n·s_k + ε·sign(s_k),
//! and as h → 0 both forms become the continuous law.

use serde::{Deserialize, Serialize};

/// Which discretisation of the reaching law the SOSMC uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Sliding {
    /// R = ε·sat(s_k/Φ) + n·s_k at the sample, held (the paper's; today's bits).
    #[default]
    Explicit,
    /// The law solved at the sample's end, the set-valued sign exactly
    /// ([`implicit_reach`]): no numerical chattering with Φ = 0.
    Implicit,
}

impl Sliding {
    pub const ALL: [Sliding; 2] = [Sliding::Explicit, Sliding::Implicit];

    /// The scenario's (and the CLI's) name for it.
    pub fn name(self) -> &'static str {
        match self {
            Sliding::Explicit => "explicit",
            Sliding::Implicit => "implicit",
        }
    }

    pub fn from_name(s: &str) -> Result<Self, String> {
        Self::ALL
            .into_iter()
            .find(|k| k.name() == s.trim())
            .ok_or_else(|| {
                format!("unknown sliding discretisation `{s}` (one of: explicit, implicit)")
            })
    }
}

/// The implicit reaching term R = (ε·v + n·s)/(1 + h·n), v = clamp(s/d, −1, 1),
/// d = Φ·(1 + h·n) + h·ε, for the surface value `s` at a sample and the
/// control period `h` (see the module's derivation). When d ≤ 0 (ε = 0 with
/// Φ = 0, or gains so negative that no v solves the inclusion) v is sign(s).
#[inline]
pub fn implicit_reach(eps: f64, n: f64, phi: f64, h: f64, s: f64) -> f64 {
    let grow = 1.0 + h * n;
    let d = phi * grow + h * eps;
    let v = if d > 0.0 {
        (s / d).clamp(-1.0, 1.0)
    } else {
        super::sosmc::sat(s, 0.0)
    };
    (eps * v + n * s) / grow
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The term solves the implicit inclusion: s' = s − h·R is what
    /// s' = s − h·ε·v − h·n·s' gives with v ∈ Sat(s'/Φ).
    #[test]
    fn the_term_solves_the_implicit_step() {
        let (eps, n, h) = (0.5, 5.0, 1e-3);
        for phi in [0.0, 0.05] {
            for s in [-1.0, -0.04, -3e-4, 0.0, 2e-4, 4.9e-4, 0.03, 0.8] {
                let r = implicit_reach(eps, n, phi, h, s);
                let next = s - h * r;
                // v from the step itself, then checked against Sat(next/Φ).
                let v = (s - next - h * n * next) / (h * eps);
                assert!(v.abs() <= 1.0 + 1e-12, "Φ {phi}, s {s}: v {v}");
                // On the surface (up to rounding) any v in [−1, 1] is in Sign(0).
                let on = next.abs() < 1e-15;
                if phi > 0.0 && next.abs() < phi {
                    assert!((v - next / phi).abs() < 1e-9, "Φ {phi}, s {s}: v {v}");
                } else if !on {
                    assert!((v - next.signum()).abs() < 1e-9, "Φ {phi}, s {s}: v {v}");
                }
                if phi == 0.0 && s.abs() <= h * eps {
                    assert!(on, "within h·ε the sample lands on the surface: {next}");
                }
            }
        }
    }

    /// Far from the surface and as h → 0 it is the explicit term.
    #[test]
    fn it_tends_to_the_explicit_term() {
        let (eps, n, phi, s) = (0.8, 2.0, 0.05, 0.3);
        let explicit = eps * super::super::sosmc::sat(s, phi) + n * s;
        let gap = |h: f64| (implicit_reach(eps, n, phi, h, s) - explicit).abs();
        assert!(gap(1e-3) > 0.0);
        assert!(gap(1e-6) < 1e-5 && gap(1e-6) < gap(1e-3) / 100.0);
        assert!((implicit_reach(0.0, 2.0, 0.0, 1e-3, 0.1) - 0.2 / 1.002).abs() < 1e-15);
    }

    #[test]
    fn names_round_trip() {
        for k in Sliding::ALL {
            assert_eq!(Sliding::from_name(k.name()), Ok(k));
        }
        assert!(Sliding::from_name("semi").is_err());
    }
}
