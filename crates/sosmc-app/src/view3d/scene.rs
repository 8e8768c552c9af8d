//! What the 3D view draws, taken from the runs: paths cached until a run changes.

use crate::model::lab::{Lab, Side};
use crate::model::playback::index_at;
use crate::view3d::{QuadPose, Scene};
use glam::Vec3;
use sosmc::state::idx;
use sosmc::{Sample, SimResult};

/// Paths of the two runs in the world frame (x, y, z; z up), rebuilt when the lab's version changes.
#[derive(Default)]
pub struct SceneCache {
    version: Option<u64>,
    reference: Vec<Vec3>,
    waypoints: Vec<Vec3>,
    paths: [Vec<Vec3>; 2],
}

/// A sample's position in the world frame (x, y, z; z up).
pub fn position(s: &Sample) -> Vec3 {
    Vec3::new(s.x[idx::X] as f32, s.x[idx::Y] as f32, s.x[idx::Z] as f32)
}

/// The quadrotor's pose at sample `i`. Rotor level is ω² relative to twice
/// the hover value m·g/(4b), so hover shows as 0.5 and the colour range is used.
pub fn pose(r: &SimResult, i: usize, hover_omega_sq: f64) -> Option<QuadPose> {
    let s = r.samples.get(i)?;
    let level = |w: f64| (w / (2.0 * hover_omega_sq)).clamp(0.0, 1.0) as f32;
    Some(QuadPose {
        position: position(s),
        euler: Vec3::new(
            s.x[idx::PHI] as f32,
            s.x[idx::THETA] as f32,
            s.x[idx::PSI] as f32,
        ),
        rotor_level: s.omega_sq.map(level),
    })
}

impl SceneCache {
    fn refresh(&mut self, lab: &Lab) {
        if self.version == Some(lab.version) {
            return;
        }
        self.version = Some(lab.version);
        let sc = lab.scenario(Side::A);
        // Reference of the longer run (a diverged run stops early).
        let longest = Side::BOTH
            .into_iter()
            .filter_map(|s| lab.result(s))
            .max_by_key(|r| r.samples.len());
        self.reference = longest
            .map(|r| {
                r.samples
                    .iter()
                    .map(|s| Vec3::new(s.r[0] as f32, s.r[1] as f32, s.r[2] as f32))
                    .collect()
            })
            .unwrap_or_default();
        // A path replaces the waypoints: their markers would show setpoints
        // the run does not fly.
        self.waypoints = if sc.reference.path.is_some() {
            Vec::new()
        } else {
            sc.reference
                .waypoints
                .iter()
                .map(|w| Vec3::new(w.x as f32, w.y as f32, w.z as f32))
                .collect()
        };
        for side in Side::BOTH {
            self.paths[side.index()] = lab
                .result(side)
                .map(|r| r.samples.iter().map(position).collect())
                .unwrap_or_default();
        }
    }

    /// The scene at playback time `t`.
    pub fn scene(&mut self, lab: &Lab, t: f64, dark: bool) -> Scene<'_> {
        self.refresh(lab);
        let mut now = [0usize; 2];
        let mut quads = [None, None];
        for side in Side::BOTH {
            if let Some(r) = lab.result(side) {
                let i = index_at(|k| r.samples[k].t, r.samples.len(), t);
                now[side.index()] = i;
                let p = &lab.scenario(side).plant;
                quads[side.index()] = pose(r, i, p.hover_omega_sq());
            }
        }
        Scene {
            version: lab.version,
            reference: &self.reference,
            waypoints: &self.waypoints,
            paths: [&self.paths[0], &self.paths[1]],
            now,
            quads,
            dark,
        }
    }
}
