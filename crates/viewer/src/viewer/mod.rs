//! The interactive viewer: the only place that sees the lab, the renderer and the UI together. A winit window
//! (natively) or a canvas (the web page) with a wgpu surface; the 3-D scene fills the area the egui panels leave
//! free. One app for both: what differs (how the window and the GPU are had, where files go) is in [`platform`].

pub mod lab;
pub mod paint;
pub mod surface;

#[cfg(not(target_arch = "wasm32"))]
#[path = "native.rs"]
pub mod platform;
#[cfg(target_arch = "wasm32")]
#[path = "web.rs"]
pub mod platform;

use dorsal_core::engine::program::RudderCommand;
use std::sync::Arc;

use anyhow::Result;
use web_time::Instant;
use winit::application::ApplicationHandler;
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::ActiveEventLoop;
use winit::window::{Window, WindowId};

use crate::render::camera::{CameraMode, OrbitCamera};
use crate::render::frame::pick_arrow;
use crate::render::gpu::Gpu;
use crate::ui::settings::GhostSetting;
use crate::ui::Actions;
use dorsal_lab::lab::choice::ManeuverKind;
use lab::Lab;
use paint::{LabPainter, Laid};
use surface::Pending;

/// Opens the viewer on `lab` in a window of `size` (px) and runs until the window closes (`script`: a scripted
/// session, for checks).
#[cfg(not(target_arch = "wasm32"))]
pub fn run(lab: Lab, size: (u32, u32), script: Option<Script>) -> Result<()> {
    if !platform::display_available() {
        return Err(anyhow::anyhow!(
            "no display (DISPLAY / WAYLAND_DISPLAY unset): the viewer needs a window; use the headless subcommands \
             (dorsal turn, zigzag, run, sweep, report, screenshot) or run under xvfb-run"
        ));
    }
    let event_loop =
        winit::event_loop::EventLoop::new().map_err(|e| anyhow::anyhow!("cannot open the display: {e}"))?;
    let mut app = App::new(lab, size, script)?;
    event_loop
        .run_app(&mut app)
        .map_err(|e| anyhow::anyhow!("event loop: {e}"))?;
    match app.error.take() {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

/// Starts the lab on the web page's canvas: the default vehicle's free run at zero rudder.
#[cfg(target_arch = "wasm32")]
pub fn start() {
    console_error_panic_hook::set_once();
    let started = (|| -> Result<()> {
        use winit::platform::web::EventLoopExtWebSys;
        let vehicle = dorsal_core::model::vehicle::Vehicle::preset(dorsal_core::model::vehicle::DEFAULT_PRESET)?;
        let settings = crate::ui::settings::ViewerSettings::from_vehicle(&vehicle, 0.0);
        let lab = Lab::new(
            vehicle,
            dorsal_core::model::vehicle::DEFAULT_PRESET.to_string(),
            settings,
        )?;
        let event_loop = winit::event_loop::EventLoop::new().map_err(|e| anyhow::anyhow!("event loop: {e}"))?;
        event_loop.spawn_app(App::new(lab, (0, 0), None)?);
        Ok(())
    })();
    if let Err(e) = started {
        platform::fail(&e);
    }
}

/// A scripted session for automated checks: through the UI state, pick a maneuver at the start, set the rudder
/// and turn the ghost on at given times, then close and print what was seen as JSON.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Script {
    /// The maneuver picked at the start (None: the free run).
    pub maneuver: Option<ManeuverKind>,
    /// Simulated time at which the rudder is set (s).
    pub rudder_at_s: f64,
    /// The rudder angle set then (deg; None: left alone).
    pub rudder_deg: Option<f64>,
    /// Simulated time at which the ghost (without the fin) is turned on (s).
    pub ghost_at_s: Option<f64>,
    /// Simulated time at which the window closes (s), or the end of the maneuver if earlier.
    pub exit_after_s: f64,
}

/// What a scripted session saw, frame by frame.
#[derive(Debug, Clone, Default)]
struct Observed {
    rudder_switches: Vec<serde_json::Value>,
    last_rudder: f64,
    ghost_separation_m: Vec<[f64; 2]>,
    rudder_done: bool,
    ghost_done: bool,
}

/// How often the panels are laid out and redrawn on a CPU driver (Hz) while no input comes: there they cost more
/// than the scene (docs/performance.md), so the scene moves every frame and the panels' readouts and plots follow
/// at this rate. Any input lays them out at once, and for the frame after it; on a GPU they are laid out every frame.
const CPU_PANEL_RATE_HZ: f64 = 10.0;

/// The last layout of the UI, kept for the frames that draw the scene only.
struct KeptLayout {
    laid: Laid,
    at: Instant,
    size_px: (u32, u32),
}

struct Graphics {
    window: Arc<Window>,
    surface: wgpu::Surface<'static>,
    gpu: Gpu,
    config: wgpu::SurfaceConfiguration,
    painter: LabPainter,
    egui_state: egui_winit::State,
    /// The hull the scene's mesh was built from (a new vehicle rebuilds it).
    hull: dorsal_core::model::hull::MyringHull,
    /// The shortest time between two layouts of the UI while no input comes: on a CPU driver only
    /// ([`CPU_PANEL_RATE_HZ`]).
    panel_interval_s: Option<f64>,
    /// The last layout, for frames that draw the scene only.
    kept: Option<KeptLayout>,
    /// Frames to come that lay the UI out whatever the time ([`Graphics::lay_out_soon`]).
    layouts_due: u8,
}

impl Graphics {
    /// Whether this frame lays the UI out anew (else it draws the scene under the kept panels): always on a GPU;
    /// on a CPU driver where input came, where the size changed, where none is kept, or once the panel interval
    /// has passed.
    fn layout_due(&self, now: Instant, size_px: (u32, u32)) -> bool {
        match (&self.kept, self.panel_interval_s) {
            (Some(kept), Some(interval_s)) => {
                self.layouts_due > 0
                    || kept.size_px != size_px
                    || now.duration_since(kept.at).as_secs_f64() >= interval_s
            }
            _ => true,
        }
    }

    /// Lays the UI out this frame and the next, whatever the panel interval: input came, or the lab changed by
    /// something other than time (the next frame shows what its actions did).
    fn lay_out_soon(&mut self) {
        self.layouts_due = 2;
    }

    /// Configures the surface to the window's size in pixels when it changed (a resize, a new device pixel ratio,
    /// or a size the web page's canvas reached before the device was ready); a zero size (minimised) is left until
    /// the next real one.
    fn fit_surface(&mut self) {
        let size = self.window.inner_size();
        if size.width > 0 && size.height > 0 && (size.width, size.height) != (self.config.width, self.config.height) {
            self.config.width = size.width;
            self.config.height = size.height;
            self.surface.configure(&self.gpu.device, &self.config);
            self.painter.forget_target();
        }
    }
}

/// The viewer app: the lab, the camera, the input state and, once connected, the graphics.
pub struct App {
    lab: Lab,
    camera: OrbitCamera,
    size: (u32, u32),
    script: Option<Script>,
    observed: Observed,
    graphics: Option<Graphics>,
    connecting: Option<Pending>,
    egui_ctx: egui::Context,
    last_frame: Instant,
    dragging: bool,
    cursor: Option<(f64, f64)>,
    viewport_px: [f32; 4],
    pending: Actions,
    error: Option<anyhow::Error>,
    frames_presented: u64,
    /// The present-only floor ([`platform::floor_page`]): frames that clear and present, nothing else.
    floor: bool,
    /// Whether the last frame was the floor's (the page switched to it, [`platform::floor_asked`]): its clear
    /// wiped the panels, which the next lab frame draws whole.
    floored: bool,
    /// The CPU time of the recent frames, from the lab's tick to the submission (ms, a running mean over about ten
    /// frames): what the page's test reports beside the frame rate.
    frame_work_ms: f64,
    /// The same CPU time by phase (ms, running means like `frame_work_ms`).
    frame_phases_ms: FramePhases,
}

/// A frame's CPU time by phase (ms, running means over about ten frames), for the page's test and
/// docs/performance.md: the lab advanced (`tick`), the panels laid out and tessellated (`layout`), the scene and
/// panels encoded (`encode`), the commands submitted and the frame presented (`submit`).
#[derive(Clone, Copy, Debug, Default, serde::Serialize)]
struct FramePhases {
    tick: f64,
    layout: f64,
    encode: f64,
    submit: f64,
}

impl FramePhases {
    /// Moves each running mean towards this frame's `[tick, layout, encode, submit]` (ms).
    fn add(&mut self, [tick, layout, encode, submit]: [f64; 4]) {
        for (mean, ms) in [
            (&mut self.tick, tick),
            (&mut self.layout, layout),
            (&mut self.encode, encode),
            (&mut self.submit, submit),
        ] {
            running_mean(mean, ms);
        }
    }
}

/// Moves a running mean over about ten frames a tenth of the way to this frame's `value`.
fn running_mean(mean: &mut f64, value: f64) {
    *mean += 0.1 * (value - *mean);
}

impl App {
    /// An app on `lab` for a window of `size` (px; the web page's canvas sets its own), scripted or not.
    pub fn new(mut lab: Lab, size: (u32, u32), script: Option<Script>) -> Result<Self> {
        if let Some(kind) = script.and_then(|s| s.maneuver) {
            lab.settings.choice.kind = kind;
            lab.pick()?;
        }
        let egui_ctx = egui::Context::default();
        crate::ui::configure(&egui_ctx);
        Ok(Self {
            lab,
            camera: OrbitCamera::default(),
            size,
            script,
            observed: Observed::default(),
            graphics: None,
            connecting: None,
            egui_ctx,
            last_frame: Instant::now(),
            dragging: false,
            cursor: None,
            viewport_px: [0.0, 0.0, 1.0, 1.0],
            pending: Actions::default(),
            error: None,
            frames_presented: 0,
            floor: platform::floor_page(),
            floored: false,
            frame_work_ms: 0.0,
            frame_phases_ms: FramePhases::default(),
        })
    }

    /// Opens the window and starts connecting it to a device.
    fn open_window(&mut self, event_loop: &ActiveEventLoop) -> Result<()> {
        let attributes = platform::window_attributes(self.size).with_title("dorsal — REMUS 100 maneuvering lab");
        let window = Arc::new(event_loop.create_window(attributes)?);
        let pending = Pending::default();
        platform::connect_window(event_loop, window.clone(), pending.clone());
        self.connecting = Some(pending);
        self.take_connection();
        Ok(())
    }

    /// Builds the painter and egui's input state once the connection is ready; an error ends the app.
    fn take_connection(&mut self) {
        let Some(result) = self.connecting.as_ref().and_then(|p| p.borrow_mut().take()) else {
            return;
        };
        self.connecting = None;
        let c = match result {
            Ok(c) => c,
            Err(e) => {
                platform::fail(&e);
                self.error = Some(e);
                return;
            }
        };
        let other_view = !c.config.view_formats.is_empty();
        let memory = platform::surface_memory(&c.gpu);
        let painter = LabPainter::new(&c.gpu, c.config.format, other_view, memory, &self.lab);
        let egui_state = egui_winit::State::new(
            self.egui_ctx.clone(),
            egui::ViewportId::ROOT,
            &c.window,
            Some(c.window.scale_factor() as f32),
            None,
            Some(c.gpu.device.limits().max_texture_dimension_2d as usize),
        );
        platform::log(&format!("dorsal viewer on {}", c.gpu.describe()));
        self.graphics = Some(Graphics {
            panel_interval_s: c.gpu.is_cpu().then_some(1.0 / CPU_PANEL_RATE_HZ),
            kept: None,
            layouts_due: 0,
            window: c.window,
            surface: c.surface,
            gpu: c.gpu,
            config: c.config,
            painter,
            egui_state,
            hull: self.lab.session.main.vehicle().hull.clone(),
        });
    }

    /// The scripted check's work this frame: its actions, what it saw; true when it is time to close.
    fn script_step(&mut self, script: Script) -> bool {
        let lab = &mut self.lab;
        lab.session.advance(0.05).ok();
        lab.refresh_metrics();
        lab.sync_controls();
        let t = lab.session.time_s;
        let sample = lab.session.main.sample_at(t);
        let rudder = sample.commanded.rudder_rad;
        if rudder != 0.0 && self.observed.last_rudder != 0.0 && rudder.signum() != self.observed.last_rudder.signum() {
            self.observed.rudder_switches.push(serde_json::json!({
                "time_s": t,
                "heading_deg": sample.state.attitude_rad.z.to_degrees(),
                "rudder_deg": rudder.to_degrees(),
            }));
        }
        self.observed.last_rudder = rudder;
        if let Some(deg) = script.rudder_deg {
            if t >= script.rudder_at_s && !self.observed.rudder_done {
                self.observed.rudder_done = true;
                lab.settings.rudder_deg = deg;
                lab.apply(Actions {
                    commands: vec![dorsal_core::engine::program::Step {
                        rudder: Some(RudderCommand::AngleDeg(deg)),
                        ..Default::default()
                    }],
                    ..Default::default()
                });
            }
        }
        if let Some(at) = script.ghost_at_s {
            if t >= at && !self.observed.ghost_done {
                self.observed.ghost_done = true;
                lab.settings.ghost = GhostSetting::WithoutFin;
                lab.apply(Actions {
                    ghost_changed: true,
                    ..Default::default()
                });
            }
        }
        if let Some(g) = &lab.session.ghost {
            let d = (g.sample_at(t).state.position_m - sample.state.position_m).norm();
            self.observed.ghost_separation_m.push([t, d]);
        }
        if t < script.exit_after_s && !lab.session.finished() {
            return false;
        }
        let s = lab.session.state();
        let trails = |r: &dorsal_lab::lab::session::LabRun| r.trail_until(t).len();
        println!(
            "{}",
            serde_json::json!({
                "time_s": t,
                "maneuver": lab.session.maneuver.name,
                "heading_deg": s.attitude_rad.z.to_degrees(),
                "x_m": s.position_m.x,
                "y_m": s.position_m.y,
                "rudder_deg": lab.settings.rudder_deg,
                "rudder_switches": self.observed.rudder_switches,
                "ghost_separation_m": self.observed.ghost_separation_m.iter().step_by(20).collect::<Vec<_>>(),
                "trail_points": {
                    "vehicle": trails(&lab.session.main),
                    "ghost": lab.session.ghost.as_ref().map(trails),
                },
                "frames_presented": self.frames_presented,
            })
        );
        true
    }

    fn frame(&mut self, event_loop: &ActiveEventLoop) {
        let now = Instant::now();
        if self.shows_floor() {
            // The lab's time stands while the floor's frames run; its panels are drawn whole when it is back.
            self.last_frame = now;
            self.floored = true;
            platform::frame_started(&|| self.status());
            self.present_floor();
            return;
        }
        if std::mem::take(&mut self.floored) {
            if let Some(g) = self.graphics.as_mut() {
                g.painter.forget_target();
                g.lay_out_soon();
            }
        }
        if !self.step_lab(event_loop, now) {
            return;
        }
        let ticked = Instant::now();
        self.camera.mode = if self.lab.settings.follow_camera {
            CameraMode::Follow
        } else {
            CameraMode::Orbit
        };
        if self.camera.mode == CameraMode::Follow {
            let p = self.lab.session.state().position_m;
            self.camera.target_m = glam::Vec3::new(p.x as f32, p.y as f32, p.z as f32);
        }

        // Published before drawing, so that a surface that stops giving frames shows as `frames_presented` standing
        // while the time goes on.
        platform::frame_started(&|| self.status());
        let Some((viewport_px, actions)) = self.present(now, ticked) else {
            return;
        };
        self.viewport_px = viewport_px;
        self.take_actions(actions);
    }

    /// The lab's step for this frame (`now`): the actions of the last frame, a file the page opened, the script's
    /// fixed step or the wall-clock tick; false where a script has ended (the window closes).
    fn step_lab(&mut self, event_loop: &ActiveEventLoop, now: Instant) -> bool {
        let dt = now.duration_since(self.last_frame).as_secs_f64().min(0.1);
        self.last_frame = now;
        let actions = std::mem::take(&mut self.pending);
        self.lab.apply(actions);
        if let Some((name, text)) = platform::take_opened() {
            self.lab.status = match self.lab.open_text(std::path::Path::new(&name), &text) {
                Ok(()) => format!("opened {name}"),
                Err(e) => format!("{e:#}"),
            };
            if let Some(g) = self.graphics.as_mut() {
                g.lay_out_soon();
            }
        }
        if let Some(script) = self.script {
            // Scripted runs step a fixed amount per frame, so they do not depend on the frame rate.
            if self.script_step(script) {
                event_loop.exit();
                return false;
            }
        } else {
            self.lab.tick(dt);
        }
        true
    }

    /// Lays out, encodes and presents the frame on the surface (its phases timed from `now`; the lab stepped by
    /// `ticked`): the scene's viewport (px) and the UI's actions, or None where the surface gave no frame.
    fn present(&mut self, now: Instant, ticked: Instant) -> Option<([f32; 4], Actions)> {
        let g = self.graphics.as_mut()?;
        g.fit_surface();
        let frame = match g.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(f) | wgpu::CurrentSurfaceTexture::Suboptimal(f) => f,
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                // Reconfigure and try again next frame.
                if g.config.width > 0 && g.config.height > 0 {
                    g.surface.configure(&g.gpu.device, &g.config);
                    g.painter.forget_target();
                }
                return None;
            }
            _ => return None,
        };
        let size_px = (frame.texture.width(), frame.texture.height());
        let before_layout = Instant::now();
        let fresh = g.layout_due(before_layout, size_px);
        let (buffers, before_encode, before_submit, painted) = if fresh {
            // Taken once there is a frame to lay it out in: a frame given up above keeps its input for the next.
            let raw_input = g.egui_state.take_egui_input(&g.window);
            let mut laid = paint::layout(&self.egui_ctx, raw_input, &mut self.lab, size_px);
            let before_encode = Instant::now();
            let buffers = g.painter.encode(
                &g.gpu.device,
                &g.gpu.queue,
                &laid,
                &self.lab,
                &self.camera,
                &frame.texture,
                false,
            );
            let before_submit = Instant::now();
            let painted = laid.take_painted();
            g.egui_state.handle_platform_output(&g.window, painted.platform);
            g.layouts_due = g.layouts_due.saturating_sub(1);
            g.kept = Some(KeptLayout {
                laid,
                at: before_layout,
                size_px,
            });
            (
                buffers,
                before_encode,
                before_submit,
                (painted.viewport_px, painted.actions),
            )
        } else {
            let kept = &g.kept.as_ref().expect("a layout is due where none is kept").laid;
            let buffers = g.painter.encode_scene_only(
                &g.gpu.device,
                &g.gpu.queue,
                kept,
                &self.lab,
                &self.camera,
                &frame.texture,
            );
            let viewport_px = kept.painted.viewport_px;
            (
                buffers,
                before_layout,
                Instant::now(),
                (viewport_px, Actions::default()),
            )
        };
        g.gpu.queue.submit(buffers);
        g.gpu.queue.present(frame);
        self.frames_presented += 1;
        let ms = |from: Instant, to: Instant| to.duration_since(from).as_secs_f64() * 1e3;
        let done = Instant::now();
        running_mean(&mut self.frame_work_ms, ms(now, done));
        self.frame_phases_ms.add([
            ms(now, ticked),
            ms(before_layout, before_encode),
            ms(before_encode, before_submit),
            ms(before_submit, done),
        ]);
        Some(painted)
    }

    /// Whether the frames are the present-only floor's: the page at `?floor`, or switched to them by its script.
    fn shows_floor(&self) -> bool {
        self.floor || platform::floor_asked()
    }

    /// The present-only floor's frame: the canvas cleared to the scene's background and presented.
    fn present_floor(&mut self) {
        let Some(g) = self.graphics.as_mut() else {
            return;
        };
        g.fit_surface();
        let (wgpu::CurrentSurfaceTexture::Success(frame) | wgpu::CurrentSurfaceTexture::Suboptimal(frame)) =
            g.surface.get_current_texture()
        else {
            return;
        };
        let view = frame.texture.create_view(&wgpu::TextureViewDescriptor::default());
        let mut encoder = g
            .gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("floor") });
        encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("floor"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(crate::render::scene::clear_color(g.config.format)),
                    store: wgpu::StoreOp::Store,
                },
            })],
            ..Default::default()
        });
        g.gpu.queue.submit([encoder.finish()]);
        g.gpu.queue.present(frame);
        self.frames_presented += 1;
    }

    /// What the frame's UI asked for: an arrow hovered in 3-D, a screenshot, the file picker, a new hull's mesh;
    /// the rest waits for the next frame's lab step.
    fn take_actions(&mut self, mut actions: Actions) {
        // An arrow under the pointer in 3-D highlights its family (unless a panel already has one).
        if actions.hovered.is_none() && !self.egui_ctx.egui_wants_pointer_input() {
            if let Some((x, y)) = self.cursor {
                let [vx, vy, vw, vh] = self.viewport_px;
                let frame = self.lab.frame(&self.camera, vw / vh);
                actions.hovered = pick_arrow(&frame, [x as f32 - vx, y as f32 - vy], [vw, vh], 8.0);
            }
        }
        let Some(g) = self.graphics.as_mut() else { return };
        if std::mem::take(&mut actions.screenshot) {
            let size = (g.config.width, g.config.height);
            let name = format!("dorsal-screenshot-{}.png", lab::stamp());
            #[cfg(not(target_arch = "wasm32"))]
            let saved = {
                // The panels and the scene at the playhead, rendered offscreen on the window's device.
                let (image, _) =
                    paint::LabCapture::new(&g.gpu, &self.lab, size).render(&g.gpu, &mut self.lab, &self.camera, 3);
                platform::save(&name, "screenshot", "image/png", &image.to_png())
            };
            #[cfg(target_arch = "wasm32")]
            let saved = {
                let _ = size;
                platform::canvas_screenshot(&g.window, &name)
            };
            self.lab.status = saved.unwrap_or_else(|e| format!("screenshot failed: {e:#}"));
        }
        if std::mem::take(&mut actions.open_picker) {
            platform::ask_open();
        }
        let hull = &self.lab.session.main.vehicle().hull;
        if *hull != g.hull {
            g.painter.scene.set_hull(&g.gpu.device, hull);
            g.hull = hull.clone();
        }
        self.pending = actions;
    }
}

impl App {
    /// What the app shows now, for a page's test hook: time, maneuver, rudder, the predicted yaw rate the panel
    /// shows, the trail's bend, the scene's viewport and the frames presented.
    pub fn status(&self) -> serde_json::Value {
        let session = &self.lab.session;
        let t = session.time_s;
        let trail = session.main.trail_until(t);
        let s = session.state();
        serde_json::json!({
            "floor": self.shows_floor(),
            "time_s": t,
            "maneuver": session.maneuver.name,
            "rudder_deg": self.lab.settings.rudder_deg,
            "commanded_rudder_deg": session.main.sample_at(t).commanded.rudder_rad.to_degrees(),
            "predicted_yaw_rate_deg_s": self.lab.prediction.as_ref().ok().map(|p| p.with_fin.yaw_rate_deg_s),
            "heading_deg": s.attitude_rad.z.to_degrees(),
            "x_m": s.position_m.x,
            "y_m": s.position_m.y,
            "trail_points": trail.len(),
            "ghost": session.ghost.is_some(),
            "paused": self.lab.settings.paused,
            "end_time_s": session.end_time_s(),
            "viewport_px": self.viewport_px,
            "frames_presented": self.frames_presented,
            "frame_work_ms": self.frame_work_ms,
            "frame_phases_ms": self.frame_phases_ms,
            "backend": self.graphics.as_ref().map(|g| format!("{:?}", g.gpu.adapter.get_info().backend)),
            "surface": self.graphics.as_ref().map(|g| serde_json::json!({
                "format": format!("{:?}", g.config.format),
                "view_formats": g.config.view_formats.len(),
                "copies": g.config.usage.contains(wgpu::TextureUsages::COPY_DST),
            })),
            "status": self.lab.status,
            "error": self.error.as_ref().map(|e| format!("{e:#}")),
        })
    }
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.graphics.is_none() && self.connecting.is_none() {
            if let Err(e) = self.open_window(event_loop) {
                platform::fail(&e);
                self.error = Some(e);
            }
        }
        if self.error.is_some() {
            event_loop.exit();
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        if self.connecting.is_some() {
            self.take_connection();
            if self.error.is_some() {
                event_loop.exit();
            }
        }
        let Some(g) = self.graphics.as_mut() else { return };
        let consumed = g.egui_state.on_window_event(&g.window, &event).consumed;
        if !matches!(event, WindowEvent::RedrawRequested) {
            g.lay_out_soon();
        }
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::RedrawRequested if g.window.inner_size().width > 0 && g.window.inner_size().height > 0 => {
                self.frame(event_loop);
            }
            WindowEvent::DroppedFile(path) => self.pending.open_path = Some(path),
            WindowEvent::MouseInput {
                state,
                button: MouseButton::Left,
                ..
            } if !consumed => {
                self.dragging = state == ElementState::Pressed;
            }
            WindowEvent::MouseInput {
                state: ElementState::Released,
                ..
            } => self.dragging = false,
            WindowEvent::CursorMoved { position, .. } => {
                if let (true, Some((x, y))) = (self.dragging, self.cursor) {
                    self.camera.drag((position.x - x) as f32, (position.y - y) as f32);
                }
                self.cursor = Some((position.x, position.y));
            }
            WindowEvent::MouseWheel { delta, .. } if !consumed => {
                let steps = match delta {
                    MouseScrollDelta::LineDelta(_, y) => y,
                    MouseScrollDelta::PixelDelta(p) => p.y as f32 / 40.0,
                };
                self.camera.zoom(steps);
            }
            _ => {}
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        if self.connecting.is_some() {
            self.take_connection();
            if self.error.is_some() {
                event_loop.exit();
            }
        }
        if let Some(g) = &self.graphics {
            g.window.request_redraw();
        }
    }
}
