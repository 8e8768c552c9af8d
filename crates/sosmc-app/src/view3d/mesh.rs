//! CPU-side geometry: the ground grid, the axes, paths, waypoint markers and the quadrotor.
//!
//! Everything is built as plain vertex lists in the world frame (z up, metres) so the GPU side
//! only uploads and draws. Colours are sRGB-encoded ("gamma") values because the offscreen
//! image is handed to egui, which expects gamma-space `Rgba8Unorm` textures.

use glam::{Affine3A, Mat3, Vec3};

/// One vertex of every mesh the view draws (lines and triangles alike).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Vertex {
    /// World position (m).
    pub pos: [f32; 3],
    /// sRGB-encoded colour, alpha 1.
    pub color: [f32; 4],
    /// `[sample index, channel]` for trajectory vertices (channel 0 = A, 1 = B), so the
    /// shader can brighten the trail ending at the playback time; channel −1 = plain colour.
    pub aux: [f32; 2],
}

/// `aux` of a vertex that is not on a trajectory.
const PLAIN: [f32; 2] = [0.0, -1.0];

pub type Rgba = [f32; 4];

const fn rgb(r: u8, g: u8, b: u8) -> Rgba {
    [r as f32 / 255.0, g as f32 / 255.0, b as f32 / 255.0, 1.0]
}

/// The colours of one theme.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Palette {
    pub background: Rgba,
    pub grid_minor: Rgba,
    pub grid_major: Rgba,
    pub reference: Rgba,
    pub waypoint: Rgba,
    /// Controller A (the paper's reference study: blue) and B (its proposed design: red).
    pub controller: [Rgba; 2],
    pub axes: [Rgba; 3],
    pub arm: Rgba,
    pub nose: Rgba,
}

impl Palette {
    pub fn new(dark: bool) -> Self {
        if dark {
            Self {
                background: rgb(24, 26, 31),
                grid_minor: rgb(44, 47, 54),
                grid_major: rgb(66, 70, 80),
                reference: rgb(220, 220, 220),
                waypoint: rgb(255, 190, 40),
                controller: [rgb(80, 150, 255), rgb(255, 85, 80)],
                axes: [rgb(230, 80, 80), rgb(90, 200, 90), rgb(90, 140, 255)],
                arm: rgb(150, 150, 158),
                nose: rgb(255, 255, 255),
            }
        } else {
            Self {
                background: rgb(246, 246, 248),
                grid_minor: rgb(222, 223, 228),
                grid_major: rgb(190, 192, 200),
                reference: rgb(30, 30, 30),
                waypoint: rgb(225, 130, 0),
                controller: [rgb(20, 90, 220), rgb(215, 35, 35)],
                axes: [rgb(210, 40, 40), rgb(30, 150, 30), rgb(30, 70, 220)],
                arm: rgb(70, 70, 78),
                nose: rgb(250, 200, 0),
            }
        }
    }
}

fn line(out: &mut Vec<Vertex>, a: Vec3, b: Vec3, color: Rgba) {
    out.push(Vertex {
        pos: a.to_array(),
        color,
        aux: PLAIN,
    });
    out.push(Vertex {
        pos: b.to_array(),
        color,
        aux: PLAIN,
    });
}

/// A "nice" grid step (1, 2 or 5 × 10ᵏ m) giving roughly `cells` cells across `span`.
pub fn grid_step(span: f32, cells: f32) -> f32 {
    let raw = (span / cells).max(1e-3);
    let decade = 10f32.powf(raw.log10().floor());
    let m = raw / decade;
    let nice = if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    };
    nice * decade
}

/// Square ground grid at height `z`, centred on (cx, cy) snapped to the step, covering
/// `half` metres each way; every fifth line is drawn stronger. Returns the step used.
pub fn grid(out: &mut Vec<Vertex>, center: Vec3, half: f32, z: f32, palette: &Palette) -> f32 {
    let step = grid_step(2.0 * half, 16.0);
    let n = (half / step).ceil() as i32 + 1;
    let cx = (center.x / step).round() as i32;
    let cy = (center.y / step).round() as i32;
    let lo = |c: i32| (c - n) as f32 * step;
    let hi = |c: i32| (c + n) as f32 * step;
    for i in -n..=n {
        let color = if (i + cx) % 5 == 0 {
            palette.grid_major
        } else {
            palette.grid_minor
        };
        let x = (cx + i) as f32 * step;
        line(out, Vec3::new(x, lo(cy), z), Vec3::new(x, hi(cy), z), color);
        let color = if (i + cy) % 5 == 0 {
            palette.grid_major
        } else {
            palette.grid_minor
        };
        let y = (cy + i) as f32 * step;
        line(out, Vec3::new(lo(cx), y, z), Vec3::new(hi(cx), y, z), color);
    }
    step
}

/// The world axes from the origin: x red, y green, z blue, each `len` long.
pub fn axes(out: &mut Vec<Vertex>, len: f32, palette: &Palette) {
    for (k, color) in palette.axes.iter().enumerate() {
        let mut tip = Vec3::ZERO;
        tip[k] = len;
        line(out, Vec3::ZERO, tip, *color);
    }
}

/// A polyline as line-list segments. With `channel`, each vertex carries its sample index so
/// the shader can draw the whole path dim and the trail ending at the playback time bright.
pub fn polyline(out: &mut Vec<Vertex>, points: &[Vec3], color: Rgba, channel: Option<usize>) {
    let ch = channel.map_or(-1.0, |c| c as f32);
    for (i, w) in points.windows(2).enumerate() {
        if !(w[0].is_finite() && w[1].is_finite()) {
            continue;
        }
        for (k, p) in w.iter().enumerate() {
            out.push(Vertex {
                pos: p.to_array(),
                color,
                aux: [(i + k) as f32, ch],
            });
        }
    }
}

/// A waypoint as a small three-axis cross of half-size `size`, plus a drop line to `ground_z`
/// so its height reads in perspective.
pub fn waypoint_markers(
    out: &mut Vec<Vertex>,
    points: &[Vec3],
    size: f32,
    ground_z: f32,
    palette: &Palette,
) {
    for p in points.iter().filter(|p| p.is_finite()) {
        for k in 0..3 {
            let mut d = Vec3::ZERO;
            d[k] = size;
            line(out, *p - d, *p + d, palette.waypoint);
        }
        if p.z > ground_z {
            let mut faint = palette.waypoint;
            for (c, bg) in faint.iter_mut().zip(palette.background).take(3) {
                *c = 0.3 * *c + 0.7 * bg;
            }
            line(out, *p, Vec3::new(p.x, p.y, ground_z), faint);
        }
    }
}

/// `world_from_body = Rz(ψ)·Ry(θ)·Rx(φ)` (the paper's Z-Y-X Euler angles).
pub fn world_from_body_rotation(euler: Vec3) -> Mat3 {
    Mat3::from_rotation_z(euler.z) * Mat3::from_rotation_y(euler.y) * Mat3::from_rotation_x(euler.x)
}

/// Rotor positions in the body frame, unit arm, in the mixer's order (ω1², ω2², ω3², ω4²).
///
/// The core's mixer (eq. 7) gives u2 = b(ω1² − ω3²) as the roll torque (about body x) and
/// u3 = b(ω4² − ω2²) as the pitch torque (about body y), both later scaled by l. A thrust
/// f along body z at r gives τ = r × f ẑ = (r_y f, −r_x f, 0), so those torques need
/// rotor 1 at +y, rotor 3 at −y, rotor 2 at +x and rotor 4 at −x: a "+" layout whose
/// front (+x, where the nose marker is drawn) is rotor 2.
pub const ROTOR_DIRS: [Vec3; 4] = [
    Vec3::new(0.0, 1.0, 0.0),
    Vec3::new(1.0, 0.0, 0.0),
    Vec3::new(0.0, -1.0, 0.0),
    Vec3::new(-1.0, 0.0, 0.0),
];

/// Rotor colour for a level in 0..1: slate grey (idle) → orange → yellow (full).
pub fn rotor_color(level: f32) -> Rgba {
    let t = if level.is_finite() {
        level.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let stops = [[0.32, 0.36, 0.44], [0.95, 0.45, 0.10], [1.00, 0.92, 0.25]];
    let (a, b, u) = if t < 0.5 {
        (stops[0], stops[1], t * 2.0)
    } else {
        (stops[1], stops[2], t * 2.0 - 1.0)
    };
    [
        a[0] + (b[0] - a[0]) * u,
        a[1] + (b[1] - a[1]) * u,
        a[2] + (b[2] - a[2]) * u,
        1.0,
    ]
}

/// Fixed "sun" for flat shading, world frame.
const LIGHT: Vec3 = Vec3::new(0.35, 0.45, 0.82);

/// Flat shade: ambient 0.55 plus 0.45 of the Lambert term; two-sided (|n·L|) so thin discs
/// look the same from below.
fn shade(color: Rgba, normal_world: Vec3) -> Rgba {
    let k = 0.55
        + 0.45
            * normal_world
                .normalize_or_zero()
                .dot(LIGHT.normalize())
                .abs();
    [color[0] * k, color[1] * k, color[2] * k, color[3]]
}

fn tri(out: &mut Vec<Vertex>, p: [Vec3; 3], color: Rgba) {
    let n = (p[1] - p[0]).cross(p[2] - p[0]);
    let c = shade(color, n);
    for q in p {
        out.push(Vertex {
            pos: q.to_array(),
            color: c,
            aux: PLAIN,
        });
    }
}

/// A box with body-frame centre `c` and half-extents `h`, placed by `world_from_body`.
fn cuboid(out: &mut Vec<Vertex>, world_from_body: &Affine3A, c: Vec3, h: Vec3, color: Rgba) {
    let corner = |i: usize| {
        let s = Vec3::new(
            if i & 1 == 0 { -1.0 } else { 1.0 },
            if i & 2 == 0 { -1.0 } else { 1.0 },
            if i & 4 == 0 { -1.0 } else { 1.0 },
        );
        world_from_body.transform_point3(c + s * h)
    };
    // Faces as corner indices (bit 0 = x, bit 1 = y, bit 2 = z).
    const FACES: [[usize; 4]; 6] = [
        [0, 2, 6, 4],
        [1, 5, 7, 3],
        [0, 4, 5, 1],
        [2, 3, 7, 6],
        [0, 1, 3, 2],
        [4, 6, 7, 5],
    ];
    for f in FACES {
        let q = f.map(corner);
        tri(out, [q[0], q[1], q[2]], color);
        tri(out, [q[0], q[2], q[3]], color);
    }
}

/// A flat disc of `radius` in the body x–y plane around body point `c`.
fn disc(out: &mut Vec<Vertex>, world_from_body: &Affine3A, c: Vec3, radius: f32, color: Rgba) {
    const SEGMENTS: usize = 20;
    let centre = world_from_body.transform_point3(c);
    let rim = |k: usize| {
        let a = k as f32 / SEGMENTS as f32 * std::f32::consts::TAU;
        world_from_body.transform_point3(c + radius * Vec3::new(a.cos(), a.sin(), 0.0))
    };
    for k in 0..SEGMENTS {
        tri(out, [centre, rim(k), rim(k + 1)], color);
    }
}

/// Size of the drawn quadrotor, body frame (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuadShape {
    /// Centre-to-rotor distance l (Table 3: 0.21 m).
    pub arm: f32,
    pub rotor_radius: f32,
    /// Half-extents of the central body.
    pub body_half: Vec3,
    /// Uniform drawing scale. At 1 the model spans 0.57 m, more than the paper's 0.3 m
    /// waypoint square, and the two controllers' models hide each other and the paths, so the
    /// default draws it at 0.4 (set 1 for true size).
    pub scale: f32,
}

impl QuadShape {
    /// Farthest drawn point from the centre (m), scale included.
    pub fn reach(&self) -> f32 {
        (self.arm + self.rotor_radius) * self.scale
    }
}

impl Default for QuadShape {
    fn default() -> Self {
        Self {
            arm: 0.21,
            rotor_radius: 0.075,
            body_half: Vec3::new(0.05, 0.05, 0.022),
            scale: 0.4,
        }
    }
}

/// The quadrotor posed at `position` with Z-Y-X angles `euler` (φ, θ, ψ): body in the
/// controller's colour, four arms, a nose marker on body +x and four rotor discs coloured by
/// `rotor_level` (mixer order, see [`ROTOR_DIRS`]). Triangles, world frame.
pub fn quad_model(
    out: &mut Vec<Vertex>,
    position: Vec3,
    euler: Vec3,
    rotor_level: [f32; 4],
    shape: &QuadShape,
    body_color: Rgba,
    palette: &Palette,
) {
    if !(position.is_finite() && euler.is_finite()) {
        return;
    }
    let scale = if shape.scale.is_finite() && shape.scale > 0.0 {
        shape.scale
    } else {
        1.0
    };
    // Uniform scale keeps the flat-shading normals (taken from the placed triangles) right.
    let world_from_body =
        Affine3A::from_mat3_translation(world_from_body_rotation(euler) * scale, position);
    cuboid(
        out,
        &world_from_body,
        Vec3::ZERO,
        shape.body_half,
        body_color,
    );
    let arm_half = 0.009;
    for (dir, level) in ROTOR_DIRS.iter().zip(rotor_level) {
        let mid = *dir * (0.5 * shape.arm);
        let half = Vec3::new(
            (dir.x.abs() * 0.5 * shape.arm).max(arm_half),
            (dir.y.abs() * 0.5 * shape.arm).max(arm_half),
            arm_half,
        );
        cuboid(out, &world_from_body, mid, half, palette.arm);
        let hub = *dir * shape.arm + Vec3::Z * 0.02;
        cuboid(
            out,
            &world_from_body,
            hub - Vec3::Z * 0.01,
            Vec3::splat(0.012),
            palette.arm,
        );
        disc(
            out,
            &world_from_body,
            hub + Vec3::Z * 0.004,
            shape.rotor_radius,
            rotor_color(level),
        );
    }
    // Nose: a small block past the body on +x, so heading and pitch read at a glance.
    cuboid(
        out,
        &world_from_body,
        Vec3::new(shape.body_half.x + 0.02, 0.0, shape.body_half.z * 0.5),
        Vec3::new(0.02, 0.015, 0.012),
        palette.nose,
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotor_layout_reproduces_the_mixer_torques() {
        // Thrust b·ω² at each rotor; the torque about body x and y must equal the mixer's
        // u2 and u3 (which the plant multiplies by l).
        let (b, k) = (2.5, 0.7);
        let w = [1.3, 0.4, 2.2, 0.9];
        let u = sosmc::mixer::inputs_from_omega_sq(b, k, &w);
        let mut tau = Vec3::ZERO;
        for (dir, wi) in ROTOR_DIRS.iter().zip(w) {
            tau += dir.cross(Vec3::Z * (b * wi) as f32);
        }
        assert!((tau.x - u[1] as f32).abs() < 1e-5, "{tau} vs u2 = {}", u[1]);
        assert!((tau.y - u[2] as f32).abs() < 1e-5, "{tau} vs u3 = {}", u[2]);
    }

    #[test]
    fn euler_order_is_z_y_x() {
        // ψ = 90° alone turns body x onto world y; θ then tips body x down (θ > 0 pitches
        // the nose down about body y, right-handed), and the yaw is applied last.
        let r = world_from_body_rotation(Vec3::new(0.0, 0.0, std::f32::consts::FRAC_PI_2));
        assert!((r * Vec3::X - Vec3::Y).length() < 1e-6);
        let r = world_from_body_rotation(Vec3::new(0.0, 0.3, std::f32::consts::FRAC_PI_2));
        let nose = r * Vec3::X;
        assert!((nose - Vec3::new(0.0, 0.3f32.cos(), -0.3f32.sin())).length() < 1e-6);
        let r = world_from_body_rotation(Vec3::new(0.2, 0.0, 0.0));
        assert!((r * Vec3::Z - Vec3::new(0.0, -(0.2f32.sin()), 0.2f32.cos())).length() < 1e-6);
    }

    #[test]
    fn quad_model_is_rigid_and_centred_on_position() {
        let shape = QuadShape::default();
        let p = Palette::new(false);
        let pos = Vec3::new(0.3, -0.2, 1.0);
        let mut level0 = Vec::new();
        quad_model(
            &mut level0,
            pos,
            Vec3::ZERO,
            [0.0; 4],
            &shape,
            p.controller[0],
            &p,
        );
        assert_eq!(level0.len() % 3, 0);
        let mut tilted = Vec::new();
        let euler = Vec3::new(0.3, -0.2, 1.1);
        quad_model(
            &mut tilted,
            pos,
            euler,
            [1.0; 4],
            &shape,
            p.controller[1],
            &p,
        );
        assert_eq!(level0.len(), tilted.len());
        // Every vertex keeps its distance from the centre under rotation.
        for (a, b) in level0.iter().zip(&tilted) {
            let da = (Vec3::from(a.pos) - pos).length();
            let db = (Vec3::from(b.pos) - pos).length();
            assert!((da - db).abs() < 1e-5);
            assert!(da <= shape.reach() + 0.01 * shape.scale, "{da}");
        }
        // Rotor levels change only disc colours: idle and full differ.
        assert_ne!(rotor_color(0.0), rotor_color(1.0));
        assert_eq!(rotor_color(f32::NAN), rotor_color(0.0));
        let mut none = Vec::new();
        quad_model(&mut none, Vec3::NAN, euler, [0.5; 4], &shape, p.arm, &p);
        assert!(none.is_empty(), "a non-finite pose draws nothing");
    }

    #[test]
    fn polyline_tags_sample_indices_and_skips_gaps() {
        let pts = [Vec3::ZERO, Vec3::X, Vec3::NAN, Vec3::Y, Vec3::Z];
        let mut out = Vec::new();
        polyline(&mut out, &pts, [1.0; 4], Some(1));
        // Segments 0-1 and 3-4 survive; 1-2 and 2-3 touch the NaN.
        assert_eq!(out.len(), 4);
        assert_eq!(out[0].aux, [0.0, 1.0]);
        assert_eq!(out[1].aux, [1.0, 1.0]);
        assert_eq!(out[2].aux, [3.0, 1.0]);
        assert_eq!(out[3].aux, [4.0, 1.0]);
    }

    #[test]
    fn grid_step_is_nice_and_grid_covers_the_span() {
        for (span, want) in [(0.6, 0.05), (3.0, 0.2), (40.0, 2.0), (0.01, 0.001)] {
            let s = grid_step(span, 16.0);
            assert!((s - want).abs() < want * 1e-3, "span {span}: {s}");
        }
        let mut out = Vec::new();
        let p = Palette::new(true);
        let step = grid(&mut out, Vec3::new(0.33, -0.1, 0.0), 0.4, 0.0, &p);
        let xs: Vec<f32> = out.iter().map(|v| v.pos[0]).collect();
        let (lo, hi) = xs
            .iter()
            .fold((f32::MAX, f32::MIN), |(l, h), x| (l.min(*x), h.max(*x)));
        assert!(
            lo <= 0.33 - 0.4 && hi >= 0.33 + 0.4,
            "{lo}..{hi} step {step}"
        );
    }
}
