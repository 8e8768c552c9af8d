//! Oscillation metrics, accumulated online beside the others in
//! [`crate::metrics::Accumulator`]: the paper claims its poles give "less
//! oscillation", and peak tilt or chattering are not oscillation.
//!
//! With e = reference − state per axis (x, y, z, ψ), the run is cut into
//! **segments** at every setpoint switch where at least one axis's target
//! changes (a switch that changes nothing continues the segment). In each
//! segment an axis is either *stepped* (its own target changed at the
//! segment's start) or *off-axis* (its target stayed, another's changed: the
//! paper's t = 10 s, where x steps and y is not commanded).
//!
//! - **Off-axis excursion** of an axis: max over its off-axis segments of
//!   max |e| within the segment, i.e. how far the axis that was not commanded
//!   strays from its reference when another one moves (the residual error it
//!   carried into the segment included). Absent when the axis has no
//!   off-axis segment.
//! - **Zero crossings**: the error's sign changes, counted with hysteresis so
//!   that a wiggle at the noise level of the error is not a crossing: a
//!   *lobe* starts when |e| first exceeds the band h with a sign other than
//!   the current lobe's, and every lobe after the first in a segment is one
//!   crossing. The band is 2 % of the move that excites the axis (the 2 %
//!   settling band): h = 0.02·|Δ| with Δ the axis's own step in a stepped
//!   segment, and in an off-axis segment the largest step of the axes that
//!   moved (of the same kind, positions in m or ψ in rad, if any moved; of
//!   any axis otherwise). Summed over all segments. Absent for an axis that
//!   never had a segment (a path reference has no switches).
//! - **Decay ratio**: the largest ratio P_{j+1}/P_j of successive lobe peaks
//!   P_j = max |e| over lobe j, over all segments; 0 when no segment has a
//!   second lobe. For a second-order response e = e^{−ζωt}(…) it is
//!   e^{−ζπ/√(1−ζ²)} (the classical decay of successive half-periods), so 0
//!   is no reversal and 1 is an undamped oscillation. The first lobe of a
//!   stepped segment is the step itself, so its first ratio is the overshoot
//!   over the step's size.
//!
//! The lobe's peak and the crossing are only known when the error leaves
//! the band with the other sign, so each axis keeps the current and the
//! previous lobe's peak; a segment's last lobe is closed at the next switch
//! or the run's end.

use serde::{Deserialize, Serialize};

/// Fraction of the exciting move that the error must exceed to start a lobe
/// (the same 2 % as the settling band).
pub const BAND: f64 = 0.02;

/// One axis in one segment.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SegmentOscillation {
    /// Axis name (`x`, `y`, `z`, `psi`).
    pub axis: String,
    /// Segment start, s.
    pub t: f64,
    /// True when the axis's own target changed at `t`.
    pub stepped: bool,
    /// max |e| over the segment.
    pub peak: f64,
    /// Lobes after the first (hysteresis band `band`).
    pub crossings: u64,
    /// Largest ratio of successive lobe peaks in the segment (0 with one lobe).
    pub decay_ratio: f64,
    /// The hysteresis band used, in the axis's unit.
    pub band: f64,
}

/// The run's oscillation metrics, per axis in the order of [`crate::axes::AXES`].
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Oscillation {
    /// Max |e| over the off-axis segments; None without one.
    pub off_axis_excursion: [Option<f64>; 4],
    /// Zero crossings over all segments; None for an axis never tracked.
    pub crossings: [Option<u64>; 4],
    /// Largest successive-lobe ratio over all segments; None for an axis never tracked.
    pub decay_ratio: [Option<f64>; 4],
    /// Every segment of every axis, in time order.
    pub segments: Vec<SegmentOscillation>,
}

/// The per-axis state that [`Tracker::sample`] touches at every step, one
/// array per quantity (x, y, z, ψ) so that the four axes update side by side
/// without a branch; the rest of an axis's state is in [`AxisTrack`].
#[derive(Clone, Copy, Debug)]
pub(crate) struct Hot {
    /// max |e| over the open segment.
    pub peak: [f64; 4],
    /// Sign of the current lobe: 0 before the first (and on a closed axis).
    pub sign: [f64; 4],
    /// max |e| over the current lobe.
    pub lobe_peak: [f64; 4],
    /// The hysteresis band; +∞ on an axis with no open segment, so that it
    /// never starts a lobe and its lobe never grows.
    pub band: [f64; 4],
}

impl Default for Hot {
    fn default() -> Self {
        Self {
            peak: [0.0; 4],
            sign: [0.0; 4],
            lobe_peak: [0.0; 4],
            band: [f64::INFINITY; 4],
        }
    }
}

/// The rest of one axis's state: changed only when a lobe or a segment starts.
#[derive(Clone, Copy, Debug, Default)]
struct AxisTrack {
    /// A segment is open on this axis.
    open: bool,
    stepped: bool,
    k_start: u64,
    prev_lobe_peak: f64,
    crossings: u64,
    ratio: f64,
}

/// Online state of [`Oscillation`].
#[derive(Clone, Debug, Default)]
pub struct Tracker {
    hot: Hot,
    axes: [AxisTrack; 4],
    done: Vec<SegmentOscillation>,
}

/// The per-step state under the name [`crate::metrics::Hot`] uses.
pub(crate) type HotState = Hot;

/// Positions (m) are axes 0–2, ψ (rad) axis 3.
fn same_kind(a: usize, b: usize) -> bool {
    (a == 3) == (b == 3)
}

impl Tracker {
    pub fn new() -> Self {
        Self::default()
    }

    /// The state [`Tracker::sample`] changes (see [`crate::metrics::Hot`]).
    pub(crate) fn hot(&self) -> Hot {
        self.hot
    }

    /// Puts back what [`Tracker::hot`] took.
    pub(crate) fn set_hot(&mut self, h: &Hot) {
        self.hot = *h;
    }

    /// The lobe of axis `a` ends: its peak over the previous lobe's is a decay ratio.
    fn close_lobe(&mut self, a: usize) {
        let s = &mut self.axes[a];
        if self.hot.sign[a] != 0.0 && s.prev_lobe_peak > 0.0 {
            s.ratio = s.ratio.max(self.hot.lobe_peak[a] / s.prev_lobe_peak);
        }
    }

    fn close(&mut self, dt: f64) {
        for a in 0..4 {
            if !self.axes[a].open {
                continue;
            }
            self.close_lobe(a);
            let s = &mut self.axes[a];
            self.done.push(SegmentOscillation {
                axis: crate::axes::AXES[a].to_string(),
                t: s.k_start as f64 * dt,
                stepped: s.stepped,
                peak: self.hot.peak[a],
                crossings: s.crossings,
                decay_ratio: s.ratio,
                band: self.hot.band[a],
            });
            s.open = false;
        }
        self.hot = Hot::default();
    }

    /// A setpoint switch at step `k` from the targets `from` to `to`. A
    /// switch that moves no target changes nothing.
    pub fn switch(&mut self, k: u64, dt: f64, from: &[f64; 4], to: &[f64; 4]) {
        let step: [f64; 4] = core::array::from_fn(|a| {
            let d = to[a] - from[a];
            if d.abs() > 1e-9 { d.abs() } else { 0.0 }
        });
        if step.iter().all(|&d| d == 0.0) {
            return;
        }
        self.close(dt);
        for a in 0..4 {
            let stepped = step[a] > 0.0;
            let exciting = if stepped {
                step[a]
            } else {
                let kin = (0..4)
                    .filter(|&b| same_kind(a, b))
                    .map(|b| step[b])
                    .fold(0.0, f64::max);
                if kin > 0.0 {
                    kin
                } else {
                    step.iter().copied().fold(0.0, f64::max)
                }
            };
            self.axes[a] = AxisTrack {
                open: true,
                stepped,
                k_start: k,
                ..AxisTrack::default()
            };
            self.hot.band[a] = BAND * exciting;
        }
    }

    /// The errors e = reference − state at one step.
    ///
    /// Every step: the segment's and the current lobe's peaks, with no branch
    /// (a comparison and a select per axis; a NaN error changes neither, as
    /// `f64::max` would not). Only when some axis leaves its band with a new
    /// sign, a rare event, does `Tracker::new_lobes` run. Measured on the
    /// paper run: the per-axis branchy form cost 8 % of the whole simulation.
    #[inline(always)]
    pub fn sample(&mut self, e: &[f64; 4]) {
        let h = &mut self.hot;
        let mut fresh = false;
        for a in 0..4 {
            let v = e[a];
            let m = v.abs();
            let p = h.peak[a];
            h.peak[a] = if m > p { m } else { p };
            let vs = v * h.sign[a];
            let l = h.lobe_peak[a];
            h.lobe_peak[a] = if vs > 0.0 && m > l { m } else { l };
            fresh |= (m > h.band[a]) & (vs <= 0.0);
        }
        if fresh {
            self.new_lobes(e);
        }
    }

    /// Out of the band with a sign other than the lobe's: a new lobe on that
    /// axis, and a crossing unless it is the segment's first.
    #[cold]
    #[inline(never)]
    pub(crate) fn new_lobes(&mut self, e: &[f64; 4]) {
        for a in 0..4 {
            let v = e[a];
            let m = v.abs();
            if !(m > self.hot.band[a] && v * self.hot.sign[a] <= 0.0) {
                continue;
            }
            if self.hot.sign[a] != 0.0 {
                self.close_lobe(a);
                let s = &mut self.axes[a];
                s.crossings += 1;
                s.prev_lobe_peak = self.hot.lobe_peak[a];
            }
            self.hot.sign[a] = if v > 0.0 { 1.0 } else { -1.0 };
            self.hot.lobe_peak[a] = m;
        }
    }

    /// Closes the open segments (the run ended) and reduces them.
    pub fn finish(mut self, dt: f64) -> Oscillation {
        self.close(dt);
        let mut o = Oscillation::default();
        for seg in &self.done {
            let Some(a) = crate::axes::AXES.iter().position(|n| *n == seg.axis) else {
                continue;
            };
            if !seg.stepped {
                o.off_axis_excursion[a] =
                    Some(o.off_axis_excursion[a].unwrap_or(0.0).max(seg.peak));
            }
            o.crossings[a] = Some(o.crossings[a].unwrap_or(0) + seg.crossings);
            o.decay_ratio[a] = Some(o.decay_ratio[a].unwrap_or(0.0).max(seg.decay_ratio));
        }
        o.segments = self.done;
        o
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// e = e^{−t}(cos 3t + sin 3t/3) after a unit step: its extrema are at
    /// t = jπ/3 with |e| = e^{−jπ/3} = 1, 0.351, 0.123, 0.0432, 0.0152, …;
    /// four of them exceed the 0.02 band, so 3 crossings, each ratio e^{−π/3}.
    #[test]
    fn a_damped_response_has_its_known_crossings_and_decay() {
        let dt = 1e-3;
        let mut tr = Tracker::new();
        tr.switch(0, dt, &[0.0; 4], &[1.0, 0.0, 0.0, 0.0]);
        for k in 0..=10_000u64 {
            let t = k as f64 * dt;
            let e = libm::exp(-t) * (libm::cos(3.0 * t) + libm::sin(3.0 * t) / 3.0);
            tr.sample(&[e, 0.0, 0.0, 0.0]);
        }
        let o = tr.finish(dt);
        assert_eq!(o.crossings[0], Some(3));
        let r = libm::exp(-core::f64::consts::PI / 3.0);
        let got = o.decay_ratio[0].expect("tracked");
        assert!((got - r).abs() < 1e-4, "{got} vs {r}");
        // y, z, ψ were not commanded: off-axis, with no error at all.
        assert_eq!(o.off_axis_excursion[1], Some(0.0));
        assert_eq!(o.off_axis_excursion[0], None, "x stepped: not off-axis");
        assert_eq!(o.crossings[1], Some(0));
        assert_eq!(o.segments.len(), 4);
    }

    /// The excursion is the peak of |e| over the off-axis segments only, and
    /// a wiggle inside the band is not a crossing.
    #[test]
    fn off_axis_peak_and_hysteresis() {
        let dt = 0.01;
        let mut tr = Tracker::new();
        // At 0 both x and y step by 1; at 5 s x steps by 0.5 and y is left alone.
        tr.switch(0, dt, &[0.0; 4], &[1.0, 1.0, 0.0, 0.0]);
        for k in 0..500u64 {
            // y's error shrinks 1 → 0 with a large value kept out of the off-axis peak.
            let e = 1.0 - k as f64 / 500.0;
            tr.sample(&[e, e, 0.0, 0.0]);
        }
        tr.switch(500, dt, &[1.0, 1.0, 0.0, 0.0], &[1.5, 1.0, 0.0, 0.0]);
        for k in 500..1000u64 {
            let t = (k - 500) as f64 * dt;
            // y: a bump of 0.04 m, and a ±0.005 m wiggle (inside the 0.01 m band).
            let ey =
                0.04 * libm::sin(core::f64::consts::PI * t / 5.0) + 0.005 * libm::sin(40.0 * t);
            tr.sample(&[0.5 * (1.0 - t / 5.0), ey, 0.0, 0.0]);
        }
        let o = tr.finish(dt);
        let ex = o.off_axis_excursion[1].expect("y off-axis");
        assert!((ex - 0.045).abs() < 2e-3, "{ex}");
        // The negative half-waves of the wiggle near t = 0 and 5 s stay within the band.
        assert_eq!(o.crossings[1], Some(0));
        let seg = o
            .segments
            .iter()
            .find(|s| s.axis == "y" && !s.stepped)
            .expect("segment");
        assert!((seg.band - 0.01).abs() < 1e-12, "2 % of x's 0.5 m step");
        assert!((seg.t - 5.0).abs() < 1e-12);
    }

    #[test]
    fn a_switch_that_moves_nothing_continues_the_segment() {
        let mut tr = Tracker::new();
        tr.switch(0, 1.0, &[0.0; 4], &[1.0, 0.0, 0.0, 0.0]);
        tr.sample(&[1.0, 0.0, 0.0, 0.0]);
        tr.switch(1, 1.0, &[1.0, 0.0, 0.0, 0.0], &[1.0, 0.0, 0.0, 0.0]);
        tr.sample(&[-0.5, 0.0, 0.0, 0.0]);
        let o = tr.finish(1.0);
        assert_eq!(o.crossings[0], Some(1));
        assert_eq!(o.decay_ratio[0], Some(0.5));
        assert_eq!(o.segments.len(), 4);
    }

    /// The paper's run: at t = 10 s x steps 0.6 → 0.3 m and y is not
    /// commanded; at 30 s x steps back. y's off-axis excursion must be the
    /// largest |y_ref − y| over those two segments, taken here from the
    /// stored trajectory (every step) rather than the accumulator.
    #[test]
    fn the_papers_t10_step_moves_y_by_its_off_axis_excursion() {
        let mut sc = crate::Scenario::default();
        sc.record_every = 1;
        let r = crate::run(&sc).expect("valid");
        let o = &r.metrics.oscillation;
        let in_off_axis = |k: usize| (10_000..20_000).contains(&k) || (30_000..40_000).contains(&k);
        let want = r
            .samples
            .iter()
            .enumerate()
            .filter(|(k, _)| in_off_axis(*k))
            .map(|(_, s)| (s.r[1] - s.x[crate::state::idx::Y]).abs())
            .fold(0.0, f64::max);
        assert_eq!(o.off_axis_excursion[1], Some(want));
        // About 3 cm, far above the 1.1 mm y carried into t = 10 s.
        assert!(want > 0.029 && want < 0.032, "{want}");
        let t10 = o
            .segments
            .iter()
            .find(|s| s.axis == "y" && s.t == 10.0)
            .expect("the t = 10 s segment");
        assert!(!t10.stepped);
        assert_eq!(o.off_axis_excursion[1], Some(t10.peak.max(want)));
        // The reference design approaches every setpoint from one side.
        assert_eq!(o.crossings[0], Some(0));
        assert_eq!(o.crossings[1], Some(0));
        // eq. 19 as printed (slow pole −0.5, realised near −0.25) strays further.
        let eq19 = crate::run(&crate::Scenario::default().with_preset(crate::Preset::Eq19))
            .expect("valid")
            .metrics
            .oscillation;
        assert!(eq19.off_axis_excursion[1] > Some(want + 0.005));
    }

    #[test]
    fn no_switch_nothing_tracked() {
        let mut tr = Tracker::new();
        tr.sample(&[1.0, -1.0, 1.0, -1.0]);
        let o = tr.finish(1e-3);
        assert_eq!(o, Oscillation::default());
    }
}
