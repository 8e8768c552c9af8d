//! GPU resources of one 3D view: two pipelines sharing a shader, the uniform block, vertex
//! buffers and the offscreen colour + depth target that egui shows as an image.
//!
//! Why offscreen: egui's own render pass has no depth attachment unless the app asks for one
//! (`NativeOptions::depth_buffer`/`WebOptions::depth_buffer`), and its MSAA count is not
//! readable from `RenderState`. Rendering into our own MSAA colour + depth textures in the
//! paint callback's `prepare` (on egui's encoder, before egui's pass) and registering the
//! resolved texture as an egui user texture works whatever the app's options are, natively
//! and on WebGL2.

use super::mesh::Vertex;
use bytemuck::Zeroable as _;
use egui_wgpu::wgpu;
use egui_wgpu::wgpu::util::DeviceExt as _;

/// Offscreen colour format: egui samples user textures as gamma-space `Rgba8Unorm`.
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// Depth format available on every backend including WebGL2 (`DEPTH_COMPONENT32F`).
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// MSAA we ask for; both formats guarantee ×4 on WebGPU and WebGL2.
const WANTED_SAMPLES: u32 = 4;

/// The uniform block (`Globals` in shader.wgsl); 96 bytes, 16-byte aligned.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Globals {
    pub clip_from_world: [[f32; 4]; 4],
    /// `[now_a, now_b, trail_samples, fade]`.
    pub playback: [f32; 4],
    pub background: [f32; 4],
}

/// A vertex buffer that grows (to the next power of two) but never shrinks.
pub struct VertexBuffer {
    label: &'static str,
    pub buffer: wgpu::Buffer,
    capacity: u64,
    /// Vertices written by the last upload.
    pub len: u32,
}

impl VertexBuffer {
    fn new(device: &wgpu::Device, label: &'static str) -> Self {
        let capacity = 64 * 1024;
        Self {
            label,
            buffer: Self::create(device, label, capacity),
            capacity,
            len: 0,
        }
    }

    fn create(device: &wgpu::Device, label: &'static str, size: u64) -> wgpu::Buffer {
        device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size,
            usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        })
    }

    /// Writes `vertices` (staged by the queue until egui's next submit).
    pub fn upload(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, vertices: &[Vertex]) {
        let bytes: &[u8] = bytemuck::cast_slice(vertices);
        let need = bytes.len() as u64;
        if need > self.capacity {
            self.capacity = need.next_power_of_two();
            self.buffer = Self::create(device, self.label, self.capacity);
        }
        if !bytes.is_empty() {
            queue.write_buffer(&self.buffer, 0, bytes);
        }
        self.len = vertices.len() as u32;
    }
}

/// Offscreen textures of one size.
pub struct Target {
    pub size: [u32; 2],
    /// What the pass draws into (multisampled when `resolve` is some).
    pub color: wgpu::TextureView,
    /// Single-sampled texture egui shows; `None` when not multisampling (then `color` is it).
    pub resolve: Option<wgpu::TextureView>,
    pub depth: wgpu::TextureView,
}

pub struct Gpu {
    pub render_state: egui_wgpu::RenderState,
    pub line_pipeline: wgpu::RenderPipeline,
    pub triangle_pipeline: wgpu::RenderPipeline,
    pub uniform: wgpu::Buffer,
    pub bind_group: wgpu::BindGroup,
    pub sample_count: u32,
    /// Scene lines (grid, axes, reference, waypoints, trajectories): rebuilt when paths change.
    pub lines: VertexBuffer,
    /// Quadrotor triangles: rewritten every frame.
    pub triangles: VertexBuffer,
    pub target: Option<Target>,
    pub texture_id: Option<egui::TextureId>,
}

fn supports_samples(adapter: &wgpu::Adapter, format: wgpu::TextureFormat, n: u32) -> bool {
    adapter
        .get_texture_format_features(format)
        .flags
        .sample_count_supported(n)
}

/// ×4 MSAA where both offscreen formats support it, else none.
fn sample_count(adapter: &wgpu::Adapter) -> u32 {
    if supports_samples(adapter, COLOR_FORMAT, WANTED_SAMPLES)
        && supports_samples(adapter, DEPTH_FORMAT, WANTED_SAMPLES)
    {
        WANTED_SAMPLES
    } else {
        1
    }
}

/// The uniform block's buffer, its layout and the bind group that binds it at 0
/// for both stages.
fn globals(device: &wgpu::Device) -> (wgpu::Buffer, wgpu::BindGroupLayout, wgpu::BindGroup) {
    let uniform = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("view3d_globals"),
        contents: bytemuck::bytes_of(&Globals::zeroed()),
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
    });
    let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("view3d_globals_layout"),
        entries: &[wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::VERTEX | wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: std::num::NonZeroU64::new(std::mem::size_of::<Globals>() as u64),
            },
            count: None,
        }],
    });
    let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("view3d_globals"),
        layout: &layout,
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: uniform.as_entire_binding(),
        }],
    });
    (uniform, layout, bind_group)
}

/// The two pipelines' shared parts: the shader and the layout over the globals.
struct PipelineParts<'a> {
    device: &'a wgpu::Device,
    shader: wgpu::ShaderModule,
    layout: wgpu::PipelineLayout,
    sample_count: u32,
}

impl<'a> PipelineParts<'a> {
    fn new(
        device: &'a wgpu::Device,
        globals_layout: &wgpu::BindGroupLayout,
        sample_count: u32,
    ) -> Self {
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("view3d_shader"),
            source: wgpu::ShaderSource::Wgsl(include_str!("shader.wgsl").into()),
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("view3d_layout"),
            bind_group_layouts: &[Some(globals_layout)],
            immediate_size: 0,
        });
        Self {
            device,
            shader,
            layout,
            sample_count,
        }
    }

    /// A pipeline drawing `topology` with depth test and write, into the
    /// offscreen formats at the view's sample count.
    fn pipeline(&self, label: &str, topology: wgpu::PrimitiveTopology) -> wgpu::RenderPipeline {
        self.device
            .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(&self.layout),
                vertex: wgpu::VertexState {
                    module: &self.shader,
                    entry_point: Some("vs_main"),
                    buffers: &[Some(wgpu::VertexBufferLayout {
                        array_stride: std::mem::size_of::<Vertex>() as u64,
                        step_mode: wgpu::VertexStepMode::Vertex,
                        attributes: &wgpu::vertex_attr_array![
                            0 => Float32x3, 1 => Float32x4, 2 => Float32x2
                        ],
                    })],
                    compilation_options: Default::default(),
                },
                primitive: wgpu::PrimitiveState {
                    topology,
                    cull_mode: None,
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(true),
                    depth_compare: Some(wgpu::CompareFunction::LessEqual),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: wgpu::MultisampleState {
                    count: self.sample_count,
                    mask: !0,
                    alpha_to_coverage_enabled: false,
                },
                fragment: Some(wgpu::FragmentState {
                    module: &self.shader,
                    entry_point: Some("fs_main"),
                    targets: &[Some(wgpu::ColorTargetState {
                        format: COLOR_FORMAT,
                        blend: None,
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                    compilation_options: Default::default(),
                }),
                multiview_mask: None,
                cache: None,
            })
    }
}

impl Gpu {
    /// The view's GPU side: the sample count, the globals, the two pipelines
    /// and empty vertex buffers; the offscreen target comes with the first size.
    pub fn new(render_state: &egui_wgpu::RenderState) -> Self {
        let device = &render_state.device;
        let sample_count = sample_count(&render_state.adapter);
        let (uniform, globals_layout, bind_group) = globals(device);
        let parts = PipelineParts::new(device, &globals_layout, sample_count);
        let line_pipeline = parts.pipeline("view3d_lines", wgpu::PrimitiveTopology::LineList);
        let triangle_pipeline =
            parts.pipeline("view3d_triangles", wgpu::PrimitiveTopology::TriangleList);
        Self {
            render_state: render_state.clone(),
            line_pipeline,
            triangle_pipeline,
            uniform,
            bind_group,
            sample_count,
            lines: VertexBuffer::new(device, "view3d_lines"),
            triangles: VertexBuffer::new(device, "view3d_triangles"),
            target: None,
            texture_id: None,
        }
    }

    /// Largest offscreen side the device allows (2048 on WebGL2 downlevel limits).
    pub fn max_side(&self) -> u32 {
        self.render_state.device.limits().max_texture_dimension_2d
    }

    /// Makes the offscreen target `size` pixels and returns the egui texture showing it.
    /// Textures are recreated (and the egui texture re-pointed) only when the size changes.
    pub fn ensure_target(&mut self, size: [u32; 2]) -> egui::TextureId {
        let size = size.map(|s| s.clamp(1, self.max_side()));
        if let (Some(t), Some(id)) = (&self.target, self.texture_id)
            && t.size == size
        {
            return id;
        }
        let device = &self.render_state.device;
        let extent = wgpu::Extent3d {
            width: size[0],
            height: size[1],
            depth_or_array_layers: 1,
        };
        let texture = |label, format, samples, usage| {
            device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size: extent,
                    mip_level_count: 1,
                    sample_count: samples,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage,
                    view_formats: &[],
                })
                .create_view(&wgpu::TextureViewDescriptor::default())
        };
        let shown = texture(
            "view3d_color",
            COLOR_FORMAT,
            1,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
        );
        let depth = texture(
            "view3d_depth",
            DEPTH_FORMAT,
            self.sample_count,
            wgpu::TextureUsages::RENDER_ATTACHMENT,
        );
        let (color, resolve) = if self.sample_count > 1 {
            let msaa = texture(
                "view3d_color_msaa",
                COLOR_FORMAT,
                self.sample_count,
                wgpu::TextureUsages::RENDER_ATTACHMENT,
            );
            (msaa, Some(shown.clone()))
        } else {
            (shown.clone(), None)
        };
        let mut renderer = self.render_state.renderer.write();
        // Nearest: the texture is drawn 1:1 with screen pixels, filtering would only blur.
        let filter = wgpu::FilterMode::Nearest;
        let id = match self.texture_id {
            Some(id) => {
                renderer.update_egui_texture_from_wgpu_texture(device, &shown, filter, id);
                id
            }
            None => renderer.register_native_texture(device, &shown, filter),
        };
        self.texture_id = Some(id);
        self.target = Some(Target {
            size,
            color,
            resolve,
            depth,
        });
        id
    }

    pub fn write_globals(&self, globals: &Globals) {
        self.render_state
            .queue
            .write_buffer(&self.uniform, 0, bytemuck::bytes_of(globals));
    }

    pub fn upload_lines(&mut self, vertices: &[Vertex]) {
        let rs = &self.render_state;
        self.lines.upload(&rs.device, &rs.queue, vertices);
    }

    pub fn upload_triangles(&mut self, vertices: &[Vertex]) {
        let rs = &self.render_state;
        self.triangles.upload(&rs.device, &rs.queue, vertices);
    }
}

impl Drop for Gpu {
    fn drop(&mut self) {
        if let Some(id) = self.texture_id.take() {
            self.render_state.renderer.write().free_texture(&id);
        }
    }
}
