//! The dominant line of a spectrum: its frequency and amplitude.
//!
//! The peak is the largest P_k over the bins with f_k ≥ f_min (the band
//! where chattering is looked for; below it lie the manoeuvre's own slow
//! moves). A sinusoid's power leaks over the Hann window's main lobe (±2 bins)
//! and a little beyond, so the line is read over the bins k_p − 3 … k_p + 3
//! (clipped to the spectrum and to the floor):
//!
//! ```text
//! power  p = Σ P_k·Δf                 (a sinusoid of amplitude A has p = A²/2)
//! f      = Σ f_k·P_k / Σ P_k          (the power-weighted centroid)
//! A      = √(2·p)
//! ```
//!
//! The centroid of the window's symmetric main lobe is the line's frequency,
//! within a small fraction of Δf wherever the line sits between bins
//! (off-grid leakage beyond ±3 bins is below 0.1 % of the power). A square
//! wave of amplitude a reads as its fundamental, A = 4a/π (the describing
//! function's first harmonic). At the Nyquist frequency a line's phase is not
//! observable; A is then √2 times its rms.

use super::welch::Psd;
use serde::{Deserialize, Serialize};

/// Half-width of the window over which the line is read, bins.
pub const LINE_HALF_WIDTH: usize = 3;

/// One line of a spectrum.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Line {
    /// Centroid frequency, Hz.
    pub freq: f64,
    /// Amplitude A = √(2·power) of the sinusoid with the line's power.
    pub amplitude: f64,
    /// The line's power Σ P_k·Δf over its bins.
    pub power: f64,
}

/// The strongest line at or above `f_min` Hz, or `None` when there is no bin
/// there or the spectrum is zero in that band.
pub fn dominant(p: &Psd, f_min: f64) -> Option<Line> {
    let from = (libm::ceil(f_min.max(0.0) / p.df) as usize).max(1);
    let (kp, &peak) = p
        .density
        .iter()
        .enumerate()
        .skip(from)
        .max_by(|a, b| a.1.total_cmp(b.1))?;
    if peak <= 0.0 {
        return None;
    }
    line_around(p, kp, from)
}

/// The line read over the bins around the largest one within ±3 bins of
/// `freq` Hz: how strongly one signal holds another's line (s3 at u3's).
pub fn line_at(p: &Psd, freq: f64) -> Option<Line> {
    let k = libm::round(freq / p.df);
    if !(k >= 1.0 && (k as usize) < p.density.len()) {
        return None;
    }
    let k = k as usize;
    let lo = k.saturating_sub(LINE_HALF_WIDTH).max(1);
    let hi = (k + LINE_HALF_WIDTH).min(p.density.len() - 1);
    let kp = (lo..=hi).max_by(|a, b| p.density[*a].total_cmp(&p.density[*b]))?;
    if p.density[kp] <= 0.0 {
        return None;
    }
    line_around(p, kp, 1)
}

/// The line over bins kp − 3 … kp + 3, none below `first`.
fn line_around(p: &Psd, kp: usize, first: usize) -> Option<Line> {
    let lo = kp.saturating_sub(LINE_HALF_WIDTH).max(first);
    let hi = (kp + LINE_HALF_WIDTH).min(p.density.len() - 1);
    let bins = &p.density[lo..=hi];
    let sum: f64 = bins.iter().sum();
    let moment: f64 = bins
        .iter()
        .enumerate()
        .map(|(i, v)| p.freq(lo + i) * v)
        .sum();
    let power = sum * p.df;
    Some(Line {
        freq: moment / sum,
        amplitude: libm::sqrt(2.0 * power),
        power,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectrum::welch::welch;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    const TWO_PI: f64 = 2.0 * core::f64::consts::PI;

    /// A sinusoid between bins (Δf = 0.977 Hz, f = 23.3 Hz) under a slow
    /// ramp and a 0.5 Hz swell (below f_min): its frequency within 1 % of Δf
    /// and its amplitude within 1 %.
    #[test]
    fn a_sinusoid_between_bins_is_recovered() {
        let fs = 1000.0;
        let x: Vec<f64> = (0..40_000)
            .map(|i| {
                let t = i as f64 / fs;
                0.3 * libm::sin(TWO_PI * 23.3 * t) + 2.0 * libm::sin(TWO_PI * 0.5 * t) + 0.01 * t
            })
            .collect();
        let p = welch(&x, fs, 1024).expect("long enough");
        let l = dominant(&p, 5.0).expect("a line");
        assert!((l.freq - 23.3).abs() < 0.01 * p.df, "{l:?}");
        assert!((l.amplitude - 0.3).abs() < 0.01 * 0.3, "{l:?}");
    }

    /// A square wave ±a at 12.5 Hz (period 80 samples at 1 kHz): the line
    /// is its fundamental, 4a/π, within 1 %.
    #[test]
    fn a_square_wave_reads_as_its_fundamental() {
        let fs = 1000.0;
        let a = 0.8;
        let x: Vec<f64> = (0..30_000)
            .map(|i| if (i / 40) % 2 == 0 { a } else { -a })
            .collect();
        let p = welch(&x, fs, 2000).expect("long enough");
        let l = dominant(&p, 2.0).expect("a line");
        assert!((l.freq - 12.5).abs() < 0.02, "{l:?}");
        let want = 4.0 * a / core::f64::consts::PI;
        assert!((l.amplitude - want).abs() < 0.01 * want, "{l:?}");
    }

    /// Beside a stronger line, `line_at` reads the weaker one where asked.
    #[test]
    fn a_line_is_read_where_asked() {
        let fs = 1000.0;
        let x: Vec<f64> = (0..40_000)
            .map(|i| {
                let t = i as f64 / fs;
                0.3 * libm::sin(TWO_PI * 23.3 * t) + libm::sin(TWO_PI * 61.0 * t)
            })
            .collect();
        let p = welch(&x, fs, 1024).expect("long enough");
        assert!((dominant(&p, 1.0).expect("a line").freq - 61.0).abs() < 0.05);
        let l = line_at(&p, 23.0).expect("a line");
        assert!((l.amplitude - 0.3).abs() < 0.01 * 0.3, "{l:?}");
        assert!(line_at(&p, 0.0).is_none() && line_at(&p, 600.0).is_none());
    }

    #[test]
    fn a_zero_signal_has_no_line() {
        let p = welch(&[0.0; 4096], 1000.0, 1024).expect("long enough");
        assert!(dominant(&p, 1.0).is_none());
        let p = welch(&[1.0; 4096], 1000.0, 1024).expect("long enough");
        assert!(dominant(&p, 1.0).is_none(), "a constant is taken out");
    }
}
