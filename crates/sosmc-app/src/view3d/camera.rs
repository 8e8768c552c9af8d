//! The orbit camera: a point it looks at, two angles and a distance.
//!
//! The world frame is the paper's: x, y on the ground, z up, metres. The eye sits on a
//! sphere around `target`:
//!
//! ```text
//! eye = target + d · (cos β cos α, cos β sin α, sin β)      α = yaw, β = pitch
//! ```
//!
//! so dragging changes (α, β), scrolling scales d and panning moves `target` in the
//! camera's own right/up plane. The projection is wgpu's (depth 0..1, right-handed).

use glam::{Mat4, Vec2, Vec3};

/// Axis-aligned box around what the scene shows, used to frame the camera and size the grid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    pub min: Vec3,
    pub max: Vec3,
}

impl Bounds {
    /// The smallest box holding every finite point, or `None` when there is none.
    pub fn from_points<'a>(points: impl IntoIterator<Item = &'a Vec3>) -> Option<Self> {
        let mut bounds: Option<Self> = None;
        for p in points.into_iter().filter(|p| p.is_finite()) {
            bounds = Some(match bounds {
                None => Self { min: *p, max: *p },
                Some(b) => Self {
                    min: b.min.min(*p),
                    max: b.max.max(*p),
                },
            });
        }
        bounds
    }

    /// The box grown by `margin` on every side.
    pub fn padded(self, margin: f32) -> Self {
        Self {
            min: self.min - Vec3::splat(margin),
            max: self.max + Vec3::splat(margin),
        }
    }

    pub fn center(&self) -> Vec3 {
        0.5 * (self.min + self.max)
    }

    /// Radius of the sphere through the box's corners.
    pub fn radius(&self) -> f32 {
        0.5 * (self.max - self.min).length()
    }
}

/// Orbit / zoom / pan camera around a target point, z up.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrbitCamera {
    /// The point looked at (world frame, m).
    pub target: Vec3,
    /// Azimuth α of the eye around the target, from +x towards +y (rad).
    pub yaw: f32,
    /// Elevation β of the eye above the target's horizontal plane (rad).
    pub pitch: f32,
    /// Eye–target distance d (m).
    pub distance: f32,
    /// Vertical field of view (rad).
    pub fov_y: f32,
}

/// Radians of orbit per point of drag.
const ORBIT_PER_POINT: f32 = 0.008;
/// Zoom factor exponent per point of scroll: d ← d·exp(−k·scroll).
const ZOOM_PER_POINT: f32 = 0.0025;
/// Keep the eye off the poles, where "z up" and the view direction become parallel.
const MAX_PITCH: f32 = 1.55;
const MIN_DISTANCE: f32 = 1e-3;
const MAX_DISTANCE: f32 = 1e4;

impl Default for OrbitCamera {
    fn default() -> Self {
        Self {
            target: Vec3::ZERO,
            // From the front-left, a little above: x to the right-ish, y into the screen.
            yaw: (-60.0f32).to_radians(),
            pitch: 25.0f32.to_radians(),
            distance: 2.0,
            fov_y: 45.0f32.to_radians(),
        }
    }
}

impl OrbitCamera {
    /// Where the eye is (world frame).
    pub fn eye(&self) -> Vec3 {
        let (sa, ca) = self.yaw.sin_cos();
        let (sb, cb) = self.pitch.sin_cos();
        self.target + self.distance * Vec3::new(cb * ca, cb * sa, sb)
    }

    /// `clip_from_world` for a viewport of the given aspect ratio (width / height).
    pub fn clip_from_world(&self, aspect: f32) -> Mat4 {
        let aspect = if aspect.is_finite() && aspect > 0.0 {
            aspect
        } else {
            1.0
        };
        // Near/far follow the distance so depth precision stays useful at any zoom.
        let near = (self.distance * 0.01).max(1e-4);
        let far = self.distance * 100.0 + 10.0;
        let clip_from_view = Mat4::perspective_rh(self.fov_y, aspect, near, far);
        let view_from_world = Mat4::look_at_rh(self.eye(), self.target, Vec3::Z);
        clip_from_view * view_from_world
    }

    /// Orbit by a drag of `delta` points: right drag turns the scene right, up drag looks down.
    pub fn orbit(&mut self, delta: Vec2) {
        self.yaw -= delta.x * ORBIT_PER_POINT;
        self.pitch = (self.pitch + delta.y * ORBIT_PER_POINT).clamp(-MAX_PITCH, MAX_PITCH);
        self.yaw = self.yaw.rem_euclid(std::f32::consts::TAU);
    }

    /// Zoom by `scroll` points (positive: closer).
    pub fn zoom(&mut self, scroll: f32) {
        self.distance =
            (self.distance * (-scroll * ZOOM_PER_POINT).exp()).clamp(MIN_DISTANCE, MAX_DISTANCE);
    }

    /// Zoom by a factor (pinch: > 1 is closer).
    pub fn zoom_by(&mut self, factor: f32) {
        if factor.is_finite() && factor > 0.0 {
            self.distance = (self.distance / factor).clamp(MIN_DISTANCE, MAX_DISTANCE);
        }
    }

    /// Pan so the scene follows a drag of `delta` points in a viewport `height` points tall:
    /// the target moves in the camera's right/up plane by the world length one point covers
    /// at the target's depth, 2·d·tan(fov/2)/height.
    pub fn pan(&mut self, delta: Vec2, height: f32) {
        if height.is_nan() || height <= 0.0 {
            return;
        }
        let forward = (self.target - self.eye()).normalize_or_zero();
        let right = forward.cross(Vec3::Z).normalize_or_zero();
        let up = right.cross(forward);
        let metres_per_point = 2.0 * self.distance * (0.5 * self.fov_y).tan() / height;
        self.target += (-delta.x * right + delta.y * up) * metres_per_point;
    }

    /// Frame `bounds`, keeping the current angles: start from the bounding-sphere fit (sure
    /// to contain the box), then three times bisect for the nearest distance at which all eight corners stay inside 90 % of
    /// the viewport, moving the target between rounds so the box's projection is centred.
    /// A box is usually much smaller on screen than its sphere, and an
    /// off-centre one (its near corner looms) would otherwise waste half the view.
    pub fn frame(&mut self, bounds: Bounds, aspect: f32) {
        self.frame_sphere(bounds, aspect);
        let corners: [Vec3; 8] = std::array::from_fn(|i| {
            Vec3::new(
                if i & 1 == 0 {
                    bounds.min.x
                } else {
                    bounds.max.x
                },
                if i & 2 == 0 {
                    bounds.min.y
                } else {
                    bounds.max.y
                },
                if i & 4 == 0 {
                    bounds.min.z
                } else {
                    bounds.max.z
                },
            )
        });
        // NDC x/y extent of the corners, or None if one is behind the eye or out of depth.
        let extent = |cam: &Self| {
            let clip_from_world = cam.clip_from_world(aspect);
            let mut lo = Vec2::splat(f32::MAX);
            let mut hi = Vec2::splat(f32::MIN);
            for c in &corners {
                let p = clip_from_world * c.extend(1.0);
                let ndc = p.truncate() / p.w;
                if p.w <= 0.0 || ndc.z <= 0.0 || ndc.z >= 1.0 {
                    return None;
                }
                lo = lo.min(ndc.truncate());
                hi = hi.max(ndc.truncate());
            }
            Some((lo, hi))
        };
        let fits = |cam: &Self| {
            extent(cam).is_some_and(|(lo, hi)| {
                lo.cmpge(Vec2::splat(-0.9)).all() && hi.cmple(Vec2::splat(0.9)).all()
            })
        };
        for round in 0..3 {
            let (mut near, mut far) = (self.distance * 0.1, self.distance);
            if !fits(self) {
                break;
            }
            for _ in 0..24 {
                let mid = 0.5 * (near + far);
                let probe = Self {
                    distance: mid,
                    ..*self
                };
                if fits(&probe) {
                    far = mid;
                } else {
                    near = mid;
                }
            }
            self.distance = far;
            if round == 2 {
                break;
            }
            // Centre the projection: move the target by the NDC offset of the box's middle,
            // in metres at the target's depth, then back off to the sphere fit's distance
            // for the next bisection (it still contains the box).
            let Some((lo, hi)) = extent(self) else {
                break;
            };
            let mid = 0.5 * (lo + hi);
            let half_h = self.distance * (0.5 * self.fov_y).tan();
            let forward = (self.target - self.eye()).normalize_or_zero();
            let right = forward.cross(Vec3::Z).normalize_or_zero();
            let up = right.cross(forward);
            self.target += right * (mid.x * half_h * aspect) + up * (mid.y * half_h);
            let tight = self.distance;
            self.frame_sphere_distance(bounds, aspect);
            if !fits(self) {
                self.distance = tight;
            }
        }
    }

    /// The bounding-sphere fit behind [`OrbitCamera::frame`].
    fn frame_sphere(&mut self, bounds: Bounds, aspect: f32) {
        self.target = bounds.center();
        self.frame_sphere_distance(bounds, aspect);
    }

    /// Distance at which a sphere of the box's radius around the target fits the view.
    fn frame_sphere_distance(&mut self, bounds: Bounds, aspect: f32) {
        let radius = bounds.radius().max(0.05);
        let aspect = if aspect.is_finite() && aspect > 0.0 {
            aspect
        } else {
            1.0
        };
        let half_fov_x = ((0.5 * self.fov_y).tan() * aspect).atan();
        let half_fov = (0.5 * self.fov_y).min(half_fov_x);
        let off = (self.target - bounds.center()).length();
        self.distance = ((radius + off) / half_fov.sin() * 1.05).clamp(MIN_DISTANCE, MAX_DISTANCE);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn project(cam: &OrbitCamera, p: Vec3) -> Vec3 {
        let c = cam.clip_from_world(1.5) * p.extend(1.0);
        c.truncate() / c.w
    }

    #[test]
    fn target_projects_to_centre_and_z_is_up_on_screen() {
        let cam = OrbitCamera {
            target: Vec3::new(1.0, 2.0, 0.5),
            ..Default::default()
        };
        let centre = project(&cam, cam.target);
        assert!(centre.truncate().length() < 1e-5, "{centre}");
        assert!(
            centre.z > 0.0 && centre.z < 1.0,
            "depth in wgpu's 0..1: {centre}"
        );
        let above = project(&cam, cam.target + Vec3::Z * 0.1);
        assert!(
            above.y > 0.05,
            "a point above the target is drawn higher: {above}"
        );
    }

    #[test]
    fn framing_keeps_the_whole_box_on_screen() {
        let b = Bounds {
            min: Vec3::new(-0.1, -0.3, 0.0),
            max: Vec3::new(0.4, 0.2, 0.35),
        };
        for yaw in [0.0f32, 1.0, 2.5, 4.0] {
            let mut cam = OrbitCamera {
                yaw,
                ..Default::default()
            };
            cam.frame(b, 1.5);
            let mut widest = 0.0f32;
            for i in 0..8 {
                let corner = Vec3::new(
                    if i & 1 == 0 { b.min.x } else { b.max.x },
                    if i & 2 == 0 { b.min.y } else { b.max.y },
                    if i & 4 == 0 { b.min.z } else { b.max.z },
                );
                let p = project(&cam, corner);
                assert!(p.x.abs() <= 1.0 && p.y.abs() <= 1.0, "{corner} -> {p}");
                assert!(p.z > 0.0 && p.z < 1.0);
                widest = widest.max(p.x.abs()).max(p.y.abs());
            }
            assert!(widest > 0.85, "framing is tight, not just safe: {widest}");
        }
    }

    #[test]
    fn pan_moves_target_across_view_and_zoom_is_bounded() {
        let mut cam = OrbitCamera::default();
        let before = cam.target;
        let view_dir = (cam.target - cam.eye()).normalize();
        cam.pan(Vec2::new(30.0, -10.0), 300.0);
        let moved = cam.target - before;
        assert!(moved.length() > 1e-3);
        assert!(
            moved.dot(view_dir).abs() < 1e-5,
            "pan stays in the view plane"
        );
        for _ in 0..1000 {
            cam.zoom(1e4);
        }
        assert!(cam.distance >= MIN_DISTANCE);
        cam.orbit(Vec2::new(0.0, 1e6));
        assert!(cam.pitch <= MAX_PITCH);
        assert!(cam.clip_from_world(1.0).is_finite());
    }

    #[test]
    fn bounds_skip_non_finite_points() {
        let pts = [Vec3::ONE, Vec3::NAN, Vec3::new(-1.0, 2.0, 0.0)];
        let b = Bounds::from_points(&pts).unwrap();
        assert_eq!(b.min, Vec3::new(-1.0, 1.0, 0.0));
        assert_eq!(b.max, Vec3::new(1.0, 2.0, 1.0));
        assert!(Bounds::from_points(&[Vec3::NAN]).is_none());
    }
}
