//! The rotor mixer (paper eq. 7, with l counted once).
//!
//! ```text
//! [u1]   [ b  b  b  b] [ω1²]
//! [u2] = [ b  0 −b  0] [ω2²]
//! [u3]   [ 0 −b  0  b] [ω3²]
//! [u4]   [−k  k −k  k] [ω4²]
//! ```
//! u2 and u3 already enter the plant multiplied by l, so rows 2 and 3 carry
//! no l (the paper's printed eq. 7 counts it twice).

pub use crate::loop_config::MixerConfig;
use crate::state::Inputs;

/// Result of mixing one command.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mixed {
    /// Commanded ω² of the four rotors (before any clamp).
    pub omega_sq: [f64; 4],
    /// False when some ω² < 0: the command cannot be produced by real rotors.
    pub realisable: bool,
    /// The u the plant receives: the command itself, or the clamped rotors' u.
    pub u: Inputs,
}

/// ω² = M⁻¹ u, solved in closed form:
/// with A = (u1/b − u4/k)/2 = ω1²+ω3² and B = (u1/b + u4/k)/2 = ω2²+ω4²,
/// ω1² = (A + u2/b)/2, ω3² = (A − u2/b)/2, ω4² = (B + u3/b)/2, ω2² = (B − u3/b)/2.
#[inline]
pub fn omega_sq(b: f64, k: f64, u: &Inputs) -> [f64; 4] {
    omega_sq_inv(1.0 / b, 1.0 / k, u)
}

/// [`omega_sq`] given 1/b and 1/k (a run's loop divides once, not every step).
#[inline(always)]
fn omega_sq_inv(ib: f64, ik: f64, u: &Inputs) -> [f64; 4] {
    let [u1, u2, u3, u4] = *u;
    let a = 0.5 * (u1 * ib - u4 * ik);
    let bb = 0.5 * (u1 * ib + u4 * ik);
    [
        0.5 * (a + u2 * ib),
        0.5 * (bb - u3 * ib),
        0.5 * (a - u2 * ib),
        0.5 * (bb + u3 * ib),
    ]
}

/// u = M ω².
#[inline]
pub fn inputs_from_omega_sq(b: f64, k: f64, w: &[f64; 4]) -> Inputs {
    [
        b * (w[0] + w[1] + w[2] + w[3]),
        b * (w[0] - w[2]),
        b * (w[3] - w[1]),
        k * (-w[0] + w[1] - w[2] + w[3]),
    ]
}

/// Mixes a command: rotor ω², the realisability flag and the realised u.
#[inline]
pub fn mix(cfg: &MixerConfig, b: f64, k: f64, u: &Inputs) -> Mixed {
    Mixer::new(cfg, b, k).mix(u)
}

/// [`mix`] for one run's rotors: b, k and their reciprocals, computed once.
#[derive(Clone, Copy, Debug)]
pub struct Mixer {
    cfg: MixerConfig,
    b: f64,
    k: f64,
    ib: f64,
    ik: f64,
}

impl Mixer {
    pub fn new(cfg: &MixerConfig, b: f64, k: f64) -> Self {
        Self {
            cfg: *cfg,
            b,
            k,
            ib: 1.0 / b,
            ik: 1.0 / k,
        }
    }

    /// The same bits as [`mix`]: 1/b and 1/k are the same divisions, made once.
    #[inline(always)]
    pub fn mix(&self, u: &Inputs) -> Mixed {
        let (cfg, b, k) = (&self.cfg, self.b, self.k);
        let w = omega_sq_inv(self.ib, self.ik, u);
        // Not short-circuited: four comparisons side by side, no branches.
        let realisable = w.iter().fold(true, |ok, &v| ok & (v >= 0.0));
        let u_real = if cfg.saturate {
            let c = w.map(|v| v.clamp(0.0, cfg.omega_sq_max));
            inputs_from_omega_sq(b, k, &c)
        } else {
            *u
        };
        Mixed {
            omega_sq: w,
            realisable,
            u: u_real,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// Eq. 7's matrix as the spec writes it, l not counted.
    fn eq7(b: f64, k: f64) -> [[f64; 4]; 4] {
        [
            [b, b, b, b],
            [b, 0.0, -b, 0.0],
            [0.0, -b, 0.0, b],
            [-k, k, -k, k],
        ]
    }

    fn unit(j: usize) -> [f64; 4] {
        let mut e = [0.0; 4];
        e[j] = 1.0;
        e
    }

    /// Column j of M is u for ω² = e_j: every entry equals eq. 7's, exactly
    /// (b and k distinct from each other and from 1, so a swapped row or
    /// coefficient, or an l in rows 2 and 3, would show).
    #[test]
    fn mixer_matrix_is_eq7_entry_by_entry() {
        for (b, k) in [(5.0, 2.0), (3.0, 0.7)] {
            let m = eq7(b, k);
            for j in 0..4 {
                let col = inputs_from_omega_sq(b, k, &unit(j));
                for i in 0..4 {
                    assert_eq!(col[i], m[i][j], "M[{i}][{j}] for b = {b}, k = {k}");
                }
            }
        }
    }

    /// `omega_sq` is the inverse of eq. 7's M (checked with the matrix above,
    /// not with `inputs_from_omega_sq`): M·omega_sq(e_i) = e_i for each unit u.
    #[test]
    fn omega_sq_inverts_eq7() {
        for (b, k) in [(5.0, 2.0), (3.0, 0.7)] {
            let m = eq7(b, k);
            for j in 0..4 {
                let w = omega_sq(b, k, &unit(j));
                for i in 0..4 {
                    let v: f64 = (0..4).map(|c| m[i][c] * w[c]).sum();
                    let want = if i == j { 1.0 } else { 0.0 };
                    assert!((v - want).abs() < 1e-15, "(M·M⁻¹)[{i}][{j}] = {v}");
                }
            }
        }
    }

    #[test]
    fn mixer_inverts() {
        let u = [10.0, 0.3, -0.2, 0.1];
        let w = omega_sq(5.0, 2.0, &u);
        let back = inputs_from_omega_sq(5.0, 2.0, &w);
        for i in 0..4 {
            assert!((back[i] - u[i]).abs() < 1e-12, "{back:?} vs {u:?}");
        }
    }

    #[test]
    fn unrealisable_flagged_and_clamped() {
        let cfg = MixerConfig {
            saturate: true,
            omega_sq_max: 100.0,
            ..Default::default()
        };
        // A large roll moment with tiny thrust needs ω3² < 0.
        let m = mix(&cfg, 5.0, 2.0, &[1.0, 5.0, 0.0, 0.0]);
        assert!(!m.realisable);
        assert!(m.u[1] < 5.0, "clamped roll moment must shrink: {:?}", m.u);
        assert!(m.u.iter().all(|v| v.is_finite()));
    }
}
