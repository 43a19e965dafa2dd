//! A window's surface on its device: found at once natively, asynchronously on the web; what the app draws into
//! once the platform has connected it.

use std::cell::RefCell;
use std::rc::Rc;
use std::sync::Arc;

use anyhow::Result;
use winit::window::Window;

use crate::render::gpu::Gpu;

/// A window's surface on its device, configured: what [`connect`] finds, at once natively, asynchronously on the
/// web.
pub struct Connected {
    /// The window (or the page's canvas).
    pub window: Arc<Window>,
    /// Its surface.
    pub surface: wgpu::Surface<'static>,
    /// The device.
    pub gpu: Gpu,
    /// The surface's configuration.
    pub config: wgpu::SurfaceConfiguration,
}

/// Where a connection lands when it is ready.
pub type Pending = Rc<RefCell<Option<Result<Connected>>>>;

/// Finds a device for `window` on `instance` and configures its surface: an sRGB format with its plain view where
/// the backend has surface view formats, else (WebGL2) a plain format, which presents by a copy (an sRGB canvas
/// presents through a shader that re-encodes every pixel, which a CPU renderer pays for each frame); copies into it
/// where the surface allows them (WebGL2 does not: the painter then composites its panel layer by a draw).
pub async fn connect(instance: wgpu::Instance, window: Arc<Window>) -> Result<Connected> {
    let surface = instance.create_surface(window.clone())?;
    let gpu = Gpu::request(instance, Some(&surface)).await?;
    let caps = surface.get_capabilities(&gpu.adapter);
    let views = gpu
        .adapter
        .get_downlevel_capabilities()
        .flags
        .contains(wgpu::DownlevelFlags::SURFACE_VIEW_FORMATS);
    let format = caps
        .formats
        .iter()
        .copied()
        .find(|f| f.is_srgb() == views)
        .unwrap_or(caps.formats[0]);
    let size = window.inner_size();
    let view_formats = if views { view_formats(format) } else { Vec::new() };
    // Copies into the surface let the painter keep the panels in a layer (viewer::paint).
    let copyable = caps.usages & wgpu::TextureUsages::COPY_DST;
    let config = wgpu::SurfaceConfiguration {
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | copyable,
        format,
        width: size.width.max(1),
        height: size.height.max(1),
        present_mode: wgpu::PresentMode::AutoVsync,
        desired_maximum_frame_latency: 2,
        alpha_mode: caps.alpha_modes[0],
        view_formats,
        color_space: Default::default(),
    };
    surface.configure(&gpu.device, &config);
    Ok(Connected {
        window,
        surface,
        gpu,
        config,
    })
}

/// What a target that takes no copies holds at the start of a frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TargetMemory {
    /// Anything (a swapchain's next buffer): the panels' layer is written onto it every frame.
    Forgotten,
    /// What the last frame drew, as a texture keeps it: a frame loads it and draws only what changed.
    Kept,
    /// What the last frame drew, in the WebGL2 canvas's surface: one texture, which every present blits onto the
    /// canvas (wgpu-hal 30, `gles/web.rs`) and is made anew only when the surface is configured (the painter is
    /// told: [`super::paint::LabPainter::forget_target`]). wgpu takes each frame's surface texture for a new one and would clear
    /// it on a load, so a frame leaves it as it is and draws only what changed.
    KeptSurface,
}

/// The view formats a lab target of `format` must allow: its other srgb-ness.
pub fn view_formats(format: wgpu::TextureFormat) -> Vec<wgpu::TextureFormat> {
    [format.add_srgb_suffix(), format.remove_srgb_suffix()]
        .into_iter()
        .filter(|f| *f != format)
        .collect()
}
