//! Chattering, measured: from a finished run's recorded samples (never inside
//! the simulation loop, which stays as fast as it was), the chattering index
//! per input ([`variation`]), the Welch spectra of u2, u3 (commanded and
//! applied) and of the sliding variables s1 … s4 ([`mod@welch`]), each spectrum's
//! dominant line above a floor frequency ([`peak`]) and its power above the
//! motors' bandwidth.
//!
//! **What is analysed.** The samples at the recorded steps, at the rate
//! f_s = 1/(dt·record_every); a completed run's last sample (the final
//! state, whose control is never applied) is left out, so that with
//! `record_every = 1` the index times the run's length is
//! [`crate::metrics::Metrics::chattering`]. The spectra only see up to
//! f_s/2: the 500 Hz flip of the pure sign at dt = 1 ms needs every step
//! recorded (`sosmc run` records every step for this analysis, whatever the
//! trajectory's `record_every`).
//!
//! **Segment.** M = 2^round(log₂(2 s·f_s)) samples, about 2 s (2,048 at
//! 1 kHz: Δf = 0.488 Hz, 47 segments over the paper's 50 s), halved while the
//! record is shorter than M; no spectrum under [`MIN_SEGMENT`] samples.
//!
//! **Bandwidth.** The motors' 1/(2πτ) when the scenario has a rotor lag τ
//! (`mixer.motor.tau`; the slowest rotor's when they differ); otherwise [`DEFAULT_BANDWIDTH_HZ`], the bandwidth of
//! a τ = 20 ms motor (typical of a small quadrotor, and one of the lags the
//! studies fly).
//!
//! **Floor.** The dominant line is looked for at f ≥ [`DEFAULT_FLOOR_HZ`]
//! (1 Hz): the reference's moves and the designs' poles (≤ 2 rad/s for the
//! paper's) live below it.
//!
//! **Predicted.** Beside the measured figures, [`describing`]'s limit cycle
//! of each tilt channel at hover on the last waypoint.

pub mod describing;
pub mod peak;
pub mod variation;
pub mod welch;

pub use describing::{Cycle, Predicted, Prediction, predict};
pub use peak::{Line, dominant};
pub use variation::{ChatterIndex, chatter_index};
pub use welch::{Psd, welch};

use crate::scenario::Scenario;
use crate::sim::{Outcome, Sample, SimResult};
use serde::{Deserialize, Serialize};

/// The rotors' bandwidth used without a motor model, Hz: 1/(2π·20 ms).
pub const DEFAULT_BANDWIDTH_HZ: f64 = 1.0 / (2.0 * core::f64::consts::PI * 0.02);
/// The lowest frequency the dominant line is looked for at, Hz.
pub const DEFAULT_FLOOR_HZ: f64 = 1.0;
/// The segment's target length, s.
pub const SEGMENT_SECONDS: f64 = 2.0;
/// The shortest segment a spectrum is made with, samples.
pub const MIN_SEGMENT: usize = 64;

/// What the analysis may be told; the defaults are the module doc's.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SpectrumOptions {
    /// Segment length M, samples (None: about [`SEGMENT_SECONDS`]).
    pub segment: Option<usize>,
    /// Floor of the dominant line, Hz (None: [`DEFAULT_FLOOR_HZ`]).
    pub floor_hz: Option<f64>,
    /// Bandwidth, Hz (None: the motors', else [`DEFAULT_BANDWIDTH_HZ`]).
    pub bandwidth_hz: Option<f64>,
}

/// One signal's spectrum, summarised.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SignalSpectrum {
    /// Σ P·Δf: the signal's variance about its segments' means.
    pub variance: f64,
    /// The strongest line at or above the floor.
    pub dominant: Option<Line>,
    /// Σ P·Δf over f ≥ the bandwidth.
    pub power_above_bandwidth: f64,
    /// `power_above_bandwidth` / `variance` (0 for a constant signal).
    pub fraction_above_bandwidth: f64,
}

impl SignalSpectrum {
    fn of(p: &Psd, floor: f64, bandwidth: f64) -> Self {
        let variance = p.power_above(0.0);
        let above = p.power_above(bandwidth);
        Self {
            variance,
            dominant: dominant(p, floor),
            power_above_bandwidth: above,
            fraction_above_bandwidth: if variance > 0.0 {
                above / variance
            } else {
                0.0
            },
        }
    }
}

/// The spectra of the signals the issue names, by key.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Spectra {
    /// Commanded u2 (roll torque, y–φ) and u3 (pitch torque, x–θ).
    pub u2: SignalSpectrum,
    pub u3: SignalSpectrum,
    /// The u2, u3 the plant received (after the delay, the motors, the clamp).
    pub u2_applied: SignalSpectrum,
    pub u3_applied: SignalSpectrum,
    /// Sliding variables: s1 (z), s2 (ψ), s3 (x–θ), s4 (y–φ).
    pub s1: SignalSpectrum,
    pub s2: SignalSpectrum,
    pub s3: SignalSpectrum,
    pub s4: SignalSpectrum,
}

/// One tilt channel's measured cycle: the commanded input's dominant line
/// (u3 for x–θ, u2 for y–φ) and the sliding variable read at that line
/// (s3, s4), beside [`Predicted`]'s figures.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MeasuredCycle {
    /// Frequency of the input's line, Hz.
    pub freq: f64,
    /// First-harmonic amplitudes of the input and of the sliding variable.
    pub amplitude_u: f64,
    pub amplitude_s: Option<f64>,
}

/// Both tilt channels' measured cycles.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MeasuredCycles {
    pub x_theta: Option<MeasuredCycle>,
    pub y_phi: Option<MeasuredCycle>,
}

/// The measured chattering of one run (`metrics.chattering_spectrum` in
/// `sosmc run --json`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ChatteringSpectrum {
    /// Rate of the analysed samples, Hz.
    pub sample_rate: f64,
    /// Total variation per second of u1 … u4.
    pub index: ChatterIndex,
    /// Segment length M (samples), bin spacing Δf (Hz) and segments averaged
    /// (0 and no spectra when the record is too short).
    pub segment: usize,
    pub df: f64,
    pub segments: usize,
    /// The band edge of `power_above_bandwidth`, Hz, and where it came from
    /// (`motor`: 1/(2πτ); `default`; `given`).
    pub bandwidth: f64,
    pub bandwidth_from: String,
    /// The floor of the dominant lines, Hz.
    pub floor: f64,
    pub spectra: Option<Spectra>,
    /// The cycle each tilt channel shows (from the spectra).
    #[serde(default)]
    pub measured: Option<MeasuredCycles>,
    /// The describing function's limit cycles at hover on the last waypoint
    /// (the initial pose without one); None for a controller without a
    /// switching term, or a loop that cannot be linearised there.
    #[serde(default)]
    pub predicted: Option<Predicted>,
}

/// The hover pose the prediction linearises at: the last waypoint's, else
/// the initial state's.
pub fn hover_pose(sc: &Scenario) -> [f64; 4] {
    use crate::state::idx;
    match sc.reference.waypoints.last() {
        Some(w) => w.pose(),
        None => {
            let x = &sc.initial;
            [x[idx::X], x[idx::Y], x[idx::Z], x[idx::PSI]]
        }
    }
}

/// The samples whose control was held over a recording interval: all but a
/// completed run's final state.
pub fn controls(r: &SimResult) -> &[Sample] {
    match r.outcome {
        Outcome::Completed if !r.samples.is_empty() => &r.samples[..r.samples.len() - 1],
        _ => &r.samples,
    }
}

/// The default segment for a record of `len` samples at `fs` (module doc).
pub fn default_segment(fs: f64, len: usize) -> usize {
    let target = libm::round(libm::log2((SEGMENT_SECONDS * fs).max(1.0)));
    let mut m = 1usize << (target.clamp(0.0, 40.0) as u32);
    while m > len && m > MIN_SEGMENT {
        m /= 2;
    }
    m
}

/// One PSD per signal of [`Spectra`], in its field order, with the segment
/// (None: too short a record).
pub fn psds(controls: &[Sample], fs: f64, segment: usize) -> Option<[Psd; 8]> {
    let series = |f: &dyn Fn(&Sample) -> f64| controls.iter().map(f).collect::<Vec<f64>>();
    let one = |f: &dyn Fn(&Sample) -> f64| welch(&series(f), fs, segment);
    Some([
        one(&|s| s.u[1])?,
        one(&|s| s.u[2])?,
        one(&|s| s.u_applied[1])?,
        one(&|s| s.u_applied[2])?,
        one(&|s| s.s[0])?,
        one(&|s| s.s[1])?,
        one(&|s| s.s[2])?,
        one(&|s| s.s[3])?,
    ])
}

/// The measured chattering of the run `r` of the scenario `sc` (module doc).
pub fn analyse(sc: &Scenario, r: &SimResult, opts: &SpectrumOptions) -> ChatteringSpectrum {
    let h = sc.dt * f64::from(sc.record_every.max(1));
    let fs = 1.0 / h;
    let ctl = controls(r);
    let (bandwidth, from) = match (opts.bandwidth_hz, sc.mixer.motor) {
        (Some(b), _) => (b, "given"),
        (None, Some(m)) => (
            1.0 / (2.0 * core::f64::consts::PI * m.tau.slowest()),
            "motor",
        ),
        (None, None) => (DEFAULT_BANDWIDTH_HZ, "default"),
    };
    let floor = opts.floor_hz.unwrap_or(DEFAULT_FLOOR_HZ);
    let segment = opts
        .segment
        .unwrap_or_else(|| default_segment(fs, ctl.len()));
    let p = (segment >= MIN_SEGMENT)
        .then(|| psds(ctl, fs, segment))
        .flatten();
    let spectra = p.as_ref().map(|p| {
        let one = |i: usize| SignalSpectrum::of(&p[i], floor, bandwidth);
        Spectra {
            u2: one(0),
            u3: one(1),
            u2_applied: one(2),
            u3_applied: one(3),
            s1: one(4),
            s2: one(5),
            s3: one(6),
            s4: one(7),
        }
    });
    let measured = p.as_ref().map(|p| {
        let cycle = |u: usize, s: usize| {
            let l = dominant(&p[u], floor)?;
            Some(MeasuredCycle {
                freq: l.freq,
                amplitude_u: l.amplitude,
                amplitude_s: peak::line_at(&p[s], l.freq).map(|m| m.amplitude),
            })
        };
        MeasuredCycles {
            x_theta: cycle(1, 6),
            y_phi: cycle(0, 7),
        }
    });
    let (df, segments) = p.as_ref().map_or((0.0, 0), |p| (p[0].df, p[0].segments));
    ChatteringSpectrum {
        sample_rate: fs,
        index: chatter_index(ctl, h),
        segment: if p.is_some() { segment } else { 0 },
        df,
        segments,
        bandwidth,
        bandwidth_from: from.into(),
        floor,
        spectra,
        measured,
        predicted: predict(sc, hover_pose(sc)).ok().flatten(),
    }
}
