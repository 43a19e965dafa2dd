//! The interactive viewer: the only place that sees the model, the renderer and the UI together. A winit window
//! with a wgpu surface; the 3D scene fills the area the egui panels leave free.

use std::sync::Arc;
use std::time::Instant;

use anyhow::{anyhow, Result};
use winit::application::ApplicationHandler;
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::window::{Window, WindowId};

use crate::maneuver::live::LiveSim;
use crate::maneuver::prediction::Prediction;
use crate::model::motion::Model;
use crate::model::table::{coefficient_table, Entry};
use crate::model::vehicle::Vehicle;
use crate::record;
use crate::render::camera::{CameraMode, OrbitCamera};
use crate::render::frame::{build, ArrowOptions, FrameInput};
use crate::render::gpu::Gpu;
use crate::render::scene::SceneRenderer;
use crate::ui::settings::ViewerSettings;
use crate::ui::{control_panel, plot_panel, Actions, PanelView};

/// A scripted session for automated checks: change the rudder through the UI state at a given time, then close.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Script {
    /// Simulated time at which the rudder is set (s).
    pub rudder_at_s: f64,
    /// The rudder angle set then (deg).
    pub rudder_deg: f64,
    /// Simulated time at which the window closes (s); a JSON summary is printed on stdout.
    pub exit_after_s: f64,
}

/// Whether a display server is reachable (X11 or Wayland).
pub fn display_available() -> bool {
    std::env::var_os("DISPLAY").is_some_and(|d| !d.is_empty())
        || std::env::var_os("WAYLAND_DISPLAY").is_some_and(|d| !d.is_empty())
}

/// Opens the viewer and runs until the window closes.
pub fn run(base: Vehicle, settings: ViewerSettings, size: (u32, u32), script: Option<Script>) -> Result<()> {
    if !display_available() {
        return Err(anyhow!(
            "no display (DISPLAY / WAYLAND_DISPLAY unset): the viewer needs a window; use the headless subcommands \
             (dorsal turn, sweep, report, screenshot) or run under xvfb-run"
        ));
    }
    let event_loop = EventLoop::new().map_err(|e| anyhow!("cannot open the display: {e}"))?;
    let mut app = App::new(base, settings, size, script)?;
    event_loop.run_app(&mut app).map_err(|e| anyhow!("event loop: {e}"))?;
    match app.error.take() {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

struct Graphics {
    window: Arc<Window>,
    surface: wgpu::Surface<'static>,
    gpu: Gpu,
    config: wgpu::SurfaceConfiguration,
    scene: SceneRenderer,
    egui_renderer: egui_wgpu::Renderer,
    egui_state: egui_winit::State,
}

struct App {
    base: Vehicle,
    settings: ViewerSettings,
    vehicle: Vehicle,
    sim: LiveSim,
    prediction: Result<Prediction, String>,
    coefficients: Vec<Entry>,
    camera: OrbitCamera,
    dorsal_deploy: f32,
    status: String,
    size: (u32, u32),
    script: Option<Script>,
    graphics: Option<Graphics>,
    egui_ctx: egui::Context,
    last_frame: Instant,
    dragging: bool,
    cursor: Option<(f64, f64)>,
    error: Option<anyhow::Error>,
    frames_presented: u64,
}

impl App {
    fn new(base: Vehicle, settings: ViewerSettings, size: (u32, u32), script: Option<Script>) -> Result<Self> {
        let vehicle = settings.vehicle(&base)?;
        let model = Model::new(&vehicle);
        let coefficients = coefficient_table(&model);
        let sim = LiveSim::new(model, settings.dof(), settings.controls());
        let prediction = settings.predict(&base).map_err(|e| e.to_string());
        let dorsal_deploy = if settings.dorsal_deployed { 1.0 } else { 0.0 };
        Ok(Self {
            base,
            settings,
            vehicle,
            sim,
            prediction,
            coefficients,
            camera: OrbitCamera::default(),
            dorsal_deploy,
            status: String::new(),
            size,
            script,
            graphics: None,
            egui_ctx: egui::Context::default(),
            last_frame: Instant::now(),
            dragging: false,
            cursor: None,
            error: None,
            frames_presented: 0,
        })
    }

    /// Applies changed settings: a new vehicle rebuilds the model (keeping the state), controls change at once,
    /// and the prediction is recomputed.
    fn apply_settings(&mut self) {
        match self.settings.vehicle(&self.base) {
            Ok(vehicle) => {
                if vehicle != self.vehicle {
                    let model = Model::new(&vehicle);
                    self.coefficients = coefficient_table(&model);
                    self.sim.set_model(model);
                    self.vehicle = vehicle;
                }
                self.status.clear();
            }
            Err(e) => self.status = e.to_string(),
        }
        self.sim.controls = self.settings.controls();
        self.sim.dof = self.settings.dof();
        self.prediction = self.settings.predict(&self.base).map_err(|e| e.to_string());
    }

    fn save_recording(&mut self) {
        let path = std::path::PathBuf::from(format!("dorsal-session-{}.rrd", chrono_free_stamp()));
        let result = (|| -> Result<()> {
            let out = crate::output::AtomicOutput::reserve(&path, "record")?;
            let rec = rerun::RecordingStreamBuilder::new("dorsal")
                .with_blueprint(record::blueprint(""))
                .save(out.temp_path())?;
            let samples: Vec<_> = self.sim.history.iter().copied().collect();
            let text = format!("# Live session\n\n{}\n", self.vehicle.name);
            record::log_track(&rec, "", &self.sim.model, &record::Track::of_live(&samples), &text)?;
            rec.flush_blocking()?;
            drop(rec);
            out.commit()
        })();
        self.status = match result {
            Ok(()) => format!("saved {}", path.display()),
            Err(e) => format!("recording failed: {e:#}"),
        };
    }

    fn init_graphics(&mut self, event_loop: &ActiveEventLoop) -> Result<()> {
        let attributes = Window::default_attributes()
            .with_title("dorsal — REMUS 100 with a dorsal fin")
            .with_inner_size(winit::dpi::PhysicalSize::new(self.size.0, self.size.1));
        let window = Arc::new(event_loop.create_window(attributes)?);
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_with_display_handle_from_env(Box::new(
            event_loop.owned_display_handle(),
        )));
        let surface = instance.create_surface(window.clone())?;
        let gpu = Gpu::with_instance(instance, Some(&surface))?;
        let caps = surface.get_capabilities(&gpu.adapter);
        let format = caps
            .formats
            .iter()
            .copied()
            .find(|f| f.is_srgb())
            .unwrap_or(caps.formats[0]);
        let size = window.inner_size();
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            format,
            width: size.width.max(1),
            height: size.height.max(1),
            present_mode: wgpu::PresentMode::AutoVsync,
            desired_maximum_frame_latency: 2,
            alpha_mode: caps.alpha_modes[0],
            view_formats: vec![],
            color_space: Default::default(),
        };
        surface.configure(&gpu.device, &config);
        let scene = SceneRenderer::new(&gpu.device, format, &self.vehicle.hull);
        let egui_renderer = egui_wgpu::Renderer::new(&gpu.device, format, egui_wgpu::RendererOptions::default());
        let egui_state = egui_winit::State::new(
            self.egui_ctx.clone(),
            egui::ViewportId::ROOT,
            &window,
            Some(window.scale_factor() as f32),
            None,
            Some(gpu.device.limits().max_texture_dimension_2d as usize),
        );
        eprintln!("dorsal viewer on {}", gpu.describe());
        self.graphics = Some(Graphics {
            window,
            surface,
            gpu,
            config,
            scene,
            egui_renderer,
            egui_state,
        });
        Ok(())
    }

    fn frame(&mut self, event_loop: &ActiveEventLoop) {
        let now = Instant::now();
        let dt = now.duration_since(self.last_frame).as_secs_f64().min(0.1);
        self.last_frame = now;
        if let Some(script) = self.script {
            // Scripted runs step a fixed amount per frame, so they do not depend on the frame rate.
            self.sim.advance(0.05);
            if self.sim.time_s >= script.rudder_at_s && self.settings.rudder_deg != script.rudder_deg {
                self.settings.rudder_deg = script.rudder_deg;
                self.apply_settings();
            }
            if self.sim.time_s >= script.exit_after_s {
                let s = &self.sim.state;
                println!(
                    "{}",
                    serde_json::json!({
                        "time_s": self.sim.time_s,
                        "heading_deg": s.attitude_rad.z.to_degrees(),
                        "x_m": s.position_m.x,
                        "y_m": s.position_m.y,
                        "rudder_deg": self.settings.rudder_deg,
                        "frames_presented": self.frames_presented,
                    })
                );
                event_loop.exit();
                return;
            }
        } else if !self.settings.paused {
            self.sim.advance(dt * self.settings.time_scale);
        }
        let target = if self.settings.dorsal_deployed { 1.0 } else { 0.0 };
        let step = (dt as f32) * 1.5;
        self.dorsal_deploy += (target - self.dorsal_deploy).clamp(-step, step);
        self.camera.mode = if self.settings.follow_camera {
            CameraMode::Follow
        } else {
            CameraMode::Orbit
        };
        if self.camera.mode == CameraMode::Follow {
            let p = self.sim.state.position_m;
            self.camera.target_m = glam::Vec3::new(p.x as f32, p.y as f32, p.z as f32);
        }

        let Some(g) = self.graphics.as_mut() else { return };
        let raw_input = g.egui_state.take_egui_input(&g.window);
        let mut actions = Actions::default();
        let mut scene_rect = egui::Rect::NOTHING;
        let view = PanelView {
            sim: &self.sim,
            prediction: &self.prediction,
            coefficients: &self.coefficients,
            status: &self.status,
        };
        let settings = &mut self.settings;
        let output = self.egui_ctx.run_ui(raw_input, |ui| {
            actions = control_panel(ui, settings, &view);
            plot_panel(ui, view.sim);
            scene_rect = ui.available_rect_before_wrap();
        });
        g.egui_state.handle_platform_output(&g.window, output.platform_output);
        let pixels_per_point = output.pixels_per_point;
        let paint_jobs = self.egui_ctx.tessellate(output.shapes, pixels_per_point);
        // egui's texture changes are applied every frame, drawn or not (an unapplied delta is a bug).
        let mut textures = output.textures_delta;
        for (id, deltas) in textures.set.drain() {
            for delta in deltas {
                g.egui_renderer.update_texture(&g.gpu.device, &g.gpu.queue, id, &delta);
            }
        }
        let to_free: Vec<egui::TextureId> = textures.free.drain().collect();

        let frame = match g.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(f) | wgpu::CurrentSurfaceTexture::Suboptimal(f) => f,
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                // Reconfigure and try again next frame.
                if g.config.width > 0 && g.config.height > 0 {
                    g.surface.configure(&g.gpu.device, &g.config);
                }
                to_free.iter().for_each(|id| g.egui_renderer.free_texture(id));
                return;
            }
            _ => {
                to_free.iter().for_each(|id| g.egui_renderer.free_texture(id));
                return;
            }
        };
        let view_tex = frame.texture.create_view(&Default::default());
        let (w, h) = (g.config.width, g.config.height);
        let mut encoder = g
            .gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("frame") });
        let viewport = [
            (scene_rect.min.x * pixels_per_point).clamp(0.0, w as f32),
            (scene_rect.min.y * pixels_per_point).clamp(0.0, h as f32),
            (scene_rect.width() * pixels_per_point).clamp(1.0, w as f32),
            (scene_rect.height() * pixels_per_point).clamp(1.0, h as f32),
        ];
        let forces = self.sim.forces();
        let scene_frame = build(&FrameInput {
            model: &self.sim.model,
            state: &self.sim.state,
            controls: &self.sim.controls,
            dorsal_deploy: self.dorsal_deploy,
            forces: Some((
                &forces,
                ArrowOptions {
                    visible: self.settings.visible_forces,
                    newtons_per_m: self.settings.newtons_per_m,
                },
            )),
            trail: &self.sim.trail,
            camera: &self.camera,
            aspect: viewport[2] / viewport[3],
        });
        g.scene.render(
            &g.gpu.device,
            &g.gpu.queue,
            &mut encoder,
            &view_tex,
            (w, h),
            Some(viewport),
            &scene_frame,
        );

        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [w, h],
            pixels_per_point,
        };
        let extra = g
            .egui_renderer
            .update_buffers(&g.gpu.device, &g.gpu.queue, &mut encoder, &paint_jobs, &screen);
        {
            let pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("egui"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &view_tex,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Load,
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            let mut pass = pass.forget_lifetime();
            g.egui_renderer.render(&mut pass, &paint_jobs, &screen);
        }
        g.gpu.queue.submit(extra.into_iter().chain([encoder.finish()]));
        g.gpu.queue.present(frame);
        self.frames_presented += 1;
        to_free.iter().for_each(|id| g.egui_renderer.free_texture(id));

        if actions.changed {
            self.apply_settings();
        }
        if actions.reset {
            self.sim.reset();
        }
        if actions.record {
            self.save_recording();
        }
    }
}

/// Seconds since the Unix epoch, for file names.
fn chrono_free_stamp() -> u64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs())
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.graphics.is_none() {
            if let Err(e) = self.init_graphics(event_loop) {
                self.error = Some(e);
                event_loop.exit();
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let Some(g) = self.graphics.as_mut() else { return };
        let consumed = g.egui_state.on_window_event(&g.window, &event).consumed;
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            // A zero size (minimised) is not configured; rendering resumes at the next real size.
            WindowEvent::Resized(size) if size.width > 0 && size.height > 0 => {
                g.config.width = size.width;
                g.config.height = size.height;
                g.surface.configure(&g.gpu.device, &g.config);
            }
            WindowEvent::RedrawRequested if g.window.inner_size().width > 0 && g.window.inner_size().height > 0 => {
                self.frame(event_loop);
            }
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

    fn about_to_wait(&mut self, _event_loop: &ActiveEventLoop) {
        if let Some(g) = &self.graphics {
            g.window.request_redraw();
        }
    }
}
