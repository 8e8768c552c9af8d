//! A linear Kalman filter of one world axis: position p, velocity v and the
//! accelerometer's bias b along that axis, driven by the measured
//! acceleration a_m (the accelerometer rotated into the world, gravity
//! removed) and corrected by position fixes that arrive late.
//!
//! Model over a read interval h (derived here for this filter):
//!
//! ```text
//! p ← p + h·v + h²/2·(a_m − b)        F(h) = | 1  h  −h²/2 |
//! v ← v + h·(a_m − b)                        | 0  1  −h    |
//! b ← b (+ walk)                             | 0  0   1    |
//! Q(h) = q_a·| h³/3  h²/2  0 |  + diag(0, 0, q_b·h)
//!            | h²/2  h     0 |
//!            | 0     0     0 |
//! ```
//!
//! Q's first term is the covariance that white acceleration noise of density
//! q_a builds over h (∫₀ʰ (s, 1)(s, 1)ᵀ q_a ds); the bias walk's coupling into
//! p and v (terms of order q_b·h³) is left out. The three axes share one
//! covariance: their models and noises are the same.
//!
//! A fix z of the position taken D steps (T = D·h) before it arrives is
//! compared with the position estimated then (kept in a history), and the
//! correction K·ν that the estimate would have received then is carried to
//! now through the model's transition F(T): the inputs since are known, and
//! the model is linear, so the correction's effect now is F(T)·K·ν. The gain
//! is computed from the current covariance (not the one at the fix's time):
//! an approximation whose cost is a slightly too small gain just after a
//! fast transient.

/// Covariance of (p, v, b), symmetric.
pub type Cov = [[f64; 3]; 3];

/// The shared covariance and noise figures of the three axes.
#[derive(Clone, Debug)]
pub struct AxisFilter {
    pub p: Cov,
    q_a: f64,
    q_b: f64,
    r: f64,
}

/// One axis's state estimate (p, v, b).
pub type AxisState = [f64; 3];

fn transition(h: f64) -> Cov {
    [[1.0, h, -0.5 * h * h], [0.0, 1.0, -h], [0.0, 0.0, 1.0]]
}

impl AxisFilter {
    /// `p0`: the initial covariance's diagonal; `sigma_fix`: a fix's σ.
    pub fn new(p0: [f64; 3], q_a: f64, q_b: f64, sigma_fix: f64) -> Self {
        let mut p = [[0.0; 3]; 3];
        for i in 0..3 {
            p[i][i] = p0[i];
        }
        // A fix without noise would give an infinite gain's 0/0: a floor of
        // 1 µm keeps S > 0.
        let s = sigma_fix.max(1e-6);
        Self {
            p,
            q_a,
            q_b,
            r: s * s,
        }
    }

    /// One axis's prediction over h with the measured acceleration `a`.
    pub fn predict_state(x: &mut AxisState, a: f64, h: f64) {
        let acc = a - x[2];
        x[0] += h * x[1] + 0.5 * h * h * acc;
        x[1] += h * acc;
    }

    /// The covariance's prediction over h: P ← F P Fᵀ + Q.
    pub fn predict_cov(&mut self, h: f64) {
        let f = transition(h);
        let fp = mat_mul(&f, &self.p);
        let mut p = mat_mul_t(&fp, &f);
        let (h2, h3) = (h * h, h * h * h);
        p[0][0] += self.q_a * h3 / 3.0;
        p[0][1] += self.q_a * h2 / 2.0;
        p[1][0] += self.q_a * h2 / 2.0;
        p[1][1] += self.q_a * h;
        p[2][2] += self.q_b * h;
        self.p = p;
    }

    /// The gain of a position fix, K = P·Hᵀ / (H·P·Hᵀ + r) with H = (1, 0, 0),
    /// and the covariance after it, P ← (I − K·H)·P (symmetrised).
    pub fn fix_gain(&mut self) -> [f64; 3] {
        let s = self.p[0][0] + self.r;
        let k = [self.p[0][0] / s, self.p[1][0] / s, self.p[2][0] / s];
        let row0 = self.p[0];
        let mut p = self.p;
        for i in 0..3 {
            for j in 0..3 {
                p[i][j] -= k[i] * row0[j];
            }
        }
        for i in 0..3 {
            for j in 0..i {
                let m = 0.5 * (p[i][j] + p[j][i]);
                p[i][j] = m;
                p[j][i] = m;
            }
        }
        self.p = p;
        k
    }

    /// The correction now of innovation `nu` of a fix `age` seconds old:
    /// F(age)·K·ν.
    pub fn correction(k: &[f64; 3], nu: f64, age: f64) -> [f64; 3] {
        let d = k.map(|ki| ki * nu);
        let f = transition(age);
        std::array::from_fn(|i| f[i][0] * d[0] + f[i][1] * d[1] + f[i][2] * d[2])
    }
}

fn mat_mul(a: &Cov, b: &Cov) -> Cov {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum()))
}

/// a·bᵀ.
fn mat_mul_t(a: &Cov, b: &Cov) -> Cov {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[j][k]).sum()))
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// A constant accelerometer bias on a vehicle at rest is found, and the
    /// position held, from late fixes alone.
    #[test]
    fn finds_a_constant_bias_from_late_fixes() {
        let h = 1e-3;
        let mut f = AxisFilter::new([1e-6, 1e-4, 1.0], 0.01, 1e-6, 1e-3);
        let mut x: AxisState = [0.0; 3];
        let bias = 0.3;
        let delay = 10usize;
        let mut history = vec![0.0; delay + 1];
        for k in 0..20_000usize {
            AxisFilter::predict_state(&mut x, bias, h);
            f.predict_cov(h);
            history[k % (delay + 1)] = x[0];
            if k % 10 == 0 && k >= delay {
                let then = history[(k - delay) % (delay + 1)];
                let gain = f.fix_gain();
                let c = AxisFilter::correction(&gain, 0.0 - then, delay as f64 * h);
                for i in 0..3 {
                    x[i] += c[i];
                }
            }
        }
        assert!((x[2] - bias).abs() < 1e-3, "bias {}", x[2]);
        assert!(x[0].abs() < 1e-3 && x[1].abs() < 1e-3, "{x:?}");
    }

    #[test]
    fn the_late_correction_is_the_early_one_carried_through_the_model() {
        // Correcting at the fix's time and predicting on equals predicting
        // and applying F(T)·K·ν now (inputs known, model linear).
        let (h, n) = (1e-3, 7);
        let k = [0.4, 3.0, -0.5];
        let nu = 0.02;
        let mut early: AxisState = [0.1, -0.2, 0.05];
        let mut late = early;
        for i in 0..3 {
            early[i] += k[i] * nu;
        }
        for s in 0..n {
            let a = 0.3 * s as f64;
            AxisFilter::predict_state(&mut early, a, h);
            AxisFilter::predict_state(&mut late, a, h);
        }
        let c = AxisFilter::correction(&k, nu, n as f64 * h);
        for i in 0..3 {
            assert!((late[i] + c[i] - early[i]).abs() < 1e-15, "{i}");
        }
    }
}
