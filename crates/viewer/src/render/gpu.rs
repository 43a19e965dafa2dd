//! The GPU device: found once, with or without a window surface. No usable adapter is a clear error, not a panic.

/// Instance, adapter, device and queue.
pub struct Gpu {
    /// The wgpu instance.
    pub instance: wgpu::Instance,
    /// The adapter in use.
    pub adapter: wgpu::Adapter,
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
}

/// Why no GPU device could be had.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GpuError {
    /// No adapter fits (no GPU and no CPU Vulkan/GL driver).
    #[error(
        "no usable graphics adapter ({0}); install a Vulkan driver (e.g. Debian's mesa-vulkan-drivers) or use the \
         headless subcommands: dorsal turn, sweep, report, coeffs"
    )]
    NoAdapter(String),
    /// The adapter refused a device.
    #[error("the graphics adapter refused a device: {0}")]
    Device(String),
}

impl Gpu {
    /// A device for offscreen rendering (natively: it waits for the device).
    pub fn headless() -> Result<Self, GpuError> {
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        pollster::block_on(Self::request(instance, None))
    }

    /// A device for offscreen rendering on one of `backends` only (the render tests' OpenGL run).
    pub fn headless_on(backends: wgpu::Backends) -> Result<Self, GpuError> {
        let mut descriptor = wgpu::InstanceDescriptor::new_without_display_handle();
        descriptor.backends = backends;
        pollster::block_on(Self::request(wgpu::Instance::new(descriptor), None))
    }

    /// A device that can present to `surface` (created from `instance`), within WebGL2's limits so that the same
    /// renderer runs in a browser.
    pub async fn request(instance: wgpu::Instance, surface: Option<&wgpu::Surface<'_>>) -> Result<Self, GpuError> {
        let adapter = instance
            .request_adapter(&wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::HighPerformance,
                compatible_surface: surface,
                force_fallback_adapter: false,
                ..Default::default()
            })
            .await
            .map_err(|e| GpuError::NoAdapter(e.to_string()))?;
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("dorsal"),
                required_limits: wgpu::Limits::downlevel_webgl2_defaults().using_resolution(adapter.limits()),
                ..Default::default()
            })
            .await
            .map_err(|e| GpuError::Device(e.to_string()))?;
        Ok(Self {
            instance,
            adapter,
            device,
            queue,
        })
    }

    /// How many samples the 3-D scene takes: [`MSAA_SAMPLES`](super::scene::MSAA_SAMPLES) on a GPU, 1 on a CPU
    /// driver (where resolving the multisampled target dominates the frame).
    pub fn scene_samples(&self) -> u32 {
        if self.is_cpu() {
            1
        } else {
            super::scene::MSAA_SAMPLES
        }
    }

    /// Whether the adapter is a CPU driver (llvmpipe, SwiftShader), where every pixel is shaded on the CPU.
    pub fn is_cpu(&self) -> bool {
        self.adapter.get_info().device_type == wgpu::DeviceType::Cpu
    }

    /// The adapter's name and backend, for logs.
    pub fn describe(&self) -> String {
        let info = self.adapter.get_info();
        format!("{} ({:?}, {:?})", info.name, info.backend, info.device_type)
    }
}
