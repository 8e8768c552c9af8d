//! The lab's 3D view: ground grid and axes, the reference path and its waypoints, the flown
//! trajectories of controllers A and B with a bright trail ending at the playback time, and a
//! quadrotor model for each, drawn with wgpu through egui's paint callback.
//!
//! World frame: the paper's inertial frame, x and y on the ground, z up, metres.
//!
//! How it is drawn (see the private `gpu` module for why): the scene is rendered into the view's own MSAA
//! colour + depth textures during the callback's `prepare`, and the resolved texture is shown
//! as an egui image. Static geometry is uploaded only when [`Scene::version`] (or the theme)
//! changes; per frame the view writes one uniform block and the two quadrotor meshes.
//! Without a wgpu render state (e.g. headless kittest) the view only takes its space.

mod callback;
pub mod camera;
mod gpu;
pub mod mesh;
pub mod scene;

use camera::{Bounds, OrbitCamera};
use glam::Vec3;
use mesh::{Palette, QuadShape, Vertex};
use std::sync::Arc;
use std::sync::atomic::{AtomicU32, Ordering};

/// How far (0..1) a trajectory outside its trail fades towards the background.
const TRAIL_FADE: f32 = 0.45;

/// A quadrotor at the playback time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuadPose {
    /// Centre of mass, world frame (m).
    pub position: Vec3,
    /// φ, θ, ψ (rad), Z-Y-X: `world_from_body = Rz(ψ)·Ry(θ)·Rx(φ)`.
    pub euler: Vec3,
    /// 0..1 per rotor, in the mixer's order (ω1²…ω4²), shown as rotor colour.
    pub rotor_level: [f32; 4],
}

/// What the view shows this frame. Borrowed from the app, which owns the trajectories.
#[derive(Clone, Copy, Debug)]
pub struct Scene<'a> {
    /// Bumped whenever `reference`, `waypoints` or `paths` change: GPU buffers are rebuilt
    /// only then.
    pub version: u64,
    /// Reference path (x, y, z), world frame, m.
    pub reference: &'a [Vec3],
    pub waypoints: &'a [Vec3],
    /// Flown trajectory of controller A and B (either may be empty).
    pub paths: [&'a [Vec3]; 2],
    /// Index into each path of the playback time.
    pub now: [usize; 2],
    pub quads: [Option<QuadPose>; 2],
    /// Dark theme colours when true.
    pub dark: bool,
}

/// CPU time of the view's last frame (µs): building and uploading in `ui`, and recording
/// the offscreen pass in the callback's `prepare` (measured on the web too, via `web-time`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FrameCost {
    pub ui_us: u32,
    pub prepare_us: u32,
}

/// The 3D view widget: camera state and, when wgpu is there, its GPU resources.
pub struct View3d {
    camera: OrbitCamera,
    gpu: Option<gpu::Gpu>,
    /// (version, dark) of the uploaded scene lines.
    built: Option<(u64, bool)>,
    /// Box around the last scene, for framing.
    bounds: Option<Bounds>,
    /// Frame the camera on the next `ui` (needs the viewport's aspect).
    frame_pending: bool,
    /// Until the user moves the camera, re-frame whenever the viewport's aspect changes
    /// (the first frames of a window often have a provisional size).
    auto_frame: bool,
    /// Aspect ratio of the last framing.
    framed_aspect: Option<f32>,
    /// Longest path of the last scene, for the trail length.
    longest_path: usize,
    /// Size and drawing scale of the quadrotor (see [`QuadShape::scale`]).
    pub shape: QuadShape,
    /// Trail length as a fraction of the longest path (0.04 of the paper's 50 s = 2 s).
    pub trail_fraction: f32,
    /// Show the one-line mouse help in the corner.
    pub show_help: bool,
    scratch: Vec<Vertex>,
    prepare_us: Arc<AtomicU32>,
    ui_us: u32,
}

impl std::fmt::Debug for View3d {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("View3d")
            .field("camera", &self.camera)
            .field("gpu", &self.gpu.as_ref().map(|g| g.sample_count))
            .field("built", &self.built)
            .field("bounds", &self.bounds)
            .finish_non_exhaustive()
    }
}

impl View3d {
    /// Creates the pipelines and buffers once, from `cc.wgpu_render_state` when there is one.
    pub fn new(cc: &eframe::CreationContext<'_>) -> Self {
        Self::with_render_state(cc.wgpu_render_state.as_ref())
    }

    /// As [`View3d::new`], from a render state directly (`None`: the view draws nothing).
    pub fn with_render_state(render_state: Option<&egui_wgpu::RenderState>) -> Self {
        Self {
            camera: OrbitCamera::default(),
            gpu: render_state.map(gpu::Gpu::new),
            built: None,
            bounds: None,
            frame_pending: true,
            auto_frame: true,
            framed_aspect: None,
            longest_path: 0,
            shape: QuadShape::default(),
            trail_fraction: 0.04,
            show_help: true,
            scratch: Vec::new(),
            prepare_us: Arc::new(AtomicU32::new(0)),
            ui_us: 0,
        }
    }

    /// Back to the default angles, framing the whole scene.
    pub fn reset_view(&mut self) {
        let default = OrbitCamera::default();
        self.camera.yaw = default.yaw;
        self.camera.pitch = default.pitch;
        self.frame_pending = true;
        self.auto_frame = true;
    }

    /// The camera, e.g. for tests or to save a view.
    pub fn camera(&self) -> &OrbitCamera {
        &self.camera
    }

    /// Whether a GPU is there to draw with.
    pub fn has_gpu(&self) -> bool {
        self.gpu.is_some()
    }

    pub fn frame_cost(&self) -> FrameCost {
        FrameCost {
            ui_us: self.ui_us,
            prepare_us: self.prepare_us.load(Ordering::Relaxed),
        }
    }

    /// Fills `ui.available_size()`. Orbit by dragging, pan by right/middle or shift+drag,
    /// zoom by scrolling or pinching, double-click to reset.
    pub fn ui(&mut self, ui: &mut egui::Ui, scene: &Scene<'_>) -> egui::Response {
        let start = web_time::Instant::now();

        let size = ui.available_size().max(egui::vec2(1.0, 1.0));
        let (rect, response) = ui.allocate_exact_size(size, egui::Sense::click_and_drag());
        self.handle_input(ui, &response, rect);

        let key = (scene.version, scene.dark);
        if self.built != Some(key) {
            self.rebuild(scene);
            self.built = Some(key);
        }
        let aspect = rect.width() / rect.height().max(1.0);
        let aspect_changed = self
            .framed_aspect
            .is_none_or(|a| (a - aspect).abs() > 1e-3 * aspect);
        if (self.frame_pending || (self.auto_frame && aspect_changed))
            && let Some(b) = self.bounds
        {
            self.camera.frame(b, aspect);
            self.frame_pending = false;
            self.framed_aspect = Some(aspect);
        }

        if ui.is_rect_visible(rect) {
            self.draw(ui, rect, scene, aspect);
        }

        self.ui_us = u32::try_from(start.elapsed().as_micros()).unwrap_or(u32::MAX);
        response
    }

    fn handle_input(&mut self, ui: &egui::Ui, response: &egui::Response, rect: egui::Rect) {
        let shift = ui.input(|i| i.modifiers.shift);
        let delta = response.drag_delta();
        if delta != egui::Vec2::ZERO {
            let d = glam::Vec2::new(delta.x, delta.y);
            let pan = response.dragged_by(egui::PointerButton::Secondary)
                || response.dragged_by(egui::PointerButton::Middle)
                || (shift && response.dragged_by(egui::PointerButton::Primary));
            if pan {
                self.camera.pan(d, rect.height());
                self.auto_frame = false;
            } else if response.dragged_by(egui::PointerButton::Primary) {
                self.camera.orbit(d);
                self.auto_frame = false;
            }
        }
        if response.hovered() {
            let (scroll, pinch) = ui.input(|i| (i.smooth_scroll_delta.y, i.zoom_delta()));
            if scroll != 0.0 {
                self.camera.zoom(scroll);
                self.auto_frame = false;
                // The view used the wheel: keep an enclosing scroll area from scrolling too.
                ui.input_mut(|i| i.smooth_scroll_delta = egui::Vec2::ZERO);
            }
            if pinch != 1.0 && pinch.is_finite() && pinch > 0.0 {
                self.camera.zoom_by(pinch);
                self.auto_frame = false;
            }
        }
        if response.double_clicked() {
            self.reset_view();
        }
    }

    /// Recomputes the bounds and, with a GPU, rebuilds and uploads the scene lines.
    fn rebuild(&mut self, scene: &Scene<'_>) {
        let points = scene
            .reference
            .iter()
            .chain(scene.waypoints)
            .chain(scene.paths[0])
            .chain(scene.paths[1]);
        let quads = scene.quads.iter().flatten().map(|q| &q.position);
        let reach = self.shape.reach();
        let bounds = Bounds::from_points(points.chain(quads)).map(|b| b.padded(reach));
        self.longest_path = scene.paths.iter().map(|p| p.len()).max().unwrap_or(0);
        if self.bounds.is_none() && bounds.is_some() {
            // First scene with content: frame it.
            self.frame_pending = true;
        }
        self.bounds = bounds;

        let Some(gpu) = self.gpu.as_mut() else {
            return;
        };
        let palette = Palette::new(scene.dark);
        let b = bounds.unwrap_or(Bounds {
            min: Vec3::splat(-0.5),
            max: Vec3::splat(0.5),
        });
        let out = &mut self.scratch;
        out.clear();
        let ground = b.min.z.min(0.0);
        let extent = b.max - b.min;
        let half = 0.5 * extent.x.max(extent.y) + 0.15 * extent.x.max(extent.y).max(0.4);
        let step = mesh::grid(out, b.center(), half, ground, &palette);
        mesh::axes(out, 2.0 * step, &palette);
        mesh::polyline(out, scene.reference, palette.reference, None);
        mesh::waypoint_markers(out, scene.waypoints, 0.25 * step, ground, &palette);
        for (k, path) in scene.paths.iter().enumerate() {
            mesh::polyline(out, path, palette.controller[k], Some(k));
        }
        gpu.upload_lines(out);
    }

    fn draw(&mut self, ui: &egui::Ui, rect: egui::Rect, scene: &Scene<'_>, aspect: f32) {
        let Some(gpu) = self.gpu.as_mut() else {
            return;
        };
        let ppp = ui.ctx().pixels_per_point();
        let px = [
            (rect.width() * ppp).round() as u32,
            (rect.height() * ppp).round() as u32,
        ];
        if px[0] == 0 || px[1] == 0 {
            return;
        }
        let texture_id = gpu.ensure_target(px);

        let palette = Palette::new(scene.dark);
        let now = |k: usize| {
            let len = scene.paths[k].len();
            scene.now[k].min(len.saturating_sub(1)) as f32
        };
        let trail = (self.longest_path as f32 * self.trail_fraction).max(2.0);
        gpu.write_globals(&gpu::Globals {
            clip_from_world: self.camera.clip_from_world(aspect).to_cols_array_2d(),
            playback: [now(0), now(1), trail, TRAIL_FADE],
            background: palette.background,
        });

        let out = &mut self.scratch;
        out.clear();
        for (k, quad) in scene.quads.iter().enumerate() {
            if let Some(q) = quad {
                mesh::quad_model(
                    out,
                    q.position,
                    q.euler,
                    q.rotor_level,
                    &self.shape,
                    palette.controller[k],
                    &palette,
                );
            }
        }
        gpu.upload_triangles(out);

        if let Some(pass) =
            callback::OffscreenPass::new(gpu, palette.background, Arc::clone(&self.prepare_us))
        {
            let painter = ui.painter_at(rect);
            painter.add(egui_wgpu::Callback::new_paint_callback(rect, pass));
            let uv = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
            painter.image(texture_id, rect, uv, egui::Color32::WHITE);
            if self.show_help {
                let color = if scene.dark {
                    egui::Color32::from_gray(150)
                } else {
                    egui::Color32::from_gray(90)
                };
                painter.text(
                    rect.left_bottom() + egui::vec2(6.0, -4.0),
                    egui::Align2::LEFT_BOTTOM,
                    "drag: orbit · shift/right-drag: pan · scroll: zoom · double-click: reset",
                    egui::FontId::proportional(11.0),
                    color,
                );
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use egui_kittest::Harness;

    fn square() -> (Vec<Vec3>, Vec<Vec3>) {
        let reference: Vec<Vec3> = (0..=40)
            .map(|i| Vec3::new(0.3 + 0.3 * (i as f32 / 40.0), 0.6, 0.5))
            .collect();
        let path: Vec<Vec3> = reference.iter().map(|p| *p - Vec3::Z * 0.02).collect();
        (reference, path)
    }

    #[test]
    fn without_gpu_the_view_takes_its_space_and_still_orbits() {
        let (reference, path) = square();
        let pose = QuadPose {
            position: path[10],
            euler: Vec3::new(0.05, -0.02, 0.5),
            rotor_level: [0.5; 4],
        };
        let mut harness = Harness::builder()
            .with_size(egui::vec2(400.0, 300.0))
            .build_ui_state(
                |ui, (view, rect): &mut (View3d, egui::Rect)| {
                    let scene = Scene {
                        version: 1,
                        reference: &reference,
                        waypoints: &reference[..1],
                        paths: [&path, &[]],
                        now: [10, 0],
                        quads: [Some(pose), None],
                        dark: false,
                    };
                    *rect = view.ui(ui, &scene).rect;
                },
                (View3d::with_render_state(None), egui::Rect::NOTHING),
            );
        harness.run();
        let (view, rect) = harness.state();
        assert!(!view.has_gpu());
        assert!(rect.width() > 300.0 && rect.height() > 200.0, "{rect:?}");
        // The first scene framed the camera on the path: its middle is near the centre.
        let mid = view.camera().clip_from_world(rect.aspect_ratio()) * path[20].extend(1.0);
        let ndc = mid.truncate() / mid.w;
        assert!(ndc.x.abs() < 0.3 && ndc.y.abs() < 0.3, "{ndc}");

        let yaw = view.camera().yaw;
        let c = rect.center();
        harness.drag_at(c);
        harness.run();
        harness.hover_at(c + egui::vec2(60.0, 0.0));
        harness.run();
        harness.drop_at(c + egui::vec2(60.0, 0.0));
        harness.run();
        let turned = harness.state().0.camera().yaw;
        assert!((turned - yaw).abs() > 0.1, "drag orbits: {yaw} -> {turned}");

        harness.state_mut().0.reset_view();
        harness.run();
        assert_eq!(harness.state().0.camera().yaw, OrbitCamera::default().yaw);
    }
}
