//! Stand-in for the wgpu 3D view while `src/view3d/mod.rs` is absent
//! (`build.rs` picks the real one when it exists): same interface, and it
//! draws the paths seen from above with egui's painter.

use egui::{Color32, Pos2, Sense, Stroke};
use glam::Vec3;

pub struct QuadPose {
    pub position: Vec3,
    /// φ, θ, ψ (rad), Z-Y-X.
    pub euler: Vec3,
    /// 0..1 per rotor.
    pub rotor_level: [f32; 4],
}

pub struct Scene<'a> {
    pub version: u64,
    pub reference: &'a [Vec3],
    pub waypoints: &'a [Vec3],
    pub paths: [&'a [Vec3]; 2],
    pub now: [usize; 2],
    pub quads: [Option<QuadPose>; 2],
    pub dark: bool,
}

#[derive(Default)]
pub struct View3d;

impl View3d {
    pub fn new(_cc: &eframe::CreationContext<'_>) -> Self {
        Self
    }

    pub fn ui(&mut self, ui: &mut egui::Ui, scene: &Scene<'_>) -> egui::Response {
        let (rect, response) = ui.allocate_exact_size(ui.available_size(), Sense::drag());
        let painter = ui.painter_at(rect);
        let bg = if scene.dark { Color32::from_gray(20) } else { Color32::from_gray(235) };
        painter.rect_filled(rect, 0.0, bg);
        // Top view of x ∈ [0, 0.9], y ∈ [0, 0.9].
        let scale = rect.width().min(rect.height()) / 0.9;
        let to = |v: &Vec3| {
            Pos2::new(
                rect.center().x + (v.x - 0.45) * scale,
                rect.center().y - (v.y - 0.45) * scale,
            )
        };
        let line = |pts: &[Vec3], c: Color32| {
            let p: Vec<Pos2> = pts.iter().step_by(4).map(to).collect();
            painter.add(egui::Shape::line(p, Stroke::new(1.5, c)));
        };
        line(scene.reference, Color32::GRAY);
        line(scene.paths[0], crate::panels::COLOR_A);
        line(scene.paths[1], crate::panels::COLOR_B);
        for (q, c) in scene.quads.iter().zip([crate::panels::COLOR_A, crate::panels::COLOR_B]) {
            if let Some(q) = q {
                painter.circle_filled(to(&q.position), 5.0, c);
            }
        }
        response
    }

    pub fn reset_view(&mut self) {}
}
