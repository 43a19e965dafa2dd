//! One lab frame onto a colour target, for the window, `dorsal screenshot --panel` and the frame benchmark: the UI
//! laid out (egui), the 3-D scene in the rectangle the panels leave, the panels over it.
//!
//! The panels are redrawn only where their chunks of triangles changed since the last frame ([`PanelRoute`]): into
//! a layer of their own, whose rectangles every frame writes onto the target after the scene (by a copy where the
//! target takes copies, by a scissored draw where it does not: [`LayerCompositor`]), or, on a target that keeps
//! its pixels from frame to frame (the page's WebGL2 canvas), straight onto the target, the scene drawn only in the
//! pieces of its viewport that no panel or window covers. On the CPU drivers the panels cost
//! three times the scene (docs/performance.md), so there a frame may draw the scene only, under the panels as last
//! drawn ([`LabPainter::encode_scene_only`]). Panels and windows are opaque rectangles (no shadows, square corners:
//! [`ui::configure`]), so the copy is exact.

use super::surface::{view_formats, TargetMemory};
use crate::render::camera::OrbitCamera;
use crate::render::layer::LayerCompositor;
use crate::render::panels::{
    changed_regions, chunk_keys, panel_chunks, subtract_regions, ChunkKey, PanelRenderer, Redraw,
};
use crate::render::scene::Coverage;
use crate::render::scene::SceneRenderer;
use crate::ui::{self, Actions};

use super::lab::Lab;

/// The scene renderer and the panels' renderer for one target format. The scene draws through the target's sRGB
/// view (its shaders work in linear colour); the panels through its plain view (egui blends in gamma space, as it
/// is designed to), or, on a target that has no plain view (a WebGL2 canvas), through the sRGB view with their
/// colours decoded to linear.
pub struct LabPainter {
    /// The 3-D scene.
    pub scene: SceneRenderer,
    /// The panels.
    pub panels: PanelRenderer,
    /// The format the scene draws in (the target's sRGB view, or the target's own).
    scene_format: wgpu::TextureFormat,
    /// The format the panels draw in (the target's plain view, or the target's own).
    panel_format: wgpu::TextureFormat,
    /// Writes the layer onto a target that takes no copies; made at the layer's first use (the page, which draws in
    /// place, never compiles its shaders).
    compositor: Option<LayerCompositor>,
    layer: Option<PanelLayer>,
    /// What a target that takes no copies holds at the start of a frame.
    memory: TargetMemory,
    /// What a target drawn in place shows (None: unknown, all of it is drawn next).
    in_place: Option<Shown>,
}

/// How the panels reach a target, from what the target allows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PanelRoute {
    /// Drawn into the panel layer, whose rectangles are copied onto the target after the scene: a target that takes
    /// copies (a desktop surface, an offscreen texture).
    Copy,
    /// Drawn into the layer, whose rectangles are written onto the target after the scene by a scissored draw
    /// ([`LayerCompositor`]): a target that takes no copies and may forget its pixels between frames (a native
    /// OpenGL swapchain).
    Composite,
    /// Drawn straight onto the target, only where they changed; the scene pass paints only the part of its
    /// viewport that no panel or window covers. For a target that takes no copies but keeps its pixels from frame
    /// to frame (the page's WebGL2 canvas), under a single-sampled scene: no layer and no composite.
    InPlace,
}

/// What a frame does with the panels.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum PanelWork {
    /// The UI was laid out anew: redraw where its chunks changed, or wholly (`whole`).
    Changed { whole: bool },
    /// The UI was not laid out again: the panels as last drawn.
    Kept,
}

/// What a target drawn in place shows: its size, the scene's viewport and the panels' chunks.
struct Shown {
    size_px: (u32, u32),
    viewport_px: [f32; 4],
    drawn: Vec<ChunkKey>,
}

/// The panels as last drawn, and where they are.
struct PanelLayer {
    texture: wgpu::Texture,
    /// The texture bound for the compositor.
    group: wgpu::BindGroup,
    size_px: (u32, u32),
    /// What the layer shows, chunk by chunk.
    drawn: Vec<ChunkKey>,
}

/// What one painted frame produced besides pixels.
pub struct Painted {
    /// The user's actions this frame.
    pub actions: Actions,
    /// egui's platform output (cursor, clipboard) for the window.
    pub platform: egui::PlatformOutput,
    /// The scene's viewport (px): [x, y, width, height].
    pub viewport_px: [f32; 4],
}

/// A frame's UI, laid out and tessellated (CPU only), ready to encode.
pub struct Laid {
    /// The actions, platform output and scene viewport.
    pub painted: Painted,
    /// egui's triangles.
    pub jobs: Vec<egui::ClippedPrimitive>,
    /// Points to pixels.
    pub pixels_per_point: f32,
    /// The opaque rectangles of the panels and windows (px).
    pub rects_px: Vec<[u32; 4]>,
    /// Every text shown, with its visible rectangle (points): what a layout test checks for overlaps.
    pub text_rects: Vec<(egui::Rect, String)>,
    texture_sets: Vec<(egui::TextureId, egui::epaint::ImageDelta)>,
    texture_frees: Vec<egui::TextureId>,
}

impl Laid {
    /// Takes what the frame produced besides pixels (its actions and platform output; the viewport stays) once it
    /// is encoded, and drops its texture changes, which the encoding applied: what is left is the layout as kept
    /// for the frames that draw the scene only ([`LabPainter::encode_scene_only`]).
    pub fn take_painted(&mut self) -> Painted {
        self.texture_sets.clear();
        self.texture_frees.clear();
        Painted {
            actions: std::mem::take(&mut self.painted.actions),
            platform: std::mem::take(&mut self.painted.platform),
            viewport_px: self.painted.viewport_px,
        }
    }
}

/// Runs the lab's UI on `raw_input` and tessellates it for a target of `size_px`.
pub fn layout(ctx: &egui::Context, raw_input: egui::RawInput, lab: &mut Lab, size_px: (u32, u32)) -> Laid {
    let mut actions = Actions::default();
    let mut scene_rect = egui::Rect::NOTHING;
    let (settings, view) = lab.split();
    let output = ctx.run_ui(raw_input, |ui| {
        let (a, rect) = ui::draw(ui, settings, &view);
        actions = a;
        scene_rect = rect;
    });
    let ppp = output.pixels_per_point;
    let (w, h) = size_px;
    let viewport_px = [
        (scene_rect.min.x * ppp).clamp(0.0, w as f32),
        (scene_rect.min.y * ppp).clamp(0.0, h as f32),
        (scene_rect.width() * ppp).clamp(1.0, w as f32),
        (scene_rect.height() * ppp).clamp(1.0, h as f32),
    ];
    // The panels: everything outside the scene (right of it, below it); the windows and popups: their areas.
    let screen = ctx.content_rect();
    let mut rects = vec![
        egui::Rect::from_min_max(egui::pos2(scene_rect.max.x, screen.min.y), screen.max),
        egui::Rect::from_min_max(
            egui::pos2(screen.min.x, scene_rect.max.y),
            egui::pos2(scene_rect.max.x, screen.max.y),
        ),
        egui::Rect::from_min_max(screen.min, egui::pos2(scene_rect.min.x, scene_rect.max.y)),
        egui::Rect::from_min_max(screen.min, egui::pos2(scene_rect.max.x, scene_rect.min.y)),
    ];
    ctx.memory(|m| {
        for layer in m.areas().visible_layer_ids() {
            if layer.order != egui::Order::Background {
                rects.extend(m.area_rect(layer.id));
            }
        }
    });
    let rects_px = rects
        .into_iter()
        .filter_map(|r| {
            let x0 = (r.min.x * ppp).floor().clamp(0.0, w as f32) as u32;
            let y0 = (r.min.y * ppp).floor().clamp(0.0, h as f32) as u32;
            let x1 = (r.max.x * ppp).ceil().clamp(0.0, w as f32) as u32;
            let y1 = (r.max.y * ppp).ceil().clamp(0.0, h as f32) as u32;
            (x1 > x0 && y1 > y0).then(|| [x0, y0, x1 - x0, y1 - y0])
        })
        .collect();
    let text_rects = output
        .shapes
        .iter()
        .flat_map(|c| visible_text(&c.shape, c.clip_rect))
        .collect();
    let jobs = ctx.tessellate(output.shapes, ppp);
    // egui's texture changes are taken every frame (an unapplied delta is a bug).
    let mut textures = output.textures_delta;
    let texture_sets = textures
        .set
        .drain()
        .flat_map(|(id, deltas)| deltas.into_iter().map(move |d| (id, d)))
        .collect();
    let texture_frees = textures.free.drain().collect();
    Laid {
        painted: Painted {
            actions,
            platform: output.platform_output,
            viewport_px,
        },
        jobs,
        pixels_per_point: ppp,
        rects_px,
        text_rects,
        texture_sets,
        texture_frees,
    }
}

/// The visible rectangles (points) of the text in `shape`, cut to its clip rectangle, with their text.
fn visible_text(shape: &egui::Shape, clip: egui::Rect) -> Vec<(egui::Rect, String)> {
    match shape {
        egui::Shape::Text(t) => {
            let rect = t.visual_bounding_rect().intersect(clip);
            let text = t.galley.text().trim();
            if rect.is_positive() && !text.is_empty() {
                vec![(rect, text.to_string())]
            } else {
                Vec::new()
            }
        }
        egui::Shape::Vec(shapes) => shapes.iter().flat_map(|s| visible_text(s, clip)).collect(),
        _ => Vec::new(),
    }
}

impl LabPainter {
    /// Renderers on `gpu` for targets of `format`, with the hull of the lab's vehicle; `other_view` says whether a
    /// target allows its view of the other sRGB-ness (see [`view_formats`]), `memory` what a target that takes no
    /// copies holds at the start of a frame (see [`PanelRoute`]). The scene draws through an
    /// sRGB view where there is one (else, on a plain-only target, its shaders encode the colour); the panels
    /// through a plain view where there is one (else, on an sRGB-only target, with their colours decoded to linear).
    pub fn new(
        gpu: &crate::render::gpu::Gpu,
        format: wgpu::TextureFormat,
        other_view: bool,
        memory: TargetMemory,
        lab: &Lab,
    ) -> Self {
        let device = &gpu.device;
        let hull = &lab.session.main.vehicle().hull;
        let scene_format = if format.is_srgb() || other_view {
            format.add_srgb_suffix()
        } else {
            format
        };
        let panel_format = if !format.is_srgb() || other_view {
            format.remove_srgb_suffix()
        } else {
            format
        };
        Self {
            scene: SceneRenderer::new(device, scene_format, hull, gpu.scene_samples()),
            scene_format,
            panels: PanelRenderer::new(device, panel_format),
            compositor: None,
            panel_format,
            layer: None,
            memory,
            in_place: None,
        }
    }

    /// How the panels reach `target` (see [`PanelRoute`]).
    pub fn route(&self, target: &wgpu::Texture) -> PanelRoute {
        if target.usage().contains(wgpu::TextureUsages::COPY_DST) {
            PanelRoute::Copy
        } else if self.memory != TargetMemory::Forgotten && !self.scene.multisampled() {
            PanelRoute::InPlace
        } else {
            PanelRoute::Composite
        }
    }

    /// Says that the target no longer shows what was drawn (its surface was configured anew): the next frame
    /// draws all of it.
    pub fn forget_target(&mut self) {
        self.in_place = None;
    }

    /// Encodes a laid-out frame: egui's texture changes, the scene in its viewport, the panels over it, drawn where
    /// they changed, or wholly when `redraw_all`, a texture changed or what the target shows is not known (see
    /// [`PanelRoute`]).
    #[allow(clippy::too_many_arguments)]
    pub fn encode(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        laid: &Laid,
        lab: &Lab,
        camera: &OrbitCamera,
        target: &wgpu::Texture,
        redraw_all: bool,
    ) -> Vec<wgpu::CommandBuffer> {
        for (id, delta) in &laid.texture_sets {
            self.panels.update_texture(device, queue, *id, delta);
        }
        let whole = redraw_all || !laid.texture_sets.is_empty();
        let buffers = self.encode_frame(device, queue, laid, lab, camera, target, PanelWork::Changed { whole });
        for id in &laid.texture_frees {
            self.panels.free_texture(id);
        }
        buffers
    }

    /// Encodes a frame whose UI was not laid out again: `laid` is the last layout, already encoded once by
    /// [`LabPainter::encode`]. The scene is drawn anew in its viewport; the panels stay as they were drawn (left as
    /// they are on a target drawn in place, the layer's rectangles written again onto any other), unless the target
    /// no longer shows them (a new size), when they are drawn whole.
    pub fn encode_scene_only(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        laid: &Laid,
        lab: &Lab,
        camera: &OrbitCamera,
        target: &wgpu::Texture,
    ) -> Vec<wgpu::CommandBuffer> {
        self.encode_frame(device, queue, laid, lab, camera, target, PanelWork::Kept)
    }

    /// The scene in `laid`'s viewport, then the panels as `work` says.
    #[allow(clippy::too_many_arguments)]
    fn encode_frame(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        laid: &Laid,
        lab: &Lab,
        camera: &OrbitCamera,
        target: &wgpu::Texture,
        work: PanelWork,
    ) -> Vec<wgpu::CommandBuffer> {
        let size_px = (target.width(), target.height());
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("lab") });
        let viewport = laid.painted.viewport_px;
        let frame = lab.frame(camera, viewport[2] / viewport[3]);
        let scene_view = target.create_view(&wgpu::TextureViewDescriptor {
            format: Some(self.scene_format),
            ..Default::default()
        });
        let route = self.route(target);
        // In place, the scene is drawn only where no panel or window covers it.
        let pieces = (route == PanelRoute::InPlace).then(|| subtract_regions(outer_px(viewport), &laid.rects_px));
        let coverage = match &pieces {
            None => Coverage::Whole,
            Some(rects_px) => Coverage::Pieces {
                rects_px,
                load: self.memory == TargetMemory::Kept,
            },
        };
        self.scene.render(
            device,
            queue,
            &mut encoder,
            &scene_view,
            size_px,
            Some(viewport),
            coverage,
            &frame,
        );
        match (route, work) {
            (PanelRoute::InPlace, PanelWork::Kept) if self.shows(size_px, viewport) => {}
            (PanelRoute::InPlace, PanelWork::Kept) => {
                self.draw_in_place(device, queue, &mut encoder, laid, target, true)
            }
            (PanelRoute::InPlace, PanelWork::Changed { whole }) => {
                self.draw_in_place(device, queue, &mut encoder, laid, target, whole)
            }
            (PanelRoute::Copy | PanelRoute::Composite, work) => {
                self.draw_through_layer(device, queue, &mut encoder, laid, target, route, work)
            }
        }
        vec![encoder.finish()]
    }

    /// Whether a target drawn in place shows the panels as last drawn, at `size_px` with the scene at `viewport`.
    fn shows(&self, size_px: (u32, u32), viewport: [f32; 4]) -> bool {
        self.in_place
            .as_ref()
            .is_some_and(|shown| shown.size_px == size_px && shown.viewport_px == viewport)
    }

    /// [`PanelRoute::InPlace`]: the panels drawn onto `target` where they changed since the frame it shows (or
    /// wholly when `whole` or what it shows is not known).
    fn draw_in_place(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        laid: &Laid,
        target: &wgpu::Texture,
        whole: bool,
    ) {
        let size_px = (target.width(), target.height());
        let viewport = laid.painted.viewport_px;
        let chunks = panel_chunks(&laid.jobs, laid.pixels_per_point);
        let keys = chunk_keys(&chunks);
        let known = self
            .in_place
            .as_ref()
            .filter(|shown| !whole && shown.size_px == size_px && shown.viewport_px == viewport);
        let regions = known.map(|shown| changed_regions(&shown.drawn, &keys));
        let view = target.create_view(&wgpu::TextureViewDescriptor {
            format: Some(self.panel_format),
            ..Default::default()
        });
        let redraw = regions.as_deref().map(|regions| Redraw {
            regions,
            chunks: &chunks,
        });
        let panels = &mut self.panels;
        draw_panels(panels, device, queue, encoder, &view, laid, redraw, wgpu::LoadOp::Load);
        self.in_place = Some(Shown {
            size_px,
            viewport_px: viewport,
            drawn: keys,
        });
    }

    /// [`PanelRoute::Copy`] and [`PanelRoute::Composite`]: the panel layer updated as `work` says (where the panels
    /// changed, wholly when asked; kept as it is) and wholly where it is new, then its rectangles written onto
    /// `target`.
    #[allow(clippy::too_many_arguments)]
    fn draw_through_layer(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        laid: &Laid,
        target: &wgpu::Texture,
        route: PanelRoute,
        work: PanelWork,
    ) {
        let size_px = (target.width(), target.height());
        let plain = self.panel_format;
        let stale = self.layer.as_ref().is_none_or(|l| l.size_px != size_px);
        if stale {
            let texture = layer_texture(device, size_px, plain);
            let format = self.panel_format;
            let compositor = self
                .compositor
                .get_or_insert_with(|| LayerCompositor::new(device, format));
            self.layer = Some(PanelLayer {
                group: compositor.bind(device, &texture),
                texture,
                size_px,
                drawn: Vec::new(),
            });
        }
        let layer = self.layer.as_mut().expect("just made");
        let whole = match work {
            PanelWork::Changed { whole } => Some(whole || stale),
            PanelWork::Kept => stale.then_some(true),
        };
        if let Some(whole) = whole {
            let chunks = panel_chunks(&laid.jobs, laid.pixels_per_point);
            let keys = chunk_keys(&chunks);
            let view = layer.texture.create_view(&Default::default());
            // All of the layer (None), or only where the chunks changed (nothing to draw when none did).
            let regions = (!whole).then(|| changed_regions(&layer.drawn, &keys));
            let load = if regions.is_none() {
                wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT)
            } else {
                wgpu::LoadOp::Load
            };
            let redraw = regions.as_deref().map(|regions| Redraw {
                regions,
                chunks: &chunks,
            });
            draw_panels(&mut self.panels, device, queue, encoder, &view, laid, redraw, load);
            layer.drawn = keys;
        }
        if route == PanelRoute::Copy {
            copy_rects(encoder, &layer.texture, target, &laid.rects_px);
        } else {
            let target_view = target.create_view(&wgpu::TextureViewDescriptor {
                format: Some(plain),
                ..Default::default()
            });
            let compositor = self.compositor.as_ref().expect("made with the layer");
            compositor.composite(encoder, &target_view, &layer.group, &laid.rects_px, size_px);
        }
    }
}

/// A panel layer of `size_px` in `format`: drawn into, copied from and sampled.
fn layer_texture(device: &wgpu::Device, size_px: (u32, u32), format: wgpu::TextureFormat) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some("panel layer"),
        size: wgpu::Extent3d {
            width: size_px.0,
            height: size_px.1,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT
            | wgpu::TextureUsages::COPY_SRC
            | wgpu::TextureUsages::TEXTURE_BINDING,
        view_formats: &[],
    })
}

/// Copies the rectangles `rects_px` ([x, y, width, height]) of `from` onto the same places of `to`.
fn copy_rects(encoder: &mut wgpu::CommandEncoder, from: &wgpu::Texture, to: &wgpu::Texture, rects_px: &[[u32; 4]]) {
    for &[x, y, w, h] in rects_px {
        let at = |texture| wgpu::TexelCopyTextureInfo {
            texture,
            mip_level: 0,
            origin: wgpu::Origin3d { x, y, z: 0 },
            aspect: wgpu::TextureAspect::All,
        };
        encoder.copy_texture_to_texture(
            at(from),
            at(to),
            wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            },
        );
    }
}

/// Draws the laid-out panels into `view`, over what `load` leaves there: all of them (`redraw` None), or only within
/// its regions (nothing when it has none).
#[allow(clippy::too_many_arguments)]
fn draw_panels(
    panels: &mut PanelRenderer,
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    encoder: &mut wgpu::CommandEncoder,
    view: &wgpu::TextureView,
    laid: &Laid,
    redraw: Option<Redraw>,
    load: wgpu::LoadOp<wgpu::Color>,
) {
    if redraw.as_ref().is_some_and(|r| r.regions.is_empty()) {
        return;
    }
    let size_px = (view.texture().width(), view.texture().height());
    let batch = panels.prepare(device, queue, &laid.jobs, laid.pixels_per_point, size_px);
    let mut pass = panel_pass(encoder, view, load);
    panels.render(&mut pass, &batch, redraw.as_ref());
}

/// The pixels (px) a viewport ([x, y, width, height], px) touches.
fn outer_px([x, y, w, h]: [f32; 4]) -> [u32; 4] {
    let (x0, y0) = (x.floor().max(0.0) as u32, y.floor().max(0.0) as u32);
    let (x1, y1) = ((x + w).ceil() as u32, (y + h).ceil() as u32);
    [x0, y0, x1.saturating_sub(x0), y1.saturating_sub(y0)]
}

/// The panels' render pass onto `view`, which `load` clears or keeps.
fn panel_pass<'e>(
    encoder: &'e mut wgpu::CommandEncoder,
    view: &wgpu::TextureView,
    load: wgpu::LoadOp<wgpu::Color>,
) -> wgpu::RenderPass<'e> {
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some("panels"),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations {
                load,
                store: wgpu::StoreOp::Store,
            },
        })],
        depth_stencil_attachment: None,
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}

/// Whether `gpu`'s textures may be viewed in another format than their own (not on OpenGL).
pub fn supports_view_formats(gpu: &crate::render::gpu::Gpu) -> bool {
    gpu.adapter
        .get_downlevel_capabilities()
        .flags
        .contains(wgpu::DownlevelFlags::VIEW_FORMATS)
}

/// The whole lab window (panels and scene) rendered offscreen and read back: `dorsal screenshot --panel`, the
/// render tests and the frame benchmark. Its own egui context and painter, so a window's are not disturbed.
pub struct LabCapture {
    painter: LabPainter,
    /// The last frame's layout (for [`LabCapture::paint_scene_only`]).
    laid: Option<Laid>,
    ctx: egui::Context,
    kind: CaptureTarget,
    texture: wgpu::Texture,
    buffer: wgpu::Buffer,
    padded_row_bytes: u32,
}

/// The target a capture paints, as one of the lab's targets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CaptureTarget {
    /// As a desktop surface: sRGB with its plain view, taking copies ([`PanelRoute::Copy`]).
    Desktop,
    /// As the page's WebGL2 canvas: plain, with no other view, taking no copies and keeping its pixels from frame to
    /// frame (the scene's shaders encode its colour; [`PanelRoute::InPlace`]).
    Canvas,
    /// As a native OpenGL swapchain: plain, with no other view, taking no copies, and its pixels not kept (the
    /// capture paints it magenta before each frame; [`PanelRoute::Composite`]).
    Swapchain,
}

impl CaptureTarget {
    /// What the target holds at the start of a frame.
    fn memory(self) -> TargetMemory {
        match self {
            CaptureTarget::Desktop | CaptureTarget::Canvas => TargetMemory::Kept,
            CaptureTarget::Swapchain => TargetMemory::Forgotten,
        }
    }
}

impl LabCapture {
    /// A capture of `size_px` pixels on `gpu`: as a desktop surface where the device allows a texture other views
    /// (`VIEW_FORMATS`), else (OpenGL) as the page's WebGL2 canvas.
    pub fn new(gpu: &crate::render::gpu::Gpu, lab: &Lab, size_px: (u32, u32)) -> Self {
        let kind = if supports_view_formats(gpu) {
            CaptureTarget::Desktop
        } else {
            CaptureTarget::Canvas
        };
        Self::with_target(gpu, lab, size_px, kind)
    }

    /// A capture of `size_px` pixels on `gpu` whose target is of `kind`.
    pub fn with_target(gpu: &crate::render::gpu::Gpu, lab: &Lab, size_px: (u32, u32), kind: CaptureTarget) -> Self {
        use crate::render::offscreen::{readback_buffer, target_texture, FORMAT};
        let (buffer, padded_row_bytes) = readback_buffer(&gpu.device, size_px);
        let ctx = egui::Context::default();
        ui::configure(&ctx);
        let desktop = kind == CaptureTarget::Desktop;
        let (format, views) = if desktop {
            (FORMAT, view_formats(FORMAT))
        } else {
            (FORMAT.remove_srgb_suffix(), Vec::new())
        };
        Self {
            painter: LabPainter::new(gpu, format, desktop, kind.memory(), lab),
            laid: None,
            ctx,
            kind,
            texture: target_texture(&gpu.device, size_px, format, &views, desktop),
            buffer,
            padded_row_bytes,
        }
    }

    /// How the capture's panels reach its target.
    pub fn route(&self) -> PanelRoute {
        self.painter.route(&self.texture)
    }

    /// The egui context the capture draws with (its memory holds the panels' layout).
    pub fn context(&self) -> &egui::Context {
        &self.ctx
    }

    /// Paints `passes` frames (the first lay the panels out) and reads the last back; the actions of the last.
    pub fn render(
        &mut self,
        gpu: &crate::render::gpu::Gpu,
        lab: &mut Lab,
        camera: &OrbitCamera,
        passes: usize,
    ) -> (crate::render::offscreen::Image, Actions) {
        let mut actions = Actions::default();
        for _ in 0..passes.max(1) {
            actions = self.paint(gpu, lab, camera, true);
        }
        (self.read(gpu), actions)
    }

    /// Paints one frame (the whole panel layer redrawn when `redraw_all`, else what changed) and waits for the
    /// device to finish it: what a window's frame costs, without the readback.
    pub fn paint(
        &mut self,
        gpu: &crate::render::gpu::Gpu,
        lab: &mut Lab,
        camera: &OrbitCamera,
        redraw_all: bool,
    ) -> Actions {
        if self.kind == CaptureTarget::Swapchain {
            self.forget(gpu);
        }
        let (w, h) = (self.texture.width(), self.texture.height());
        let raw = egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(
                egui::Pos2::ZERO,
                egui::vec2(w as f32, h as f32),
            )),
            ..Default::default()
        };
        let mut laid = layout(&self.ctx, raw, lab, (w, h));
        let buffers = self
            .painter
            .encode(&gpu.device, &gpu.queue, &laid, lab, camera, &self.texture, redraw_all);
        let painted = laid.take_painted();
        self.laid = Some(laid);
        self.finish(gpu, buffers);
        painted.actions
    }

    /// Paints one frame as a window on a CPU driver does between layouts: the scene anew under the panels of the
    /// last [`LabCapture::paint`] ([`LabPainter::encode_scene_only`]).
    pub fn paint_scene_only(&mut self, gpu: &crate::render::gpu::Gpu, lab: &Lab, camera: &OrbitCamera) {
        if self.kind == CaptureTarget::Swapchain {
            self.forget(gpu);
        }
        let laid = self.laid.as_ref().expect("a frame painted before");
        let buffers = self
            .painter
            .encode_scene_only(&gpu.device, &gpu.queue, laid, lab, camera, &self.texture);
        self.finish(gpu, buffers);
    }

    /// The rectangles (px) of the panels and windows of the last frame laid out, and its scene's viewport.
    pub fn panel_rects_px(&self) -> (&[[u32; 4]], [f32; 4]) {
        let laid = self.laid.as_ref().expect("a frame painted before");
        (&laid.rects_px, laid.painted.viewport_px)
    }

    /// Submits a frame's commands and waits for the device to finish them.
    fn finish(&self, gpu: &crate::render::gpu::Gpu, buffers: Vec<wgpu::CommandBuffer>) {
        gpu.queue.submit(buffers);
        gpu.device
            .poll(wgpu::PollType::wait_indefinitely())
            .expect("the device answers");
    }

    /// Paints the target magenta, as a swapchain may hand back a buffer with anything in it.
    fn forget(&self, gpu: &crate::render::gpu::Gpu) {
        let mut encoder = gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("forget") });
        let view = self.texture.create_view(&Default::default());
        drop(panel_pass(
            &mut encoder,
            &view,
            wgpu::LoadOp::Clear(wgpu::Color {
                r: 1.0,
                g: 0.0,
                b: 1.0,
                a: 1.0,
            }),
        ));
        gpu.queue.submit([encoder.finish()]);
    }

    /// Reads the last painted frame back.
    pub fn read(&self, gpu: &crate::render::gpu::Gpu) -> crate::render::offscreen::Image {
        crate::render::offscreen::read_back(gpu, &self.texture, &self.buffer, self.padded_row_bytes)
    }
}
