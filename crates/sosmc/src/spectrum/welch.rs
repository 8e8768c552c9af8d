//! One-sided power spectral density by Welch's method: the record cut into
//! segments of M samples overlapping by half, each with its mean removed and
//! a Hann window applied, their periodograms averaged.
//!
//! For a record x_0 … x_{L−1} sampled at f_s, segment j starts at j·M/2 and
//! there are K = ⌊(L − M)/(M/2)⌋ + 1 of them (the samples after the last
//! whole segment are left out). With the periodic Hann window
//! w_n = ½(1 − cos(2πn/M)), U = Σ w_n², y_n = (x_{j·M/2+n} − mean_j)·w_n and
//! Y_k its real DFT (k = 0 … M/2),
//!
//! ```text
//! P_k = (c_k / (f_s·U)) · (1/K) Σ_j |Y_k|²,   c_k = 1 at k = 0 and k = M/2, else 2
//! Δf  = f_s / M,   f_k = k·Δf
//! ```
//!
//! This is the density scaling: by Parseval, Σ_n y_n² = (1/M) Σ_{two-sided} |Y_k|²,
//! so Σ_k P_k·Δf = (1/K) Σ_j Σ_n y_n² / U, the window-weighted variance of
//! each segment averaged over the segments, which for a stationary signal is
//! its variance (a sinusoid of amplitude A contributes A²/2). The units of
//! P are those of x² per Hz.
//!
//! The DFT is the `realfft` crate's (scalar code, the same on every target).
//! Its twiddle factors come from the platform's sin/cos, so a PSD may differ
//! between native and wasm32 builds in its last bits; the simulation's own
//! bits are not touched.

use realfft::RealFftPlanner;
use serde::{Deserialize, Serialize};

/// A one-sided power spectral density on the grid f_k = k·Δf, k = 0 … M/2.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Psd {
    /// Sampling rate f_s of the record, Hz.
    pub fs: f64,
    /// Segment length M, samples.
    pub segment: usize,
    /// Segments averaged, K.
    pub segments: usize,
    /// Bin spacing Δf = f_s/M, Hz.
    pub df: f64,
    /// P_k, (unit of x)²/Hz.
    pub density: Vec<f64>,
}

impl Psd {
    /// f_k = k·Δf, Hz.
    pub fn freq(&self, k: usize) -> f64 {
        k as f64 * self.df
    }

    /// Σ_k P_k·Δf over the bins with f_k ≥ `f_lo` (Hz): the power above a
    /// frequency. With `f_lo` ≤ 0 it is the whole variance (module doc).
    pub fn power_above(&self, f_lo: f64) -> f64 {
        let from = if f_lo <= 0.0 {
            0
        } else {
            libm::ceil(f_lo / self.df) as usize
        };
        self.density.iter().skip(from).sum::<f64>() * self.df
    }
}

/// The periodic Hann window of length M: w_n = ½(1 − cos(2πn/M)).
pub fn hann(m: usize) -> Vec<f64> {
    let two_pi = 2.0 * core::f64::consts::PI;
    (0..m)
        .map(|n| 0.5 * (1.0 - libm::cos(two_pi * n as f64 / m as f64)))
        .collect()
}

/// The Welch PSD of `x` sampled at `fs` Hz with segments of `segment`
/// samples (module doc). `None` when the record is shorter than one segment,
/// the segment is shorter than 4 samples, `fs` is not a positive finite
/// number, or some sample is not finite.
pub fn welch(x: &[f64], fs: f64, segment: usize) -> Option<Psd> {
    let m = segment;
    if m < 4 || x.len() < m || !(fs.is_finite() && fs > 0.0) || x.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let hop = m / 2;
    let count = (x.len() - m) / hop + 1;
    let w = hann(m);
    let u: f64 = w.iter().map(|v| v * v).sum();
    let fft = RealFftPlanner::<f64>::new().plan_fft_forward(m);
    let mut input = fft.make_input_vec();
    let mut output = fft.make_output_vec();
    let mut scratch = fft.make_scratch_vec();
    let mut acc = vec![0.0; output.len()];
    for j in 0..count {
        let seg = &x[j * hop..j * hop + m];
        let mean = seg.iter().sum::<f64>() / m as f64;
        for n in 0..m {
            input[n] = (seg[n] - mean) * w[n];
        }
        // The lengths were made by the plan itself: the transform cannot refuse them.
        fft.process_with_scratch(&mut input, &mut output, &mut scratch)
            .ok()?;
        for (a, y) in acc.iter_mut().zip(&output) {
            *a += y.re * y.re + y.im * y.im;
        }
    }
    let last = acc.len() - 1;
    let scale = 1.0 / (fs * u * count as f64);
    let density = acc
        .iter()
        .enumerate()
        .map(|(k, a)| {
            // Both ends of the one-sided spectrum appear once in the two-sided
            // one (the Nyquist bin only when M is even).
            let edge = k == 0 || (k == last && m.is_multiple_of(2));
            a * scale * if edge { 1.0 } else { 2.0 }
        })
        .collect();
    Some(Psd {
        fs,
        segment: m,
        segments: count,
        df: fs / m as f64,
        density,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::noise::Pcg32;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    fn sinusoid_and_noise(n: usize, fs: f64, f: f64, a: f64, sigma: f64) -> Vec<f64> {
        let mut rng = Pcg32::new(7, 0);
        (0..n)
            .map(|i| {
                let t = i as f64 / fs;
                // Box–Muller: a Gaussian sample of standard deviation σ.
                let (u1, u2) = (rng.next_f64().max(1e-300), rng.next_f64());
                let g =
                    libm::sqrt(-2.0 * libm::log(u1)) * libm::cos(2.0 * core::f64::consts::PI * u2);
                a * libm::sin(2.0 * core::f64::consts::PI * f * t + 0.3) + sigma * g + 1.5
            })
            .collect()
    }

    /// The scaling identity: Σ P_k·Δf is exactly the segments' window-weighted
    /// variance Σ (x − mean)²w² / Σ w², averaged (to rounding), whatever the signal.
    #[test]
    fn the_density_sums_to_the_window_weighted_variance() {
        let x = sinusoid_and_noise(5000, 1000.0, 37.0, 0.7, 0.2);
        let m = 512;
        let p = welch(&x, 1000.0, m).expect("long enough");
        let w = hann(m);
        let u: f64 = w.iter().map(|v| v * v).sum();
        let mut want = 0.0;
        for j in 0..p.segments {
            let seg = &x[j * m / 2..j * m / 2 + m];
            let mean = seg.iter().sum::<f64>() / m as f64;
            want += seg
                .iter()
                .zip(&w)
                .map(|(v, wn)| (v - mean) * (v - mean) * wn * wn)
                .sum::<f64>()
                / u;
        }
        want /= p.segments as f64;
        let got = p.power_above(0.0);
        assert!((got - want).abs() <= 1e-12 * want, "{got} vs {want}");
        assert_eq!(p.segments, (5000 - 512) / 256 + 1);
        assert_eq!(p.density.len(), 257);
    }

    /// Parseval on a known signal: a sinusoid of amplitude A plus white noise
    /// of standard deviation σ (and a constant, which the segment means take
    /// out) has variance A²/2 + σ²; Σ P·Δf recovers it within 2 %, and the
    /// noise floor away from the line is the white density 2σ²/f_s.
    #[test]
    fn parseval_on_a_sinusoid_and_noise() {
        let (fs, a, sigma) = (1000.0, 0.7, 0.2);
        let x = sinusoid_and_noise(60_000, fs, 37.0, a, sigma);
        let p = welch(&x, fs, 1024).expect("long enough");
        let var = a * a / 2.0 + sigma * sigma;
        let got = p.power_above(0.0);
        assert!((got - var).abs() < 0.02 * var, "{got} vs {var}");
        // Between 200 and 400 Hz only noise: its mean density is 2σ²/f_s within 5 %.
        let (k0, k1) = ((200.0 / p.df) as usize, (400.0 / p.df) as usize);
        let floor = p.density[k0..k1].iter().sum::<f64>() / (k1 - k0) as f64;
        let white = 2.0 * sigma * sigma / fs;
        assert!((floor - white).abs() < 0.05 * white, "{floor} vs {white}");
    }

    #[test]
    fn too_short_or_not_finite_gives_none() {
        assert!(welch(&[0.0; 100], 1000.0, 128).is_none());
        assert!(welch(&[0.0; 100], 0.0, 64).is_none());
        let mut x = vec![0.0; 100];
        x[3] = f64::NAN;
        assert!(welch(&x, 1000.0, 64).is_none());
        assert!(welch(&[0.0; 100], 1000.0, 64).is_some());
    }
}
