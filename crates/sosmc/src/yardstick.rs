//! The control engineer's yardsticks, accumulated online beside the other
//! metrics ([`crate::metrics::Accumulator`] calls [`Tracker::sample`] once per
//! step): per axis and per reference segment, then summed over the segments,
//!
//! ```text
//! IAE  = Σ_seg ∫ |e| dt
//! ISE  = Σ_seg ∫ e² dt
//! ITAE = Σ_seg ∫ (t − t_switch)·|e| dt
//! ```
//!
//! with e = reference − state, the reference the controller is given, and
//! t_switch the start of the segment (a segment starts at every setpoint
//! switch that moves some target, as in [`crate::oscillation`]; a path
//! reference is one segment from t = 0). The integrals use the control's own
//! rule: sample k stands for [t_k, t_{k+1}) (e held at e_k, as the effort's
//! Σu²·dt), so the last state, which has no interval after it, adds nothing.
//!
//! A finite settling measure beside the 2 % one: for each step of an axis,
//! the time after the switch at which |e| enters and stays within 5 % of the
//! step, **capped** at the segment's length and flagged when capped (a
//! search over designs then meets a finite, growing number instead of an
//! infinite plateau).
//!
//! The per-step work is a few multiply-adds per axis and no allocation;
//! records are pushed only at switches.

use crate::axes::{AXES, Axes, AxesOpt};
use serde::{Deserialize, Serialize};

/// `last_out` while |e| has not left the band.
const NEVER: u64 = u64::MAX;

/// The settling band, as a fraction of the step.
pub const BAND: f64 = 0.05;

/// One flag per axis.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct AxesFlag {
    pub x: bool,
    pub y: bool,
    pub z: bool,
    pub psi: bool,
}

/// One axis in one segment.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SegmentYardstick {
    /// Axis name (`x`, `y`, `z`, `psi`).
    pub axis: String,
    /// Segment start t_switch, s.
    pub t: f64,
    /// Segment length, s.
    pub length: f64,
    /// Signed step of this axis's target at `t` (0 when it did not move).
    pub step: f64,
    pub iae: f64,
    pub ise: f64,
    pub itae: f64,
    /// Time to enter and stay within 5 % of the step, s (capped at `length`);
    /// None when the axis did not step.
    pub settling_5pct: Option<f64>,
    /// True when the error was still outside the band at the segment's end.
    pub capped: bool,
}

/// The run's yardsticks.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Yardsticks {
    pub iae: Axes,
    pub ise: Axes,
    pub itae: Axes,
    /// Worst 5 % settling over the axis's steps (each capped at its segment); None without a step.
    pub settling_5pct: AxesOpt,
    /// True when some step of the axis was capped.
    pub settling_5pct_capped: AxesFlag,
    pub segments: Vec<SegmentYardstick>,
}

/// Accumulates [`Yardsticks`].
#[derive(Clone, Debug)]
pub struct Tracker {
    k_start: u64,
    /// Σ|e|, Σe², Σ n·|e| (n = k − k_start) in this segment; × dt, dt, dt² at the close.
    abs: [f64; 4],
    sq: [f64; 4],
    tabs: [f64; 4],
    /// The 5 % band of the axis's step in this segment (+∞ when it did not step).
    band: [f64; 4],
    step: [f64; 4],
    /// Last step at which |e| was outside the band, or [`NEVER`]: a plain
    /// integer rather than an `Option`, so the per-step update is a select
    /// over four lanes and compiles without branches.
    last_out: [u64; 4],
    segments: Vec<SegmentYardstick>,
}

/// The state [`Tracker::sample`] changes (see [`crate::metrics::Hot`]).
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct HotState {
    pub k_start: u64,
    pub abs: [f64; 4],
    pub sq: [f64; 4],
    pub tabs: [f64; 4],
    pub band: [f64; 4],
    pub last_out: [Option<u64>; 4],
}

impl Default for Tracker {
    fn default() -> Self {
        Self::new()
    }
}

impl Tracker {
    pub fn new() -> Self {
        Self {
            k_start: 0,
            abs: [0.0; 4],
            sq: [0.0; 4],
            tabs: [0.0; 4],
            band: [f64::INFINITY; 4],
            step: [0.0; 4],
            last_out: [NEVER; 4],
            segments: Vec::new(),
        }
    }

    /// The per-step state (see [`crate::metrics::Hot`]).
    pub(crate) fn hot(&self) -> HotState {
        HotState {
            k_start: self.k_start,
            abs: self.abs,
            sq: self.sq,
            tabs: self.tabs,
            band: self.band,
            last_out: self.last_out.map(|k| (k != NEVER).then_some(k)),
        }
    }

    /// Puts back what [`Tracker::hot`] took.
    pub(crate) fn set_hot(&mut self, h: &HotState) {
        self.k_start = h.k_start;
        self.abs = h.abs;
        self.sq = h.sq;
        self.tabs = h.tabs;
        self.band = h.band;
        self.last_out = h.last_out.map(|k| k.unwrap_or(NEVER));
    }

    fn close(&mut self, k_end: u64, dt: f64) {
        if k_end <= self.k_start && self.abs == [0.0; 4] {
            return;
        }
        let length = (k_end - self.k_start.min(k_end)) as f64 * dt;
        for a in 0..4 {
            let stepped = self.band[a].is_finite();
            let last = (self.last_out[a] != NEVER).then_some(self.last_out[a]);
            let (settling, capped) = match (stepped, last) {
                (false, _) => (None, false),
                (true, None) => (Some(0.0), false),
                (true, Some(k)) if k + 1 >= k_end => (Some(length), true),
                (true, Some(k)) => (Some((k + 1 - self.k_start) as f64 * dt), false),
            };
            self.segments.push(SegmentYardstick {
                axis: AXES[a].to_string(),
                t: self.k_start as f64 * dt,
                length,
                step: self.step[a],
                iae: self.abs[a] * dt,
                ise: self.sq[a] * dt,
                itae: self.tabs[a] * dt * dt,
                settling_5pct: settling,
                capped,
            });
        }
    }

    /// A new segment starts at step k: the previous one is closed.
    pub fn switch(&mut self, k: u64, dt: f64, prev: &[f64; 4], target: &[f64; 4]) {
        self.close(k, dt);
        self.k_start = k;
        for a in 0..4 {
            let size = target[a] - prev[a];
            let stepped = size.abs() > 1e-9;
            self.step[a] = if stepped { size } else { 0.0 };
            self.band[a] = if stepped {
                BAND * size.abs()
            } else {
                f64::INFINITY
            };
            self.abs[a] = 0.0;
            self.sq[a] = 0.0;
            self.tabs[a] = 0.0;
            self.last_out[a] = NEVER;
        }
    }

    /// The error at step k; `interval` is false for the run's last state,
    /// which counts for the settling band but has no interval to integrate.
    #[inline(always)]
    pub fn sample(&mut self, k: u64, e: &[f64; 4], interval: bool) {
        let n = (k - self.k_start.min(k)) as f64;
        let m = e.map(f64::abs);
        if interval {
            for a in 0..4 {
                self.abs[a] += m[a];
                self.sq[a] += e[a] * e[a];
                self.tabs[a] += n * m[a];
            }
        }
        for a in 0..4 {
            self.last_out[a] = if m[a] > self.band[a] {
                k
            } else {
                self.last_out[a]
            };
        }
    }

    /// The yardsticks; `k_end` is one past the last recorded step.
    pub fn finish(mut self, k_end: u64, dt: f64) -> Yardsticks {
        self.close(k_end, dt);
        let mut y = Yardsticks::default();
        let mut iae = [0.0; 4];
        let mut ise = [0.0; 4];
        let mut itae = [0.0; 4];
        let mut settle: [Option<f64>; 4] = [None; 4];
        let mut capped = [false; 4];
        for s in &self.segments {
            let a = AXES.iter().position(|n| *n == s.axis).unwrap_or(0);
            iae[a] += s.iae;
            ise[a] += s.ise;
            itae[a] += s.itae;
            if let Some(t) = s.settling_5pct {
                settle[a] = Some(settle[a].map_or(t, |p: f64| p.max(t)));
            }
            capped[a] |= s.capped;
        }
        y.iae = Axes::from_array(iae);
        y.ise = Axes::from_array(ise);
        y.itae = Axes::from_array(itae);
        y.settling_5pct = AxesOpt {
            x: settle[0],
            y: settle[1],
            z: settle[2],
            psi: settle[3],
        };
        y.settling_5pct_capped = AxesFlag {
            x: capped[0],
            y: capped[1],
            z: capped[2],
            psi: capped[3],
        };
        y.segments = self.segments;
        y
    }
}

#[cfg(test)]
mod tests {
    use crate::control::linear_step::{Loop, step_integrals};
    use crate::control::placement::Cubic;
    use crate::metrics::Accumulator;
    use crate::reference::{ReferenceConfig, Track, Waypoint};
    use crate::state::idx;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// The held step of the linear loop (λ+ω)³ with ω = 2, size Δ = 0.6:
    /// e(t) = Δ·e^{−ωt}(1 + ωt + (ωt)²/2), so ITAE = 6Δ/ω², IAE = 3Δ/ω and
    /// ISE = 2.0625Δ²/ω; the accumulator's left sums at dt = 1e-4 must give
    /// them (and the quadrature of `linear_step` too), and the 5 % settling is
    /// where e^{−ωt}(1 + ωt + (ωt)²/2) = 0.05.
    #[test]
    fn itae_of_a_linear_step_matches_its_closed_form_and_quadrature() {
        let (dt, w, size) = (1e-4, 2.0, 0.6);
        let n = 100_000u64;
        let cfg = ReferenceConfig {
            waypoints: vec![
                Waypoint {
                    t: 0.0,
                    x: size,
                    y: 0.0,
                    z: 0.0,
                    psi: 0.0,
                },
                // A switch that moves nothing on x: the segment restarts t_switch.
                Waypoint {
                    t: 9.0,
                    x: size,
                    y: 0.0,
                    z: 1.0,
                    psi: 0.0,
                },
            ],
            ..Default::default()
        };
        let track = Track::new(&cfg, dt, [0.0; 4], n as f64 * dt);
        let mut acc = Accumulator::new(&track, dt, [0.0; 4], n, false);
        let e_of = |t: f64| {
            let s = w * t;
            size * libm::exp(-s) * (1.0 + s + 0.5 * s * s)
        };
        let mut seg = None;
        for k in 0..=n {
            let t = k as f64 * dt;
            let mut x = [0.0; 12];
            x[idx::X] = size - e_of(t);
            seg = track.segment_at(k, seg.unwrap_or(0));
            let r = track.sample(k, seg);
            // z is held exactly on its target so that only x carries an error.
            x[idx::Z] = r.pos[2];
            let u = [0.0; 4];
            acc.record(
                k,
                &x,
                &r.pos,
                seg,
                &track.target(seg),
                (k < n).then_some((&u, &u, true)),
            );
        }
        let m = acc.finish(n + 1);
        let c = Cubic {
            p2: 3.0 * w,
            p1: 3.0 * w * w,
            p0: w * w * w,
        };
        let q = step_integrals(&c, Loop::Held).expect("Hurwitz");
        // Second segment: t_switch = 9 s, where e ≈ Δ·e^{−18}·181 ≈ 3e-6·Δ: what
        // the restart takes off the step's own ITAE is below 1e-4 of it.
        let itae = 6.0 * size / (w * w);
        assert!(
            (m.itae.x - itae).abs() < 1e-3 * itae,
            "ITAE {} vs {itae}",
            m.itae.x
        );
        assert!((q.itae * size - itae).abs() < 1e-9, "quadrature {}", q.itae);
        let iae = 3.0 * size / w;
        assert!(
            (m.iae.x - iae).abs() < 1e-3 * iae,
            "IAE {} vs {iae}",
            m.iae.x
        );
        let ise = 2.0625 * size * size / w;
        assert!(
            (m.ise.x - ise).abs() < 1e-3 * ise,
            "ISE {} vs {ise}",
            m.ise.x
        );
        assert_eq!(m.iae.y, 0.0);
        // The 5 % settling: e^{−s}(1 + s + s²/2) = 0.05 at s ≈ 6.2958, t = s/ω.
        let ts = m.settling_5pct.x.expect("x stepped");
        assert!((ts - 6.29579 / w).abs() < 2e-3, "settling {ts}");
        assert!(!m.settling_5pct_capped.x);
        let segs: Vec<_> = m
            .yardstick_segments
            .iter()
            .filter(|s| s.axis == "x")
            .collect();
        assert_eq!(segs.len(), 2);
        assert!((segs[1].t - 9.0).abs() < 1e-9 && segs[1].step == 0.0);
        assert!(segs[1].settling_5pct.is_none());
    }

    /// A step that never enters the band is capped at its segment and flagged.
    #[test]
    fn a_step_that_never_settles_is_capped_and_flagged() {
        let dt = 1e-3;
        let n = 2_000u64;
        let cfg = ReferenceConfig {
            waypoints: vec![Waypoint {
                t: 0.0,
                x: 1.0,
                y: 0.0,
                z: 0.0,
                psi: 0.0,
            }],
            ..Default::default()
        };
        let track = Track::new(&cfg, dt, [0.0; 4], n as f64 * dt);
        let mut acc = Accumulator::new(&track, dt, [0.0; 4], n, false);
        for k in 0..=n {
            let x = [0.0; 12];
            let seg = track.segment_at(k, 0);
            let r = track.sample(k, seg);
            let u = [0.0; 4];
            acc.record(
                k,
                &x,
                &r.pos,
                seg,
                &track.target(seg),
                (k < n).then_some((&u, &u, true)),
            );
        }
        let m = acc.finish(n + 1);
        assert!(m.settling_5pct_capped.x);
        let ts = m.settling_5pct.x.expect("stepped");
        assert!((ts - (n + 1) as f64 * dt).abs() < 1e-9, "{ts}");
        // e ≡ 1 over n intervals of dt: IAE = n·dt, ITAE = Σ k·dt² = n(n−1)/2·dt².
        assert!((m.iae.x - n as f64 * dt).abs() < 1e-9);
        let itae = (n * (n - 1)) as f64 / 2.0 * dt * dt;
        assert!((m.itae.x - itae).abs() < 1e-9, "{} vs {itae}", m.itae.x);
    }
}
