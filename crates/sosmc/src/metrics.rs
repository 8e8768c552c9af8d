//! Performance metrics of a run, accumulated online at every step so the
//! trajectory can be stored decimated.
//!
//! Per axis (x, y, z, ψ), with e = reference − state:
//! - RMSE over the whole run, √(Σe²/N);
//! - steady-state error: mean |e| over the last 1 s before each setpoint switch
//!   (every waypoint time after the first, and the end of the run);
//! - per step of the setpoint: overshoot (% of the step) and 2 % settling time
//!   (time after the switch when |y − target| last left the 2 % band);
//! - peak |φ|, |θ|; effort ∫u²dt per input; chattering as the total variation
//!   Σ|u_k − u_{k−1}| of u2 and u3; count of steps whose rotor command needs ω² < 0.
//!
//! - oscillation: the off-axis excursion, zero crossings of the error and the
//!   decay ratio of its successive peaks ([`crate::oscillation`]).
//!
//! Effort and chattering are measured twice: on the **commanded** u (what the
//! controller asks for; the paper's figures show it) and on the **applied** u
//! (what the plant receives). The two differ only when `mixer.saturate` clamps
//! the rotors, or a delay or motor model stands between them
//! ([`crate::actuation`]); otherwise they are equal bit for bit.

use crate::reference::Track;
use crate::state::{Inputs, State, idx};
use serde::{Deserialize, Serialize};

/// The tracked axes' names and per-axis numbers, defined in `axes` so that
/// `oscillation` and `yardstick`, which this module builds on, need nothing
/// of it.
pub use crate::axes::{AXES, Axes, AxesOpt};
/// The state index of each axis: e = reference − x[AXIS_STATE[a]].
pub(crate) const AXIS_STATE: [usize; 4] = [idx::X, idx::Y, idx::Z, idx::PSI];

/// Steady-state error in the 1 s before one switch.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SwitchError {
    /// Switch time, s.
    pub t: f64,
    pub error: Axes,
}

/// The response to one setpoint step on one axis.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StepResponse {
    pub axis: String,
    /// Time of the step, s.
    pub t: f64,
    /// Signed size of the step.
    pub size: f64,
    /// Overshoot past the target, % of |size|.
    pub overshoot_pct: f64,
    /// 2 % settling time after the step, s; None if not settled before the next one.
    pub settling_time: Option<f64>,
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Tilt {
    pub phi: f64,
    pub theta: f64,
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Chattering {
    pub u2: f64,
    pub u3: f64,
}

#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    pub rmse: Axes,
    /// Mean over the switches of the per-switch steady-state error.
    pub steady_state_error: Axes,
    pub steady_state_per_switch: Vec<SwitchError>,
    /// Worst overshoot over the steps, % (0 where an axis has no step).
    pub overshoot_pct: Axes,
    /// Worst settling time over the steps, s (None if some step never settled).
    pub settling_time: AxesOpt,
    pub steps: Vec<StepResponse>,
    pub peak_tilt: Tilt,
    /// ∫u_i² dt for the commanded u1…u4.
    pub effort: [f64; 4],
    /// Total variation of the commanded u2, u3.
    pub chattering: Chattering,
    /// ∫u_i² dt for the u the plant received (after the mixer's clamp, if any).
    pub effort_applied: [f64; 4],
    /// Total variation of the applied u2, u3.
    pub chattering_applied: Chattering,
    /// Control steps whose rotor command needs some ω² < 0.
    pub unrealisable_steps: u64,
    /// States the metrics were computed over.
    pub samples: u64,
    /// Off-axis excursion, zero crossings, decay ratio ([`crate::oscillation`]).
    #[serde(default)]
    pub oscillation: crate::oscillation::Oscillation,
    /// Σ over the reference's segments of ∫|e| dt ([`crate::yardstick`]).
    #[serde(default)]
    pub iae: Axes,
    /// Σ over the segments of ∫e² dt.
    #[serde(default)]
    pub ise: Axes,
    /// Σ over the segments of ∫(t − t_switch)|e| dt.
    #[serde(default)]
    pub itae: Axes,
    /// Worst time to enter and stay within 5 % of a step, each capped at its segment's length.
    #[serde(default)]
    pub settling_5pct: AxesOpt,
    /// Axes where some step's 5 % settling was capped.
    #[serde(default)]
    pub settling_5pct_capped: crate::yardstick::AxesFlag,
    /// The yardsticks of every axis in every segment.
    #[serde(default)]
    pub yardstick_segments: Vec<crate::yardstick::SegmentYardstick>,
}

/// The setpoint steps open in the current segment, one lane per axis (x, y,
/// z, ψ) so that the per-step update runs on the four side by side without a
/// branch. An axis without an open step has `band` = +∞ (never outside) and
/// `dir` = 0; only its `open` flag is read when the segment closes.
#[derive(Clone, Copy, Debug)]
struct Steps {
    open: [bool; 4],
    k_start: u64,
    target: [f64; 4],
    size: [f64; 4],
    /// sign(size) and the 2 % band 0.02·|size|, kept to spare the per-step loop.
    dir: [f64; 4],
    band: [f64; 4],
    /// max over the segment of (y − target)·sign(size): the overshoot.
    peak: [f64; 4],
    /// The last step with |y − target| > band; [`NEVER`] while none.
    last_outside: [u64; 4],
}

/// `last_outside` of a step that has not yet left its band.
const NEVER: u64 = u64::MAX;

impl Default for Steps {
    fn default() -> Self {
        Self {
            open: [false; 4],
            k_start: 0,
            target: [0.0; 4],
            size: [0.0; 4],
            dir: [0.0; 4],
            band: [f64::INFINITY; 4],
            peak: [f64::NEG_INFINITY; 4],
            last_outside: [NEVER; 4],
        }
    }
}

#[derive(Clone, Debug)]
struct Window {
    t: f64,
    k0: u64,
    k1: u64,
    sum: [f64; 4],
    n: u64,
}

/// What [`Accumulator::record`] changes at a **quiet** step: one that is not
/// the run's first or last, where the reference's segment was not looked up
/// again (no switch), the steady-state window neither opens nor closes, and
/// no oscillation lobe starts. At such a step, with e = r − x per axis, the
/// update is only sums, maxima and choices (Σe², the lobes' and steps'
/// peaks, IAE, ISE, ITAE, the bands' last exits, Σ|e| of the window, peak
/// tilt, Σu², Σ|Δu|), so a lockstep group can make it for four runs at once
/// ([`crate::lockstep::metrics`]) and hand the values back for the steps that
/// are not quiet.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Hot {
    pub sq: [f64; 4],
    pub n: u64,
    pub osc: crate::oscillation::HotState,
    pub yard: crate::yardstick::HotState,
    pub step_target: [f64; 4],
    pub step_dir: [f64; 4],
    pub step_band: [f64; 4],
    pub step_peak: [f64; 4],
    /// The last step outside the 2 % band; `u64::MAX` while none.
    pub step_last_outside: [u64; 4],
    pub win_sum: [f64; 4],
    pub win_n: u64,
    pub peak_tilt: Tilt,
    pub effort: [f64; 4],
    pub effort_applied: [f64; 4],
    /// The previous commanded u (set after the first step, the only one without).
    pub prev_u: Inputs,
    pub prev_ua: Inputs,
    pub tv: [f64; 2],
    pub tv_applied: [f64; 2],
    pub clamps: bool,
    pub unrealisable: u64,
}

/// Accumulates [`Metrics`] one step at a time.
#[derive(Clone, Debug)]
pub struct Accumulator {
    dt: f64,
    sq: [f64; 4],
    n: u64,
    windows: Vec<Window>,
    win_cursor: usize,
    seg: Option<Option<usize>>,
    steps: Steps,
    done: Vec<StepResponse>,
    prev_target: [f64; 4],
    peak_tilt: Tilt,
    /// Σu² over the steps; × dt at the end gives ∫u²dt.
    effort: [f64; 4],
    effort_applied: [f64; 4],
    prev_u: Option<Inputs>,
    /// The previous applied u (kept only when `clamps`).
    prev_ua: Inputs,
    tv: [f64; 2],
    tv_applied: [f64; 2],
    /// False when the plant always gets the commanded u (no clamp): the applied
    /// sums are then the commanded ones, and the hot loop skips them.
    clamps: bool,
    unrealisable: u64,
    osc: crate::oscillation::Tracker,
    yard: crate::yardstick::Tracker,
}

impl Accumulator {
    /// `start` is the pose before the first waypoint; `n_steps` the run's step
    /// count; `clamps` whether the applied u can differ from the commanded one.
    pub fn new(track: &Track, dt: f64, start: [f64; 4], n_steps: u64, clamps: bool) -> Self {
        let mut ends: Vec<u64> = track.switch_steps().filter(|&k| k > 0).collect();
        ends.push(n_steps);
        ends.dedup();
        let win = (1.0 / dt).round() as u64;
        let windows = ends
            .into_iter()
            .filter(|&k| k <= n_steps)
            .map(|k1| Window {
                t: k1 as f64 * dt,
                k0: k1.saturating_sub(win),
                k1,
                sum: [0.0; 4],
                n: 0,
            })
            .collect();
        Self {
            dt,
            sq: [0.0; 4],
            n: 0,
            windows,
            win_cursor: 0,
            seg: None,
            steps: Steps::default(),
            done: Vec::new(),
            prev_target: start,
            peak_tilt: Tilt::default(),
            effort: [0.0; 4],
            effort_applied: [0.0; 4],
            prev_u: None,
            prev_ua: [0.0; 4],
            tv: [0.0; 2],
            tv_applied: [0.0; 2],
            clamps,
            unrealisable: 0,
            osc: crate::oscillation::Tracker::new(),
            yard: crate::yardstick::Tracker::new(),
        }
    }

    fn close_active(&mut self, k_end: u64) {
        let s = std::mem::take(&mut self.steps);
        for a in (0..4).filter(|&a| s.open[a]) {
            let settled = match s.last_outside[a] {
                NEVER => Some(0.0),
                k if k + 1 >= k_end => None,
                k => Some((k + 1 - s.k_start) as f64 * self.dt),
            };
            self.done.push(StepResponse {
                axis: AXES[a].to_string(),
                t: s.k_start as f64 * self.dt,
                size: s.size[a],
                overshoot_pct: 100.0 * s.peak[a].max(0.0) / s.size[a].abs(),
                settling_time: settled,
            });
        }
    }

    /// Records the state at step k, the reference position, the active
    /// segment's target pose, and (for k < N) the control held over the step:
    /// the commanded u, the u the plant receives, and whether the rotors can make it.
    #[inline(always)]
    pub fn record(
        &mut self,
        k: u64,
        x: &State,
        ref_pos: &[f64; 4],
        seg: Option<usize>,
        target: &[f64; 4],
        control: Option<(&Inputs, &Inputs, bool)>,
    ) {
        if self.seg != Some(seg) {
            self.close_active(k);
            if self.seg.is_some() || seg.is_some() {
                self.osc.switch(k, self.dt, &self.prev_target, target);
                self.yard.switch(k, self.dt, &self.prev_target, target);
                let s = &mut self.steps;
                s.k_start = k;
                for a in 0..4 {
                    let size = target[a] - self.prev_target[a];
                    if size.abs() > 1e-9 {
                        s.open[a] = true;
                        s.target[a] = target[a];
                        s.size[a] = size;
                        s.dir[a] = size.signum();
                        s.band[a] = 0.02 * size.abs();
                    }
                }
            }
            self.prev_target = *target;
            self.seg = Some(seg);
        }
        let mut e = [0.0; 4];
        for a in 0..4 {
            e[a] = ref_pos[a] - x[AXIS_STATE[a]];
            self.sq[a] += e[a] * e[a];
        }
        self.n += 1;
        self.osc.sample(&e);
        self.yard.sample(k, &e, control.is_some());
        let s = &mut self.steps;
        for a in 0..4 {
            let dev = x[AXIS_STATE[a]] - s.target[a];
            s.peak[a] = s.peak[a].max(dev * s.dir[a]);
            s.last_outside[a] = if dev.abs() > s.band[a] {
                k
            } else {
                s.last_outside[a]
            };
        }
        while let Some(w) = self.windows.get_mut(self.win_cursor) {
            if k >= w.k1 {
                self.win_cursor += 1;
                continue;
            }
            if k >= w.k0 {
                for a in 0..4 {
                    w.sum[a] += e[a].abs();
                }
                w.n += 1;
            }
            break;
        }
        self.peak_tilt.phi = self.peak_tilt.phi.max(x[idx::PHI].abs());
        self.peak_tilt.theta = self.peak_tilt.theta.max(x[idx::THETA].abs());
        if let Some((u, ua, realisable)) = control {
            for i in 0..4 {
                self.effort[i] += u[i] * u[i];
            }
            if let Some(p) = &self.prev_u {
                self.tv[0] += (u[1] - p[1]).abs();
                self.tv[1] += (u[2] - p[2]).abs();
            }
            if self.clamps {
                for i in 0..4 {
                    self.effort_applied[i] += ua[i] * ua[i];
                }
                if self.prev_u.is_some() {
                    let pa = &self.prev_ua;
                    self.tv_applied[0] += (ua[1] - pa[1]).abs();
                    self.tv_applied[1] += (ua[2] - pa[2]).abs();
                }
                self.prev_ua = *ua;
            }
            self.prev_u = Some(*u);
            if !realisable {
                self.unrealisable += 1;
            }
        }
    }

    /// The part of the state that [`Accumulator::record`] changes at a step
    /// with no event (see [`Hot`]), for a caller that does those steps itself.
    pub(crate) fn hot(&self) -> Hot {
        let s = &self.steps;
        let w = self.windows.get(self.win_cursor);
        Hot {
            sq: self.sq,
            n: self.n,
            osc: self.osc.hot(),
            yard: self.yard.hot(),
            step_target: s.target,
            step_dir: s.dir,
            step_band: s.band,
            step_peak: s.peak,
            step_last_outside: s.last_outside,
            win_sum: w.map_or([0.0; 4], |w| w.sum),
            win_n: w.map_or(0, |w| w.n),
            peak_tilt: self.peak_tilt,
            effort: self.effort,
            effort_applied: self.effort_applied,
            prev_u: self.prev_u.unwrap_or_default(),
            prev_ua: self.prev_ua,
            tv: self.tv,
            tv_applied: self.tv_applied,
            clamps: self.clamps,
            unrealisable: self.unrealisable,
        }
    }

    /// Puts back what [`Accumulator::hot`] took, after steps done elsewhere.
    pub(crate) fn set_hot(&mut self, h: &Hot) {
        self.sq = h.sq;
        self.n = h.n;
        self.osc.set_hot(&h.osc);
        self.yard.set_hot(&h.yard);
        let s = &mut self.steps;
        s.target = h.step_target;
        s.dir = h.step_dir;
        s.band = h.step_band;
        s.peak = h.step_peak;
        s.last_outside = h.step_last_outside;
        if let Some(w) = self.windows.get_mut(self.win_cursor) {
            w.sum = h.win_sum;
            w.n = h.win_n;
        }
        self.peak_tilt = h.peak_tilt;
        self.effort = h.effort;
        self.effort_applied = h.effort_applied;
        if self.prev_u.is_some() {
            self.prev_u = Some(h.prev_u);
        }
        self.prev_ua = h.prev_ua;
        self.tv = h.tv;
        self.tv_applied = h.tv_applied;
        self.unrealisable = h.unrealisable;
    }

    /// The oscillation tracker's lobe starts for the errors `e`, after a quiet
    /// step's update found some axis out of its band with a new sign.
    pub(crate) fn new_lobes(&mut self, e: &[f64; 4]) {
        self.osc.new_lobes(e);
    }

    /// The first step after `k` whose [`Accumulator::record`] is not a quiet
    /// one (see [`Hot`]) as far as the steady-state windows go, and whether the
    /// quiet steps before it add to the current window: the window at the
    /// cursor adds from its `k0` up to (not including) its `k1`, after which the
    /// cursor moves on.
    pub(crate) fn window_plan(&self, k: u64) -> (u64, bool) {
        match self.windows.get(self.win_cursor) {
            None => (u64::MAX, false),
            Some(w) if k + 1 < w.k0 => (w.k0, false),
            Some(w) if k + 1 < w.k1 => (w.k1, true),
            // The cursor moves at the next step: that step is not quiet.
            Some(_) => (k + 1, false),
        }
    }

    /// The metrics; `k_end` is one past the last recorded step.
    pub fn finish(mut self, k_end: u64) -> Metrics {
        self.close_active(k_end);
        if !self.clamps {
            self.effort_applied = self.effort;
            self.tv_applied = self.tv;
        }
        let n = self.n.max(1) as f64;
        let rmse = Axes::from_array(self.sq.map(|s| libm::sqrt(s / n)));
        let per_switch: Vec<SwitchError> = self
            .windows
            .iter()
            .filter(|w| w.n > 0)
            .map(|w| SwitchError {
                t: w.t,
                error: Axes::from_array(w.sum.map(|s| s / w.n as f64)),
            })
            .collect();
        let mut sse = [0.0; 4];
        for w in &per_switch {
            for (a, v) in w.error.to_array().iter().enumerate() {
                sse[a] += v / per_switch.len() as f64;
            }
        }
        let mut over = [0.0f64; 4];
        let mut settle: [Option<f64>; 4] = [Some(0.0); 4];
        let mut any = [false; 4];
        for s in &self.done {
            let a = AXES.iter().position(|n| *n == s.axis).unwrap_or(0);
            any[a] = true;
            over[a] = over[a].max(s.overshoot_pct);
            settle[a] = match (settle[a], s.settling_time) {
                (Some(p), Some(q)) => Some(p.max(q)),
                _ => None,
            };
        }
        for a in 0..4 {
            if !any[a] {
                settle[a] = None;
            }
        }
        let yard = self.yard.finish(k_end, self.dt);
        Metrics {
            rmse,
            steady_state_error: Axes::from_array(sse),
            steady_state_per_switch: per_switch,
            overshoot_pct: Axes::from_array(over),
            settling_time: AxesOpt {
                x: settle[0],
                y: settle[1],
                z: settle[2],
                psi: settle[3],
            },
            steps: self.done,
            peak_tilt: self.peak_tilt,
            effort: self.effort.map(|e| e * self.dt),
            chattering: Chattering {
                u2: self.tv[0],
                u3: self.tv[1],
            },
            effort_applied: self.effort_applied.map(|e| e * self.dt),
            chattering_applied: Chattering {
                u2: self.tv_applied[0],
                u3: self.tv_applied[1],
            },
            unrealisable_steps: self.unrealisable,
            samples: self.n,
            oscillation: self.osc.finish(self.dt),
            iae: yard.iae,
            ise: yard.ise,
            itae: yard.itae,
            settling_5pct: yard.settling_5pct,
            settling_5pct_capped: yard.settling_5pct_capped,
            yardstick_segments: yard.segments,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::{ReferenceConfig, Waypoint};
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// A synthetic second-order response y = 1 − e^{−t}(cos 3t + sin 3t/3) to a
    /// unit step in x: its overshoot is e^{−π/3} and it settles in about 4 s.
    #[test]
    fn overshoot_settling_and_steady_state_of_a_known_response() {
        let dt = 1e-3;
        let n = 10_000u64;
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
            let t = k as f64 * dt;
            let y = 1.0 - libm::exp(-t) * (libm::cos(3.0 * t) + libm::sin(3.0 * t) / 3.0);
            let mut x = [0.0; 12];
            x[idx::X] = y;
            let seg = track.segment_at(k, 0);
            let r = track.sample(k, seg);
            let u = [1.0, 0.5 * (k % 2) as f64, 0.0, 0.0];
            acc.record(
                k,
                &x,
                &r.pos,
                seg,
                &track.target(seg),
                (k < n).then_some((&u, &u, k != 3)),
            );
        }
        let m = acc.finish(n + 1);
        assert_eq!(m.steps.len(), 1);
        let over = 100.0 * libm::exp(-std::f64::consts::PI / 3.0);
        assert!(
            (m.overshoot_pct.x - over).abs() < 0.05,
            "{} vs {over}",
            m.overshoot_pct.x
        );
        let ts = m.settling_time.x.expect("settles");
        // |y − 1| ≤ 0.02 once e^{−t}·√(1+1/9) ≤ 0.02: t ≈ 3.96 s, at the last peak before.
        assert!(ts > 3.0 && ts < 4.0, "settling {ts}");
        assert!(m.steady_state_error.x < 1e-4);
        assert_eq!(m.steady_state_per_switch.len(), 1);
        assert_eq!(m.unrealisable_steps, 1);
        assert!((m.chattering.u2 - 0.5 * (n - 1) as f64).abs() < 1e-9);
        assert!((m.effort[0] - n as f64 * dt).abs() < 1e-9);
        assert!(m.settling_time.y.is_none(), "no step on y");
    }

    #[test]
    fn applied_effort_equals_commanded_unless_the_mixer_clamps() {
        let mut sc = crate::Scenario::default();
        sc.duration = 5.0;
        let free = crate::run(&sc).expect("valid").metrics;
        assert_eq!(free.effort, free.effort_applied);
        assert_eq!(free.chattering, free.chattering_applied);
        // Hover needs ω² = 0.54 per rotor; a cap of 0.6 clamps the climb's first seconds.
        sc.mixer.saturate = true;
        sc.mixer.omega_sq_max = 0.6;
        let r = crate::run(&sc).expect("valid");
        let m = &r.metrics;
        assert!(
            m.effort_applied[0] < m.effort[0],
            "clamped thrust must carry less effort: {} vs {}",
            m.effort_applied[0],
            m.effort[0]
        );
        let s = r
            .samples
            .iter()
            .find(|s| s.u != s.u_applied)
            .expect("a clamped sample");
        assert!(
            s.u_applied[0] <= 4.0 * sc.plant.b * 0.6 + 1e-9,
            "{:?}",
            s.u_applied
        );
    }
}
