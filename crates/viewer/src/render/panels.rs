//! The renderer of the egui panels: tessellated egui meshes drawn with one small pipeline into a non-sRGB view of
//! the target. egui-wgpu's renderer carries a software texture-filtering path in its fragment shader that the CPU
//! driver (llvmpipe) executes for every pixel: one full-screen panel rectangle cost 69 ms there, against 6 ms for
//! this shader (docs/performance.md). Paint callbacks are not supported (the lab's panels use none).

use std::collections::HashMap;

/// The uniform: the screen size in points.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Screen {
    size_points: [f32; 2],
    _pad: [f32; 2],
}

/// One egui texture on the GPU.
struct PanelTexture {
    texture: wgpu::Texture,
    group: wgpu::BindGroup,
}

/// Draws egui's clipped primitives.
pub struct PanelRenderer {
    pipeline: wgpu::RenderPipeline,
    screen: wgpu::Buffer,
    screen_group: wgpu::BindGroup,
    texture_layout: wgpu::BindGroupLayout,
    textures: HashMap<egui::TextureId, PanelTexture>,
    /// The frame's vertices and indices: kept from frame to frame, grown when a frame needs more, and written
    /// through the queue (a buffer made mapped each frame is what a browser's WebGPU runs out of).
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
}

/// What one frame draws, per primitive (the vertices and indices are in the renderer's buffers until the next
/// [`PanelRenderer::prepare`]).
pub struct PanelBatch {
    draws: Vec<Draw>,
}

/// One primitive's draw.
struct Draw {
    /// Its index among the frame's primitives.
    job: usize,
    /// Its clip rectangle (px).
    scissor: [u32; 4],
    /// Its indices in the index buffer.
    range: std::ops::Range<u32>,
    texture: egui::TextureId,
}

/// Where a frame is redrawn: `regions` ([x, y, width, height] px, disjoint), with the frame's chunks (from
/// [`panel_chunks`]), so that a region is drawn with only the triangles that reach it.
pub struct Redraw<'a> {
    /// The regions redrawn.
    pub regions: &'a [[u32; 4]],
    /// The frame's chunks.
    pub chunks: &'a [PanelChunk],
}

/// Writes `bytes` (a whole number of 4-byte words: vertices are 20 bytes, indices 4) to the start of `buffer`, first
/// replacing it by one of the next power of two bytes when it is too small.
fn upload(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    buffer: &mut wgpu::Buffer,
    bytes: &[u8],
    label: &str,
    usage: wgpu::BufferUsages,
) {
    if bytes.len() as u64 > buffer.size() {
        *buffer = stream_buffer(device, label, usage, (bytes.len() as u64).next_power_of_two());
    }
    if !bytes.is_empty() {
        queue.write_buffer(buffer, 0, bytes);
    }
}

/// A vertex or index buffer of `bytes` (at least 4).
fn stream_buffer(device: &wgpu::Device, label: &str, usage: wgpu::BufferUsages, bytes: u64) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: bytes.max(4).next_multiple_of(wgpu::COPY_BUFFER_ALIGNMENT),
        usage: usage | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

/// The panels' bind group layouts: the screen's size (vertex uniform) and a texture with its sampler.
fn bind_group_layouts(device: &wgpu::Device) -> (wgpu::BindGroupLayout, wgpu::BindGroupLayout) {
    let screen_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("panels screen"),
        entries: &[wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::VERTEX,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        }],
    });
    let texture_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("panels texture"),
        entries: &[
            wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Float { filterable: true },
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
                count: None,
            },
            wgpu::BindGroupLayoutEntry {
                binding: 1,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                count: None,
            },
        ],
    });
    (screen_layout, texture_layout)
}

/// The panels' pipeline for targets of `format` (egui's vertices, premultiplied alpha, no culling).
fn pipeline(
    device: &wgpu::Device,
    format: wgpu::TextureFormat,
    screen_layout: &wgpu::BindGroupLayout,
    texture_layout: &wgpu::BindGroupLayout,
) -> wgpu::RenderPipeline {
    let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("panels"),
        source: wgpu::ShaderSource::Wgsl(include_str!("../../../../shaders/panels.wgsl").into()),
    });
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("panels"),
        bind_group_layouts: &[Some(screen_layout), Some(texture_layout)],
        immediate_size: 0,
    });
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("panels"),
        layout: Some(&layout),
        vertex: wgpu::VertexState {
            module: &shader,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers: &[Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<egui::epaint::Vertex>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &wgpu::vertex_attr_array![0 => Float32x2, 1 => Float32x2, 2 => Unorm8x4],
            })],
        },
        fragment: Some(wgpu::FragmentState {
            module: &shader,
            entry_point: Some(if format.is_srgb() { "fs_linear" } else { "fs_main" }),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format,
                blend: Some(wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING),
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        // egui's winding order is not consistent: no culling.
        primitive: wgpu::PrimitiveState::default(),
        depth_stencil: None,
        multisample: wgpu::MultisampleState::default(),
        multiview_mask: None,
        cache: None,
    })
}

impl PanelRenderer {
    /// A renderer for targets of `format`: a plain format gets egui's gamma-encoded colours as they are, an sRGB one
    /// (a WebGL2 canvas has no plain view) gets them decoded to linear, so that both show the same colours.
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat) -> Self {
        let (screen_layout, texture_layout) = bind_group_layouts(device);
        let pipeline = pipeline(device, format, &screen_layout, &texture_layout);
        let screen = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("panels screen"),
            size: std::mem::size_of::<Screen>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let screen_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("panels screen"),
            layout: &screen_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: screen.as_entire_binding(),
            }],
        });
        Self {
            pipeline,
            screen,
            screen_group,
            vertices: stream_buffer(device, "panel vertices", wgpu::BufferUsages::VERTEX, 1 << 20),
            indices: stream_buffer(device, "panel indices", wgpu::BufferUsages::INDEX, 1 << 19),
            texture_layout,
            textures: HashMap::new(),
        }
    }

    /// Applies one of egui's texture changes (a whole texture, or a patch of one).
    pub fn update_texture(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        id: egui::TextureId,
        delta: &egui::epaint::ImageDelta,
    ) {
        let egui::ImageData::Color(image) = &delta.image;
        let [w, h] = image.size;
        let size = wgpu::Extent3d {
            width: w as u32,
            height: h as u32,
            depth_or_array_layers: 1,
        };
        if delta.pos.is_none() {
            let texture = device.create_texture(&wgpu::TextureDescriptor {
                label: Some("panel texture"),
                size,
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: wgpu::TextureFormat::Rgba8Unorm,
                usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
                view_formats: &[],
            });
            let filter = |f: egui::TextureFilter| match f {
                egui::TextureFilter::Nearest => wgpu::FilterMode::Nearest,
                egui::TextureFilter::Linear => wgpu::FilterMode::Linear,
            };
            let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
                label: Some("panel texture"),
                mag_filter: filter(delta.options.magnification),
                min_filter: filter(delta.options.minification),
                ..Default::default()
            });
            let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("panel texture"),
                layout: &self.texture_layout,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: wgpu::BindingResource::TextureView(&texture.create_view(&Default::default())),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: wgpu::BindingResource::Sampler(&sampler),
                    },
                ],
            });
            self.textures.insert(id, PanelTexture { texture, group });
        }
        let Some(target) = self.textures.get(&id) else { return };
        let [x, y] = delta.pos.unwrap_or([0, 0]);
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &target.texture,
                mip_level: 0,
                origin: wgpu::Origin3d {
                    x: x as u32,
                    y: y as u32,
                    z: 0,
                },
                aspect: wgpu::TextureAspect::All,
            },
            bytemuck::cast_slice(&image.pixels),
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(4 * w as u32),
                rows_per_image: Some(h as u32),
            },
            size,
        );
    }

    /// Forgets a texture egui freed.
    pub fn free_texture(&mut self, id: &egui::TextureId) {
        self.textures.remove(id);
    }

    /// Uploads a frame's primitives (`pixels_per_point`, a target of `size_px`) into one vertex and one index
    /// buffer.
    pub fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        jobs: &[egui::ClippedPrimitive],
        pixels_per_point: f32,
        size_px: (u32, u32),
    ) -> PanelBatch {
        let screen = Screen {
            size_points: [size_px.0 as f32 / pixels_per_point, size_px.1 as f32 / pixels_per_point],
            _pad: [0.0; 2],
        };
        queue.write_buffer(&self.screen, 0, bytemuck::bytes_of(&screen));
        let mut vertices: Vec<egui::epaint::Vertex> = Vec::new();
        let mut indices: Vec<u32> = Vec::new();
        let mut draws = Vec::new();
        for (index, job) in jobs.iter().enumerate() {
            let egui::epaint::Primitive::Mesh(mesh) = &job.primitive else {
                continue;
            };
            let clip = job.clip_rect;
            let to_px = |v: f32, max: u32| ((v * pixels_per_point).round().max(0.0) as u32).min(max);
            let (x0, y0) = (to_px(clip.min.x, size_px.0), to_px(clip.min.y, size_px.1));
            let (x1, y1) = (to_px(clip.max.x, size_px.0), to_px(clip.max.y, size_px.1));
            if x1 <= x0 || y1 <= y0 || mesh.indices.is_empty() {
                continue;
            }
            let first = indices.len() as u32;
            // The vertex offset is in the indices: WebGL2 has no base vertex.
            let base = vertices.len() as u32;
            vertices.extend_from_slice(&mesh.vertices);
            indices.extend(mesh.indices.iter().map(|i| i + base));
            draws.push(Draw {
                job: index,
                scissor: [x0, y0, x1 - x0, y1 - y0],
                range: first..indices.len() as u32,
                texture: mesh.texture_id,
            });
        }
        upload(
            device,
            queue,
            &mut self.vertices,
            bytemuck::cast_slice(&vertices),
            "panel vertices",
            wgpu::BufferUsages::VERTEX,
        );
        upload(
            device,
            queue,
            &mut self.indices,
            bytemuck::cast_slice(&indices),
            "panel indices",
            wgpu::BufferUsages::INDEX,
        );
        PanelBatch { draws }
    }

    /// Draws a prepared frame into `pass`: everything (`redraw` None), or only within its regions, each with the
    /// chunks of triangles that reach it, clipped to it, in egui's order.
    pub fn render(&self, pass: &mut wgpu::RenderPass<'_>, batch: &PanelBatch, redraw: Option<&Redraw>) {
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.screen_group, &[]);
        pass.set_vertex_buffer(0, self.vertices.slice(..));
        pass.set_index_buffer(self.indices.slice(..), wgpu::IndexFormat::Uint32);
        let mut draw = |scissor: [u32; 4], texture: &egui::TextureId, range: std::ops::Range<u32>| {
            if let Some(t) = self.textures.get(texture) {
                let [x, y, w, h] = scissor;
                pass.set_scissor_rect(x, y, w, h);
                pass.set_bind_group(1, &t.group, &[]);
                pass.draw_indexed(range, 0, 0..1);
            }
        };
        let Some(redraw) = redraw else {
            for d in &batch.draws {
                draw(d.scissor, &d.texture, d.range.clone());
            }
            return;
        };
        for region in redraw.regions {
            // The chunks are in the primitives' order, as the draws are.
            let mut chunks = redraw.chunks.iter().peekable();
            for d in &batch.draws {
                let Some(scissor) = intersect(d.scissor, *region) else {
                    continue;
                };
                while chunks.next_if(|c| c.job < d.job).is_some() {}
                // Consecutive chunks that reach the region drawn as one range.
                let mut run: Option<std::ops::Range<u32>> = None;
                while let Some(c) = chunks.next_if(|c| c.job == d.job) {
                    let range = d.range.start + c.indices.start..d.range.start + c.indices.end;
                    match (intersect(c.key.region_px, *region).is_some(), run.as_mut()) {
                        (true, Some(r)) if r.end == range.start => r.end = range.end,
                        (true, _) => {
                            if let Some(r) = run.replace(range) {
                                draw(scissor, &d.texture, r);
                            }
                        }
                        (false, _) => {
                            if let Some(r) = run.take() {
                                draw(scissor, &d.texture, r);
                            }
                        }
                    }
                }
                if let Some(r) = run {
                    draw(scissor, &d.texture, r);
                }
            }
        }
    }
}

/// The overlap of two rectangles [x, y, width, height] (px), if they overlap.
pub fn intersect(a: [u32; 4], b: [u32; 4]) -> Option<[u32; 4]> {
    let (x0, y0) = (a[0].max(b[0]), a[1].max(b[1]));
    let x1 = a[0].saturating_add(a[2]).min(b[0].saturating_add(b[2]));
    let y1 = a[1].saturating_add(a[3]).min(b[1].saturating_add(b[3]));
    (x1 > x0 && y1 > y0).then(|| [x0, y0, x1 - x0, y1 - y0])
}

/// What a chunk of a primitive's triangles looks like, to tell frame to frame which parts of the panels changed:
/// where it draws (its triangles' bounds within their clip rectangle, px) and a hash of its clip, texture and
/// triangles.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ChunkKey {
    /// [x, y, width, height] (px).
    pub region_px: [u32; 4],
    /// The hash of its clip rectangle, texture and triangles.
    pub hash: u64,
}

/// A run of consecutive triangles of one primitive: the unit in which two frames' panels are compared and in
/// which a region is redrawn. A primitive is all that egui draws under one clip rectangle with one texture (a whole
/// side panel); cut into chunks, one changed number marks its own few glyphs as changed, not the panel.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PanelChunk {
    /// What it looks like.
    pub key: ChunkKey,
    /// Its primitive's index among the frame's.
    job: usize,
    /// Its indices among its primitive's.
    indices: std::ops::Range<u32>,
}

/// The most triangles in a chunk.
const CHUNK_TRIANGLES: usize = 64;

/// One step of the chunks' hash (a multiply-xorshift mix of a 64-bit word into the state).
fn mix(state: u64, word: u64) -> u64 {
    let h = (state ^ word).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    h ^ (h >> 29)
}

/// A frame's primitives (those that draw anything) cut into chunks. A chunk ends after a triangle whose own hash
/// says so (one in 16, so that the cuts follow the content: a glyph added to one label moves no other chunk's
/// cuts), or at `CHUNK_TRIANGLES`.
pub fn panel_chunks(jobs: &[egui::ClippedPrimitive], pixels_per_point: f32) -> Vec<PanelChunk> {
    use std::hash::{Hash, Hasher};
    let mut chunks = Vec::new();
    for (job_index, job) in jobs.iter().enumerate() {
        let egui::epaint::Primitive::Mesh(mesh) = &job.primitive else {
            continue;
        };
        let mut seed = std::collections::hash_map::DefaultHasher::new();
        bytemuck::cast_slice::<_, u8>(&[job.clip_rect.min, job.clip_rect.max]).hash(&mut seed);
        mesh.texture_id.hash(&mut seed);
        let seed = seed.finish();
        let words: &[u32] = bytemuck::cast_slice(&mesh.vertices);
        let per_vertex = std::mem::size_of::<egui::epaint::Vertex>() / 4;
        let px = |v: f32| (v * pixels_per_point).max(0.0);
        let triangles = mesh.indices.len() / 3;
        let (mut start, mut hash, mut count) = (0, seed, 0);
        let mut bounds = egui::Rect::NOTHING;
        for t in 0..triangles {
            let mut own = 0u64;
            for &i in &mesh.indices[3 * t..3 * t + 3] {
                let v = &mesh.vertices[i as usize];
                bounds.extend_with(v.pos);
                // The vertex's words two by two (position, texture coordinates, colour).
                for pair in words[i as usize * per_vertex..(i as usize + 1) * per_vertex].chunks(2) {
                    let high = pair.get(1).map_or(0, |&w| u64::from(w) << 32);
                    own = mix(own, u64::from(pair[0]) | high);
                }
            }
            hash = mix(hash, own);
            count += 1;
            if own & 15 == 0 || count == CHUNK_TRIANGLES || t + 1 == triangles {
                let drawn = bounds.intersect(job.clip_rect);
                if drawn.is_positive() {
                    let (x0, y0) = (px(drawn.min.x).floor() as u32, px(drawn.min.y).floor() as u32);
                    let (x1, y1) = (px(drawn.max.x).ceil() as u32, px(drawn.max.y).ceil() as u32);
                    chunks.push(PanelChunk {
                        key: ChunkKey {
                            region_px: [x0, y0, x1.saturating_sub(x0).max(1), y1.saturating_sub(y0).max(1)],
                            hash,
                        },
                        job: job_index,
                        indices: 3 * start as u32..3 * (t + 1) as u32,
                    });
                }
                (start, hash, count) = (t + 1, seed, 0);
                bounds = egui::Rect::NOTHING;
            }
        }
    }
    chunks
}

/// The keys of a frame's chunks.
pub fn chunk_keys(chunks: &[PanelChunk]) -> Vec<ChunkKey> {
    chunks.iter().map(|c| c.key).collect()
}

/// The regions (px) where two frames' chunks differ: where a chunk of one is not in the other, overlapping regions
/// merged into their bounding box (so that no pixel is drawn twice).
pub fn changed_regions(before: &[ChunkKey], after: &[ChunkKey]) -> Vec<[u32; 4]> {
    let set = |keys: &[ChunkKey]| keys.iter().copied().collect::<ChunkSet>();
    let (b, a) = (set(before), set(after));
    merge_regions(a.symmetric_difference(&b).map(|k| k.region_px))
}

/// A set of chunk keys hashed by their own hash (already mixed: [`mix`]), not by SipHash again.
type ChunkSet = std::collections::HashSet<ChunkKey, std::hash::BuildHasherDefault<MixHasher>>;

/// A hasher that folds each word written into it with [`mix`].
#[derive(Default)]
struct MixHasher(u64);

impl std::hash::Hasher for MixHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for chunk in bytes.chunks(8) {
            let mut word = [0u8; 8];
            word[..chunk.len()].copy_from_slice(chunk);
            self.0 = mix(self.0, u64::from_le_bytes(word));
        }
    }
    fn write_u32(&mut self, word: u32) {
        self.0 = mix(self.0, u64::from(word));
    }
    fn write_u64(&mut self, word: u64) {
        self.0 = mix(self.0, word);
    }
    fn write_usize(&mut self, word: usize) {
        self.0 = mix(self.0, word as u64);
    }
}

/// `regions` (px) with those that overlap merged into their bounding box, until none overlap (so that no pixel is
/// drawn twice). Each region joins the disjoint ones so far: it swallows every one it overlaps, growing, until it
/// overlaps none.
fn merge_regions(regions: impl IntoIterator<Item = [u32; 4]>) -> Vec<[u32; 4]> {
    let bounding = |p: [u32; 4], q: [u32; 4]| {
        let (x0, y0) = (p[0].min(q[0]), p[1].min(q[1]));
        let x1 = (p[0] + p[2]).max(q[0] + q[2]);
        let y1 = (p[1] + p[3]).max(q[1] + q[3]);
        [x0, y0, x1 - x0, y1 - y0]
    };
    let mut disjoint: Vec<[u32; 4]> = Vec::new();
    for mut region in regions {
        while let Some(k) = disjoint.iter().position(|&d| intersect(d, region).is_some()) {
            region = bounding(region, disjoint.swap_remove(k));
        }
        disjoint.push(region);
    }
    disjoint
}

/// The rectangles (px) that cover `area` less `holes`: disjoint, row band by row band, a band's neighbouring cells
/// joined into one.
pub fn subtract_regions(area: [u32; 4], holes: &[[u32; 4]]) -> Vec<[u32; 4]> {
    let holes: Vec<[u32; 4]> = holes.iter().filter_map(|h| intersect(*h, area)).collect();
    let edges = |start: usize| {
        let mut e: Vec<u32> = holes
            .iter()
            .flat_map(|h| [h[start], h[start] + h[start + 2]])
            .chain([area[start], area[start] + area[start + 2]])
            .collect();
        e.sort_unstable();
        e.dedup();
        e
    };
    let (xs, ys) = (edges(0), edges(1));
    let covered = |x: u32, y: u32| {
        holes
            .iter()
            .any(|h| (h[0]..h[0] + h[2]).contains(&x) && (h[1]..h[1] + h[3]).contains(&y))
    };
    let mut pieces = Vec::new();
    for band in ys.windows(2) {
        let mut run: Option<u32> = None;
        for cell in xs.windows(2) {
            match (covered(cell[0], band[0]), run) {
                (false, None) => run = Some(cell[0]),
                (true, Some(x0)) => {
                    pieces.push([x0, band[0], cell[0] - x0, band[1] - band[0]]);
                    run = None;
                }
                _ => {}
            }
        }
        if let Some(x0) = run {
            pieces.push([x0, band[0], xs[xs.len() - 1] - x0, band[1] - band[0]]);
        }
    }
    pieces
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn merged_regions_cover_every_region_and_overlap_none() {
        // A chain that only merges through regions met later (1 meets 3, 3 meets 0), one apart, one inside another.
        let regions = [
            [0, 0, 10, 10],
            [30, 0, 10, 10],
            [100, 100, 5, 5],
            [8, 5, 25, 2],
            [2, 2, 3, 3],
        ];
        let merged = merge_regions(regions);
        for r in regions {
            let inside =
                |m: &[u32; 4]| m[0] <= r[0] && m[1] <= r[1] && r[0] + r[2] <= m[0] + m[2] && r[1] + r[3] <= m[1] + m[3];
            assert!(merged.iter().any(inside), "{r:?} not in {merged:?}");
        }
        for (i, a) in merged.iter().enumerate() {
            for b in &merged[i + 1..] {
                assert_eq!(intersect(*a, *b), None, "{a:?} and {b:?} overlap");
            }
        }
        assert_eq!(merged.len(), 2, "{merged:?}");
    }

    #[test]
    fn an_area_less_its_holes_is_covered_once_by_the_pieces() {
        let area = [10, 20, 60, 40];
        let holes = [[0, 15, 25, 20], [40, 30, 10, 10], [45, 35, 30, 40], [200, 200, 5, 5]];
        let pieces = subtract_regions(area, &holes);
        let inside = |r: [u32; 4], x: u32, y: u32| (r[0]..r[0] + r[2]).contains(&x) && (r[1]..r[1] + r[3]).contains(&y);
        for y in 0..100 {
            for x in 0..100 {
                let expected = inside(area, x, y) && !holes.iter().any(|h| inside(*h, x, y));
                let count = pieces.iter().filter(|p| inside(**p, x, y)).count();
                assert_eq!(count, usize::from(expected), "pixel ({x}, {y}) in {pieces:?}");
            }
        }
        assert!(pieces.len() <= 10, "{pieces:?}");
        assert_eq!(subtract_regions(area, &[]), vec![area]);
        assert_eq!(subtract_regions(area, &[area]), Vec::<[u32; 4]>::new());
    }

    #[test]
    fn rectangles_overlap_where_both_are() {
        assert_eq!(intersect([0, 0, 10, 10], [5, 5, 10, 10]), Some([5, 5, 5, 5]));
        assert_eq!(intersect([0, 0, 10, 10], [10, 0, 5, 5]), None);
        assert_eq!(intersect([3, 4, 5, 6], [0, 0, u32::MAX, u32::MAX]), Some([3, 4, 5, 6]));
    }

    #[test]
    fn only_what_changed_is_redrawn() {
        let ctx = egui::Context::default();
        crate::ui::configure(&ctx);
        let frame = |label: &str| {
            let out = ctx.run_ui(Default::default(), |ui| {
                // Two clip rectangles: two primitives (egui merges what shares a clip rectangle and a texture).
                egui::Area::new(egui::Id::unique("stays"))
                    .fixed_pos(egui::pos2(0.0, 0.0))
                    .fade_in(false)
                    .show(ui.ctx(), |ui| {
                        ui.set_clip_rect(egui::Rect::from_min_size(egui::pos2(0.0, 0.0), egui::vec2(300.0, 50.0)));
                        ui.label("a label that stays")
                    });
                egui::Area::new(egui::Id::unique("changes"))
                    .fixed_pos(egui::pos2(0.0, 100.0))
                    .fade_in(false)
                    .show(ui.ctx(), |ui| {
                        ui.set_clip_rect(egui::Rect::from_min_size(
                            egui::pos2(0.0, 100.0),
                            egui::vec2(300.0, 50.0),
                        ));
                        ui.label(label.to_string())
                    });
            });
            let mut textures = out.textures_delta;
            textures.set.clear();
            textures.free.clear();
            chunk_keys(&panel_chunks(&ctx.tessellate(out.shapes, 1.0), 1.0))
        };
        let _ = (frame("warm-up"), frame("one"));
        let (a, b, c) = (frame("one"), frame("one"), frame("two"));
        assert!(changed_regions(&a, &b).is_empty(), "the same frame changes nothing");
        let changed = changed_regions(&b, &c);
        assert!(
            !changed.is_empty() && changed.iter().all(|r| r[1] >= 99),
            "only the second label: {changed:?}"
        );
    }

    #[test]
    fn one_changed_label_in_a_panel_marks_only_itself() {
        // One clip rectangle, one texture: one primitive, its forty labels in one mesh. A number that changes marks
        // its own chunk of triangles, not the panel.
        let ctx = egui::Context::default();
        crate::ui::configure(&ctx);
        let frame = |value: f64| {
            let out = ctx.run_ui(Default::default(), |ui| {
                egui::Area::new(egui::Id::unique("panel"))
                    .fixed_pos(egui::pos2(0.0, 0.0))
                    .fade_in(false)
                    .show(ui.ctx(), |ui| {
                        for row in 0..40 {
                            if row == 20 {
                                ui.label(format!("speed {value:.3} m/s"));
                            } else {
                                ui.label(format!("row {row}: a label that stays"));
                            }
                        }
                    });
            });
            let mut textures = out.textures_delta;
            textures.set.clear();
            textures.free.clear();
            let jobs = ctx.tessellate(out.shapes, 1.0);
            (jobs.len(), chunk_keys(&panel_chunks(&jobs, 1.0)))
        };
        let _ = (frame(1.0), frame(1.0));
        let ((primitives, a), (_, b)) = (frame(1.438), frame(1.517));
        assert_eq!(primitives, 1, "one primitive");
        let changed = changed_regions(&a, &b);
        let area: u32 = changed.iter().map(|r| r[2] * r[3]).sum();
        let x1 = b.iter().map(|k| k.region_px[0] + k.region_px[2]).max().unwrap_or(0);
        let y1 = b.iter().map(|k| k.region_px[1] + k.region_px[3]).max().unwrap_or(0);
        let panel = x1 * y1;
        assert!(!changed.is_empty(), "the number changed");
        assert!(
            area * 10 < panel,
            "{area} px of the panel's {panel} px marked: {changed:?}"
        );
        let row_20_y = changed.iter().all(|r| r[1] > 200 && r[1] + r[3] < 600);
        assert!(row_20_y, "near the twentieth row: {changed:?}");
    }
}
