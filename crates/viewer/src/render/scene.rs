//! The GPU side of the scene: pipelines (lit meshes and line lists, WGSL in `shaders/`), the meshes uploaded once,
//! MSAA and depth targets sized to the output, and per-frame uploads of transforms, arrows and the trail.

use wgpu::util::DeviceExt;

use super::frame::{Frame, LineVertex, MeshKind};
use dorsal_core::model::hull::MyringHull;
use dorsal_outputs::mesh::{self, Mesh};

/// Multisampling of the 3D scene on a GPU. The CPU driver (llvmpipe) draws without it: resolving a 4× target
/// there costs more than the rest of the scene (docs/performance.md).
pub const MSAA_SAMPLES: u32 = 4;

/// Background colour (linear): deep water.
pub const BACKGROUND: wgpu::Color = wgpu::Color {
    r: 0.006,
    g: 0.03,
    b: 0.06,
    a: 1.0,
};

/// The background as a target of `format` takes it: linear for an sRGB target (which encodes it), encoded for a
/// plain one.
pub fn clear_color(format: wgpu::TextureFormat) -> wgpu::Color {
    if format.is_srgb() {
        return BACKGROUND;
    }
    let encode = |c: f64| {
        if c <= 0.0031308 {
            12.92 * c
        } else {
            1.055 * c.powf(1.0 / 2.4) - 0.055
        }
    };
    wgpu::Color {
        r: encode(BACKGROUND.r),
        g: encode(BACKGROUND.g),
        b: encode(BACKGROUND.b),
        a: BACKGROUND.a,
    }
}

const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Globals {
    clip_from_world: [[f32; 4]; 4],
    camera_position: [f32; 4],
    light_direction: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct ObjectUniform {
    world_from_local: [[f32; 4]; 4],
    color: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct MeshVertex {
    position: [f32; 3],
    normal: [f32; 3],
}

struct GpuMesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
    /// The corners of its bounding box (local coordinates).
    bounds: [glam::Vec3; 2],
}

/// The pixels ([x0, y0, x1, y1], px, with a margin of 2 px) that a box (`bounds`, its corners in local coordinates)
/// placed by `clip_from_local` can reach in `viewport` ([x, y, width, height] px): the bounds of its corners'
/// projections; None where a corner is behind the camera (then anywhere).
fn screen_rect(bounds: [glam::Vec3; 2], clip_from_local: glam::Mat4, viewport: [f32; 4]) -> Option<[f32; 4]> {
    let [lo, hi] = bounds;
    let [x, y, w, h] = viewport;
    let mut rect = [f32::INFINITY, f32::INFINITY, f32::NEG_INFINITY, f32::NEG_INFINITY];
    for corner in 0..8 {
        let p = glam::Vec3::new(
            if corner & 1 == 0 { lo.x } else { hi.x },
            if corner & 2 == 0 { lo.y } else { hi.y },
            if corner & 4 == 0 { lo.z } else { hi.z },
        );
        let clip = clip_from_local * p.extend(1.0);
        if clip.w <= 1e-6 {
            return None;
        }
        let (sx, sy) = (
            x + (clip.x / clip.w * 0.5 + 0.5) * w,
            y + (0.5 - clip.y / clip.w * 0.5) * h,
        );
        rect = [rect[0].min(sx), rect[1].min(sy), rect[2].max(sx), rect[3].max(sy)];
    }
    Some([rect[0] - 2.0, rect[1] - 2.0, rect[2] + 2.0, rect[3] + 2.0])
}

impl GpuMesh {
    fn upload(device: &wgpu::Device, mesh: &Mesh, label: &str) -> Self {
        let vertices: Vec<MeshVertex> = mesh
            .positions
            .iter()
            .zip(&mesh.normals)
            .map(|(&position, &normal)| MeshVertex { position, normal })
            .collect();
        let indices: Vec<u32> = mesh.triangles.iter().flatten().copied().collect();
        let bounds = mesh.positions.iter().fold(
            [glam::Vec3::splat(f32::INFINITY), glam::Vec3::splat(f32::NEG_INFINITY)],
            |[lo, hi], &p| [lo.min(p.into()), hi.max(p.into())],
        );
        Self {
            bounds,
            vertices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents: bytemuck::cast_slice(&vertices),
                usage: wgpu::BufferUsages::VERTEX,
            }),
            indices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents: bytemuck::cast_slice(&indices),
                usage: wgpu::BufferUsages::INDEX,
            }),
            index_count: indices.len() as u32,
        }
    }

    /// The pixels the mesh can reach, placed by `clip_from_local`, in `viewport` (see [`screen_rect`]).
    fn screen_rect(&self, clip_from_local: glam::Mat4, viewport: [f32; 4]) -> Option<[f32; 4]> {
        screen_rect(self.bounds, clip_from_local, viewport)
    }
}

struct Targets {
    size: (u32, u32),
    /// The multisampled colour target (None without MSAA).
    color: Option<wgpu::TextureView>,
    depth: wgpu::TextureView,
}

/// The scene renderer for one output format.
pub struct SceneRenderer {
    format: wgpu::TextureFormat,
    samples: u32,
    mesh_pipeline: wgpu::RenderPipeline,
    line_pipeline: wgpu::RenderPipeline,
    /// The background over the viewport, for a pass that keeps the pixels outside it.
    background_pipeline: wgpu::RenderPipeline,
    globals: wgpu::Buffer,
    globals_group: wgpu::BindGroup,
    object_layout: wgpu::BindGroupLayout,
    objects: wgpu::Buffer,
    objects_group: wgpu::BindGroup,
    object_capacity: usize,
    object_stride: u64,
    lines: wgpu::Buffer,
    line_capacity: usize,
    hull: GpuMesh,
    fin: GpuMesh,
    arrow: GpuMesh,
    targets: Option<Targets>,
}

fn uniform_layout(device: &wgpu::Device, dynamic: bool, size: u64) -> wgpu::BindGroupLayout {
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("uniforms"),
        entries: &[wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: dynamic,
                min_binding_size: wgpu::BufferSize::new(size),
            },
            count: None,
        }],
    })
}

/// What differs between the scene's two pipelines.
struct PipelineSpec<'a> {
    label: &'a str,
    source: &'a str,
    layouts: &'a [Option<&'a wgpu::BindGroupLayout>],
    vertex_stride: u64,
    attributes: &'a [wgpu::VertexAttribute],
    topology: wgpu::PrimitiveTopology,
}

/// The scene's depth state: its depth format, written or not, compared by `compare`.
fn depth_state(write: bool, compare: wgpu::CompareFunction) -> wgpu::DepthStencilState {
    wgpu::DepthStencilState {
        format: DEPTH_FORMAT,
        depth_write_enabled: Some(write),
        depth_compare: Some(compare),
        stencil: wgpu::StencilState::default(),
        bias: wgpu::DepthBiasState::default(),
    }
}

/// `samples` samples a pixel, every sample covered.
fn multisample(samples: u32) -> wgpu::MultisampleState {
    wgpu::MultisampleState {
        count: samples,
        ..Default::default()
    }
}

/// A depth-tested, multisampled, alpha-blended pipeline with entry points `vs_main` / `fs_main`.
fn pipeline(
    device: &wgpu::Device,
    format: wgpu::TextureFormat,
    samples: u32,
    spec: PipelineSpec,
) -> wgpu::RenderPipeline {
    let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(spec.label),
        source: wgpu::ShaderSource::Wgsl(spec.source.into()),
    });
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(spec.label),
        bind_group_layouts: spec.layouts,
        immediate_size: 0,
    });
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(spec.label),
        layout: Some(&layout),
        vertex: wgpu::VertexState {
            module: &shader,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers: &[Some(wgpu::VertexBufferLayout {
                array_stride: spec.vertex_stride,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: spec.attributes,
            })],
        },
        fragment: Some(wgpu::FragmentState {
            module: &shader,
            // An sRGB target encodes the linear colour itself; a plain one gets it encoded by the shader.
            entry_point: Some(if format.is_srgb() { "fs_main" } else { "fs_gamma" }),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format,
                blend: Some(wgpu::BlendState::ALPHA_BLENDING),
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        // No culling: the fin plates are seen from both sides.
        primitive: wgpu::PrimitiveState {
            topology: spec.topology,
            cull_mode: None,
            ..Default::default()
        },
        depth_stencil: Some(depth_state(true, wgpu::CompareFunction::Less)),
        multisample: multisample(samples),
        multiview_mask: None,
        cache: None,
    })
}

/// Which pixels of its target the scene pass writes.
#[derive(Debug, Clone, Copy)]
pub enum Coverage<'a> {
    /// All of them: the target is cleared, then the scene drawn in its viewport.
    Whole,
    /// Those of `rects_px` ([x, y, width, height] px, disjoint, within the viewport): each painted with the
    /// background, then the scene drawn in it (each object only where its projected bounds reach); the rest of the
    /// target is kept, as a texture holds it (`load`, the target loaded) or, for the WebGL2 surface, left as the GL
    /// texture holds it without a load: wgpu takes each frame's surface texture for a new one and would clear it
    /// on a load. Single-sampled scenes only.
    Pieces {
        /// The rectangles written.
        rects_px: &'a [[u32; 4]],
        /// Whether the target is loaded (else its memory is left as it is).
        load: bool,
    },
}

/// The pipeline that paints the background colour (as a target of `format` takes it) over the viewport, behind
/// everything (`shaders/background.wgsl`): the clear of a pass that keeps the pixels outside its viewport.
fn background_pipeline(device: &wgpu::Device, format: wgpu::TextureFormat, samples: u32) -> wgpu::RenderPipeline {
    let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("background"),
        source: wgpu::ShaderSource::Wgsl(include_str!("../../../../shaders/background.wgsl").into()),
    });
    let c = clear_color(format);
    let constants = [("red", c.r), ("green", c.g), ("blue", c.b)];
    let options = wgpu::PipelineCompilationOptions {
        constants: &constants,
        ..Default::default()
    };
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("background"),
        layout: None,
        vertex: wgpu::VertexState {
            module: &shader,
            entry_point: Some("vs_main"),
            compilation_options: options.clone(),
            buffers: &[],
        },
        fragment: Some(wgpu::FragmentState {
            module: &shader,
            entry_point: Some("fs_main"),
            compilation_options: options,
            targets: &[Some(wgpu::ColorTargetState {
                format,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        primitive: wgpu::PrimitiveState::default(),
        // Behind everything: it neither writes depth nor tests it (the depth is cleared to the far plane).
        depth_stencil: Some(depth_state(false, wgpu::CompareFunction::Always)),
        multisample: multisample(samples),
        multiview_mask: None,
        cache: None,
    })
}

impl SceneRenderer {
    /// Builds the pipelines for targets (or views) of `format` (an sRGB one encodes the shaders' linear colour; for a
    /// plain one the shaders encode it), multisampled `samples` times (1 or [`MSAA_SAMPLES`]), and uploads the
    /// meshes (hull of `hull`, unit fin, unit arrow) once.
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat, hull: &MyringHull, samples: u32) -> Self {
        let globals_layout = uniform_layout(device, false, std::mem::size_of::<Globals>() as u64);
        let object_layout = uniform_layout(device, true, std::mem::size_of::<ObjectUniform>() as u64);
        let mesh_pipeline = pipeline(
            device,
            format,
            samples,
            PipelineSpec {
                label: "mesh",
                source: include_str!("../../../../shaders/mesh.wgsl"),
                layouts: &[Some(&globals_layout), Some(&object_layout)],
                vertex_stride: std::mem::size_of::<MeshVertex>() as u64,
                attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3],
                topology: wgpu::PrimitiveTopology::TriangleList,
            },
        );
        let line_pipeline = pipeline(
            device,
            format,
            samples,
            PipelineSpec {
                label: "lines",
                source: include_str!("../../../../shaders/lines.wgsl"),
                layouts: &[Some(&globals_layout)],
                vertex_stride: std::mem::size_of::<LineVertex>() as u64,
                attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x4],
                topology: wgpu::PrimitiveTopology::LineList,
            },
        );
        let globals = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("globals"),
            size: std::mem::size_of::<Globals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let globals_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("globals"),
            layout: &globals_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: globals.as_entire_binding(),
            }],
        });
        let alignment = device.limits().min_uniform_buffer_offset_alignment as u64;
        let object_stride = (std::mem::size_of::<ObjectUniform>() as u64).div_ceil(alignment) * alignment;
        let object_capacity = 32;
        let (objects, objects_group) = Self::object_buffer(device, &object_layout, object_capacity, object_stride);
        let line_capacity = 4096;
        let lines = Self::line_buffer(device, line_capacity);
        Self {
            format,
            samples,
            mesh_pipeline,
            line_pipeline,
            background_pipeline: background_pipeline(device, format, samples),
            globals,
            globals_group,
            object_layout,
            objects,
            objects_group,
            object_capacity,
            object_stride,
            lines,
            line_capacity,
            hull: GpuMesh::upload(device, &mesh::hull(hull), "hull"),
            fin: GpuMesh::upload(device, &mesh::fin_plate(1.0, 1.0), "fin"),
            arrow: GpuMesh::upload(device, &mesh::arrow(), "arrow"),
            targets: None,
        }
    }

    /// Replaces the hull mesh (a different vehicle file).
    pub fn set_hull(&mut self, device: &wgpu::Device, hull: &MyringHull) {
        self.hull = GpuMesh::upload(device, &mesh::hull(hull), "hull");
    }

    fn object_buffer(
        device: &wgpu::Device,
        layout: &wgpu::BindGroupLayout,
        capacity: usize,
        stride: u64,
    ) -> (wgpu::Buffer, wgpu::BindGroup) {
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("objects"),
            size: capacity as u64 * stride,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("objects"),
            layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &buffer,
                    offset: 0,
                    size: wgpu::BufferSize::new(std::mem::size_of::<ObjectUniform>() as u64),
                }),
            }],
        });
        (buffer, group)
    }

    fn line_buffer(device: &wgpu::Device, capacity: usize) -> wgpu::Buffer {
        device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("lines"),
            size: (capacity * std::mem::size_of::<LineVertex>()) as u64,
            usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        })
    }

    fn ensure_targets(&mut self, device: &wgpu::Device, size: (u32, u32)) {
        if self.targets.as_ref().is_some_and(|t| t.size == size) {
            return;
        }
        let make = |format, label| {
            device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size: wgpu::Extent3d {
                        width: size.0,
                        height: size.1,
                        depth_or_array_layers: 1,
                    },
                    mip_level_count: 1,
                    sample_count: self.samples,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                    view_formats: &[],
                })
                .create_view(&Default::default())
        };
        self.targets = Some(Targets {
            size,
            color: (self.samples > 1).then(|| make(self.format, "msaa colour")),
            depth: make(DEPTH_FORMAT, "depth"),
        });
    }

    /// Whether the scene is multisampled (a pass that keeps pixels of its target must not be: the resolve writes
    /// the whole target).
    pub fn multisampled(&self) -> bool {
        self.samples > 1
    }

    /// Draws `frame` into `target` (size in pixels, non-zero), confined to `viewport` ([x, y, width, height] in
    /// pixels) when given; `coverage` says which of the target's pixels it writes.
    #[allow(clippy::too_many_arguments)]
    pub fn render(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        size: (u32, u32),
        viewport: Option<[f32; 4]>,
        coverage: Coverage,
        frame: &Frame,
    ) {
        let pieces = match coverage {
            Coverage::Whole => None,
            Coverage::Pieces { rects_px, .. } => Some(rects_px),
        };
        assert!(
            pieces.is_none() || !self.multisampled(),
            "a multisampled scene's resolve writes the whole target: it cannot keep any of its pixels"
        );
        self.ensure_targets(device, size);
        self.upload(device, queue, frame);

        let targets = self.targets.as_ref().expect("targets were just ensured");
        // Multisampled: draw into the MSAA target and resolve into `target`; else draw into `target` itself.
        let (view, resolve_target, store) = match &targets.color {
            Some(msaa) => (msaa, Some(target), wgpu::StoreOp::Discard),
            None => (target, None, wgpu::StoreOp::Store),
        };
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("scene"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target,
                ops: wgpu::Operations {
                    load: match coverage {
                        Coverage::Whole => wgpu::LoadOp::Clear(clear_color(self.format)),
                        Coverage::Pieces { load: true, .. } => wgpu::LoadOp::Load,
                        // SAFETY: only for the WebGL2 surface (see `Coverage::Pieces`), one GL texture that keeps
                        // what the last frame wrote into every pixel outside the pieces (WebGL zero-fills it when it
                        // is made): no memory is read that was not written, and the pieces are written whole.
                        Coverage::Pieces { load: false, .. } => {
                            wgpu::LoadOp::DontCare(unsafe { wgpu::LoadOpDontCare::enabled() })
                        }
                    },
                    store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &targets.depth,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        let [x, y, w, h] = viewport.unwrap_or([0.0, 0.0, size.0 as f32, size.1 as f32]);
        let Some(pieces) = pieces else {
            pass.set_viewport(x, y, w, h, 0.0, 1.0);
            self.draw(&mut pass, frame, None, &[]);
            return;
        };
        self.draw_pieces(&mut pass, frame, pieces, [x, y, w, h], size);
    }

    /// Writes the frame's camera and light, its objects' transforms and colours, and its lines into their buffers
    /// (grown to a power of two where the frame has more).
    fn upload(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, frame: &Frame) {
        let globals = Globals {
            clip_from_world: frame.clip_from_world.to_cols_array_2d(),
            camera_position: frame.camera_m.extend(1.0).to_array(),
            light_direction: [0.3, 0.2, 1.0, 0.0],
        };
        queue.write_buffer(&self.globals, 0, bytemuck::bytes_of(&globals));
        if frame.objects.len() > self.object_capacity {
            self.object_capacity = frame.objects.len().next_power_of_two();
            (self.objects, self.objects_group) =
                Self::object_buffer(device, &self.object_layout, self.object_capacity, self.object_stride);
        }
        let mut bytes = vec![0u8; frame.objects.len() * self.object_stride as usize];
        for (i, o) in frame.objects.iter().enumerate() {
            let u = ObjectUniform {
                world_from_local: o.world_from_local.to_cols_array_2d(),
                color: o.color,
            };
            let start = i * self.object_stride as usize;
            bytes[start..start + std::mem::size_of::<ObjectUniform>()].copy_from_slice(bytemuck::bytes_of(&u));
        }
        queue.write_buffer(&self.objects, 0, &bytes);
        if frame.lines.len() > self.line_capacity {
            self.line_capacity = frame.lines.len().next_power_of_two();
            self.lines = Self::line_buffer(device, self.line_capacity);
        }
        queue.write_buffer(&self.lines, 0, bytemuck::cast_slice(&frame.lines));
    }

    /// Draws the frame in each piece (px) of the target only: the background over the whole piece, then the objects
    /// that reach it, in `viewport` (px: x, y, width, height) of a target of `size`.
    fn draw_pieces(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        frame: &Frame,
        pieces: &[[u32; 4]],
        viewport: [f32; 4],
        size: (u32, u32),
    ) {
        let [x, y, w, h] = viewport;
        // Where each object can appear (px), so that a piece draws only the objects that reach it.
        let reach: Vec<Option<[f32; 4]>> = frame
            .objects
            .iter()
            .map(|o| {
                self.mesh(o.mesh)
                    .screen_rect(frame.clip_from_world * o.world_from_local, [x, y, w, h])
            })
            .collect();
        for &piece in pieces {
            let [px, py, pw, ph] = piece;
            pass.set_scissor_rect(px, py, pw, ph);
            // The background over the whole piece (not only the viewport's pixels): every pixel written.
            pass.set_viewport(0.0, 0.0, size.0 as f32, size.1 as f32, 0.0, 1.0);
            pass.set_pipeline(&self.background_pipeline);
            pass.draw(0..3, 0..1);
            pass.set_viewport(x, y, w, h, 0.0, 1.0);
            self.draw(pass, frame, Some(piece), &reach);
        }
    }

    /// The uploaded mesh of a kind.
    fn mesh(&self, kind: MeshKind) -> &GpuMesh {
        match kind {
            MeshKind::Hull => &self.hull,
            MeshKind::Fin => &self.fin,
            MeshKind::Arrow => &self.arrow,
        }
    }

    /// The scene's draws in a pass: the meshes, then the lines; within a piece (px) only the objects whose reach
    /// (px, from [`GpuMesh::screen_rect`]; None: anywhere) meets it.
    fn draw(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        frame: &Frame,
        piece: Option<[u32; 4]>,
        reach: &[Option<[f32; 4]>],
    ) {
        pass.set_pipeline(&self.mesh_pipeline);
        pass.set_bind_group(0, &self.globals_group, &[]);
        for (i, o) in frame.objects.iter().enumerate() {
            if let Some([px, py, pw, ph]) = piece {
                if let Some(&Some([x0, y0, x1, y1])) = reach.get(i) {
                    let outside = x1 < px as f32 || x0 > (px + pw) as f32 || y1 < py as f32 || y0 > (py + ph) as f32;
                    if outside {
                        continue;
                    }
                }
            }
            let mesh = self.mesh(o.mesh);
            pass.set_bind_group(1, &self.objects_group, &[(i as u64 * self.object_stride) as u32]);
            pass.set_vertex_buffer(0, mesh.vertices.slice(..));
            pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..mesh.index_count, 0, 0..1);
        }
        if !frame.lines.is_empty() {
            pass.set_pipeline(&self.line_pipeline);
            pass.set_bind_group(0, &self.globals_group, &[]);
            pass.set_vertex_buffer(
                0,
                self.lines
                    .slice(..(frame.lines.len() * std::mem::size_of::<LineVertex>()) as u64),
            );
            pass.draw(0..frame.lines.len() as u32, 0..1);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_box_projects_inside_its_screen_rect() {
        let bounds = [glam::Vec3::new(-0.8, -0.1, -0.1), glam::Vec3::new(0.9, 0.1, 0.1)];
        let clip_from_world = glam::camera::rh::proj::directx::perspective(0.8, 1.6, 0.1, 100.0)
            * glam::camera::rh::view::look_at_mat4(glam::Vec3::new(2.0, 3.0, -1.5), glam::Vec3::ZERO, glam::Vec3::Z);
        let world_from_local = glam::Mat4::from_rotation_z(0.7) * glam::Mat4::from_translation(glam::Vec3::X * 0.3);
        let clip_from_local = clip_from_world * world_from_local;
        let viewport = [10.0, 20.0, 900.0, 500.0];
        let [x0, y0, x1, y1] = screen_rect(bounds, clip_from_local, viewport).expect("in front of the camera");
        assert!(
            x1 - x0 > 20.0 && x1 - x0 < 900.0 && y1 - y0 > 5.0,
            "{:?}",
            [x0, y0, x1, y1]
        );
        // Points inside the box, projected as the rasteriser does, land inside the rectangle.
        for i in 0..=10 {
            for j in 0..=10 {
                let t = glam::Vec3::new(i as f32 / 10.0, j as f32 / 10.0, ((i * j) % 11) as f32 / 10.0);
                let p = clip_from_local * (bounds[0] + (bounds[1] - bounds[0]) * t).extend(1.0);
                let (sx, sy) = (
                    viewport[0] + (p.x / p.w * 0.5 + 0.5) * viewport[2],
                    viewport[1] + (0.5 - p.y / p.w * 0.5) * viewport[3],
                );
                assert!(sx >= x0 && sx <= x1 && sy >= y0 && sy <= y1, "({sx}, {sy}) outside");
            }
        }
        // A box behind the camera may be anywhere.
        let behind = glam::Mat4::from_translation(glam::Vec3::new(6.0, 9.0, -4.5));
        assert_eq!(screen_rect(bounds, clip_from_world * behind, viewport), None);
    }
}
