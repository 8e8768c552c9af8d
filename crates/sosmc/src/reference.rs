//! The reference trajectory: waypoints with times, and the shape between them.

/// The sample both kinds of reference produce, defined with the paths (the
/// lower of the two modules) so that `path` needs nothing of this one.
pub use crate::path::RefSample;
use crate::path::{Compiled, Path};
use serde::{Deserialize, Serialize};

/// A setpoint for (x, y, z, ψ) that takes effect at time `t`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Waypoint {
    pub t: f64,
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub psi: f64,
}

impl Waypoint {
    pub fn pose(&self) -> [f64; 4] {
        [self.x, self.y, self.z, self.psi]
    }
}

/// How the reference moves from one waypoint to the next.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Shape {
    /// Piecewise constant: the setpoint jumps at each waypoint time (the paper).
    #[default]
    Hold,
    /// Straight line over the transition time, velocity fed forward.
    Linear,
    /// Minimum-jerk polynomial 10τ³ − 15τ⁴ + 6τ⁵, velocity and acceleration fed forward.
    MinJerk,
}

impl Shape {
    pub const ALL: [Shape; 3] = [Shape::Hold, Shape::Linear, Shape::MinJerk];
    pub fn name(self) -> &'static str {
        match self {
            Shape::Hold => "hold",
            Shape::Linear => "linear",
            Shape::MinJerk => "min-jerk",
        }
    }
}

/// The reference part of a scenario.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ReferenceConfig {
    pub shape: Shape,
    /// Time a smooth shape takes to move to a new waypoint, s (clipped to the segment).
    pub transition: f64,
    pub waypoints: Vec<Waypoint>,
    /// A path (circle, figure-eight, time series) that replaces the waypoints
    /// as the reference when given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub path: Option<Path>,
}

impl Default for ReferenceConfig {
    /// The paper's Table 2, read as setpoints held over \[0,10), \[10,20), … \[40,50\].
    fn default() -> Self {
        let wp = |t, x, y| Waypoint {
            t,
            x,
            y,
            z: 0.5,
            psi: 0.5,
        };
        Self {
            shape: Shape::Hold,
            transition: 4.0,
            waypoints: vec![
                wp(0.0, 0.6, 0.6),
                wp(10.0, 0.3, 0.6),
                wp(20.0, 0.3, 0.3),
                wp(30.0, 0.6, 0.3),
                wp(40.0, 0.6, 0.6),
            ],
            path: None,
        }
    }
}

#[derive(Clone, Copy, Debug)]
struct Segment {
    /// Step index at which the segment starts (round(t/dt)).
    start_step: u64,
    t0: f64,
    /// Transition duration for smooth shapes.
    span: f64,
    from: [f64; 4],
    to: [f64; 4],
}

/// A reference compiled for one time step: segments switch at integer step indices.
#[derive(Clone, Debug)]
pub struct Track {
    shape: Shape,
    dt: f64,
    /// Pose before the first waypoint (the initial state's).
    start: [f64; 4],
    segs: Vec<Segment>,
    /// The path that replaces the waypoints, if the scenario gives one (then
    /// `segs` is empty: a path has no setpoint steps).
    path: Option<Compiled>,
}

impl Track {
    /// `start` is the initial (x, y, z, ψ); `end` the run's duration.
    pub fn new(cfg: &ReferenceConfig, dt: f64, start: [f64; 4], end: f64) -> Self {
        if let Some(p) = &cfg.path {
            return Self {
                shape: cfg.shape,
                dt,
                start,
                segs: Vec::new(),
                path: Some(Compiled::new(p)),
            };
        }
        let mut segs = Vec::with_capacity(cfg.waypoints.len());
        let mut prev = start;
        for (i, w) in cfg.waypoints.iter().enumerate() {
            let next_t = cfg.waypoints.get(i + 1).map_or(end, |n| n.t);
            let avail = (next_t - w.t).max(0.0);
            let span = cfg.transition.min(avail).max(0.0);
            segs.push(Segment {
                start_step: (w.t / dt).round() as u64,
                t0: w.t,
                span,
                from: prev,
                to: w.pose(),
            });
            prev = w.pose();
        }
        Self {
            shape: cfg.shape,
            dt,
            start,
            segs,
            path: None,
        }
    }

    /// Step indices at which the waypoints take effect.
    pub fn switch_steps(&self) -> impl Iterator<Item = u64> + '_ {
        self.segs.iter().map(|s| s.start_step)
    }

    /// Index of the segment active at step `k`, or None before the first waypoint.
    /// `hint` is a previous answer, to make a forward scan O(1).
    #[inline]
    pub fn segment_at(&self, k: u64, hint: usize) -> Option<usize> {
        let mut i = hint.min(self.segs.len().saturating_sub(1));
        if self.segs.is_empty() || k < self.segs[0].start_step {
            return None;
        }
        while i > 0 && self.segs[i].start_step > k {
            i -= 1;
        }
        while i + 1 < self.segs.len() && self.segs[i + 1].start_step <= k {
            i += 1;
        }
        Some(i)
    }

    /// The first switch step after `k` (u64::MAX if none): until then
    /// [`Self::segment_at`] keeps its answer.
    pub fn next_switch_after(&self, k: u64) -> u64 {
        self.segs
            .iter()
            .map(|s| s.start_step)
            .find(|&st| st > k)
            .unwrap_or(u64::MAX)
    }

    /// True when [`Self::sample`] gives the same value at every step of segment
    /// `seg` (before the first waypoint, or a held setpoint without a path):
    /// the simulation then samples it once per segment.
    pub fn is_constant_in(&self, seg: Option<usize>) -> bool {
        self.path.is_none() && (seg.is_none() || self.shape == Shape::Hold)
    }

    /// The waypoint pose that segment `i` moves to.
    pub fn target(&self, seg: Option<usize>) -> [f64; 4] {
        seg.map_or(self.start, |i| self.segs[i].to)
    }

    /// The reference at step `k` (t = k·dt), with segment index `seg` from [`Self::segment_at`].
    #[inline]
    pub fn sample(&self, k: u64, seg: Option<usize>) -> RefSample {
        self.sample_at(k as f64 * self.dt, seg)
    }

    /// The reference at time `t` within segment `seg` (an RK4 stage between two
    /// steps keeps its step's segment: segments switch at step indices).
    pub fn sample_at(&self, t: f64, seg: Option<usize>) -> RefSample {
        if let Some(p) = &self.path {
            return p.sample(t);
        }
        let Some(i) = seg else {
            return RefSample {
                pos: self.start,
                ..Default::default()
            };
        };
        let s = &self.segs[i];
        match self.shape {
            Shape::Hold => RefSample {
                pos: s.to,
                ..Default::default()
            },
            Shape::Linear | Shape::MinJerk => {
                let tau = if s.span > 0.0 {
                    ((t - s.t0) / s.span).clamp(0.0, 1.0)
                } else {
                    1.0
                };
                let (p, v, a) = if tau >= 1.0 {
                    (1.0, 0.0, 0.0)
                } else if self.shape == Shape::Linear {
                    (tau, 1.0 / s.span, 0.0)
                } else {
                    let t2 = tau * tau;
                    let t3 = t2 * tau;
                    (
                        t3 * (10.0 - 15.0 * tau + 6.0 * t2),
                        30.0 * t2 * (1.0 - tau) * (1.0 - tau) / s.span,
                        60.0 * tau * (1.0 - 3.0 * tau + 2.0 * t2) / (s.span * s.span),
                    )
                };
                let mut out = RefSample::default();
                for j in 0..4 {
                    let dl = s.to[j] - s.from[j];
                    out.pos[j] = s.from[j] + dl * p;
                    out.vel[j] = dl * v;
                    out.acc[j] = dl * a;
                }
                out
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn hold_switches_at_step_index() {
        let cfg = ReferenceConfig::default();
        let tr = Track::new(&cfg, 0.001, [0.0; 4], 50.0);
        let s = tr.segment_at(9_999, 0);
        assert_eq!(s, Some(0));
        assert_eq!(tr.sample(9_999, s).pos[0], 0.6);
        let s = tr.segment_at(10_000, 0);
        assert_eq!(s, Some(1));
        assert_eq!(tr.sample(10_000, s).pos[0], 0.3);
    }

    #[test]
    fn min_jerk_derivatives_match_finite_differences() {
        let cfg = ReferenceConfig {
            shape: Shape::MinJerk,
            ..Default::default()
        };
        let dt = 1e-4;
        let tr = Track::new(&cfg, dt, [0.0; 4], 50.0);
        let k = 11_234; // t = 1.1234 s, inside the first transition
        let at = |k| tr.sample(k, tr.segment_at(k, 0));
        let (a, b, c) = (at(k - 1), at(k), at(k + 1));
        let v_fd = (c.pos[0] - a.pos[0]) / (2.0 * dt);
        let a_fd = (c.vel[0] - a.vel[0]) / (2.0 * dt);
        assert!((v_fd - b.vel[0]).abs() < 1e-6, "{v_fd} vs {}", b.vel[0]);
        assert!((a_fd - b.acc[0]).abs() < 1e-5, "{a_fd} vs {}", b.acc[0]);
    }
}
