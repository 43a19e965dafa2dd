//! The viewer on a desktop: a winit window, the device found at once (pollster), files written and read by path,
//! sessions saved as rerun recordings.

use std::path::Path;
use std::sync::Arc;

use anyhow::Result;
use winit::event_loop::ActiveEventLoop;
use winit::window::{Window, WindowAttributes};

use super::surface::{connect, Pending, TargetMemory};
use crate::render::gpu::Gpu;
use crate::ui::Platform;
use dorsal_core::engine::program::Maneuver;
use dorsal_core::model::vehicle::Vehicle;
use dorsal_lab::lab::session::Session;
use dorsal_outputs::output::AtomicOutput;

/// A desktop opens files by path and saves recordings.
pub const CAPABILITIES: Platform = Platform {
    paths: true,
    recordings: true,
};

/// Whether a display server is reachable (X11 or Wayland).
pub fn display_available() -> bool {
    std::env::var_os("DISPLAY").is_some_and(|d| !d.is_empty())
        || std::env::var_os("WAYLAND_DISPLAY").is_some_and(|d| !d.is_empty())
}

/// A window of `size` (px).
pub fn window_attributes(size: (u32, u32)) -> WindowAttributes {
    Window::default_attributes().with_inner_size(winit::dpi::PhysicalSize::new(size.0, size.1))
}

/// Connects `window` to a device before returning (the display's own handle for the instance).
pub fn connect_window(event_loop: &ActiveEventLoop, window: Arc<Window>, pending: Pending) {
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_with_display_handle_from_env(Box::new(
        event_loop.owned_display_handle(),
    )));
    *pending.borrow_mut() = Some(pollster::block_on(connect(instance, window)));
}

/// An error that ends the app is returned by [`super::run`]; nothing to show here.
pub fn fail(_error: &anyhow::Error) {}

/// A desktop window always shows the lab (the present-only floor is the page's, for its test).
pub fn floor_page() -> bool {
    false
}

/// A desktop window is never switched to the floor's frames.
pub fn floor_asked() -> bool {
    false
}

/// A line for the terminal.
pub fn log(line: &str) {
    eprintln!("{line}");
}

/// Nothing watches the frames of a desktop window.
pub fn frame_started(_status: &dyn Fn() -> serde_json::Value) {}

/// What a desktop surface holds at the start of a frame: a swapchain may hand back any of its buffers.
pub fn surface_memory(_gpu: &Gpu) -> TargetMemory {
    TargetMemory::Forgotten
}

/// Files are opened by path on a desktop: there is no picker to ask.
pub fn ask_open() {}

/// Files picked outside the UI: none on a desktop (dropped files arrive as paths).
pub fn take_opened() -> Option<(String, String)> {
    None
}

/// Writes `bytes` to `name` in the working directory, whole or not at all; the status line.
pub fn save(name: &str, what: &str, _mime: &str, bytes: &[u8]) -> Result<String> {
    let out = AtomicOutput::reserve(Path::new(name), what)?;
    out.write_all(bytes)?;
    Ok(format!("saved {name}"))
}

/// Saves the session (vehicle, ghost and its maneuver file's text) as a rerun recording `name`; the status line.
pub fn save_recording(session: &Session, maneuver_file: &str, name: &str) -> Result<String> {
    let out = AtomicOutput::reserve(Path::new(name), "recording")?;
    let rec = rerun::RecordingStreamBuilder::new("dorsal")
        .with_blueprint(rerun::blueprint::Blueprint::auto())
        .save(out.temp_path())?;
    let ghost = session.ghost.as_ref().map(|g| (g.models(), g.run()));
    dorsal_outputs::record::log_session(
        &rec,
        (session.main.models(), session.main.run()),
        ghost,
        session.time_s,
        maneuver_file,
    )?;
    rec.flush_blocking()?;
    drop(rec);
    out.commit()?;
    Ok(format!("saved {name}"))
}

/// The vehicle a maneuver or scenario file names (a vehicle path relative to `file` is read from beside it).
pub fn maneuver_vehicle(maneuver: &Maneuver, file: &Path) -> Result<Vehicle> {
    Ok(dorsal_outputs::input::maneuver_vehicle(maneuver, file)?)
}
