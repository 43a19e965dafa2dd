//! Rendering one frame without a window, read back to RGBA pixels (for `dorsal screenshot` and the render tests).

use super::frame::Frame;
use super::gpu::Gpu;
use super::scene::SceneRenderer;
use crate::model::hull::MyringHull;

/// The offscreen colour format (sRGB, so the PNG looks as the window does).
pub const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

/// An offscreen renderer of a fixed size.
pub struct Offscreen {
    /// The device.
    pub gpu: Gpu,
    /// The scene renderer.
    pub scene: SceneRenderer,
    size: (u32, u32),
    texture: wgpu::Texture,
    readback: wgpu::Buffer,
    padded_row_bytes: u32,
}

/// An RGBA8 image, rows top to bottom.
#[derive(Debug, Clone, PartialEq)]
pub struct Image {
    /// Width (px).
    pub width: u32,
    /// Height (px).
    pub height: u32,
    /// RGBA bytes, `width × height × 4`.
    pub rgba: Vec<u8>,
}

impl Image {
    /// The pixel at (x, y).
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 4] {
        let i = ((y * self.width + x) * 4) as usize;
        [self.rgba[i], self.rgba[i + 1], self.rgba[i + 2], self.rgba[i + 3]]
    }

    /// Encodes as PNG.
    pub fn to_png(&self) -> Vec<u8> {
        let mut out = Vec::new();
        use image::ImageEncoder;
        image::codecs::png::PngEncoder::new(&mut out)
            .write_image(&self.rgba, self.width, self.height, image::ColorType::Rgba8)
            .expect("encoding an in-memory PNG cannot fail");
        out
    }
}

impl Offscreen {
    /// A renderer of `size` pixels on a headless device.
    pub fn new(gpu: Gpu, size: (u32, u32), hull: &MyringHull) -> Self {
        let scene = SceneRenderer::new(&gpu.device, FORMAT, hull);
        let texture = gpu.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("offscreen"),
            size: wgpu::Extent3d {
                width: size.0,
                height: size.1,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let padded_row_bytes =
            (size.0 * 4).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let readback = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: (padded_row_bytes * size.1) as u64,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        Self {
            gpu,
            scene,
            size,
            texture,
            readback,
            padded_row_bytes,
        }
    }

    /// Renders a frame and reads it back.
    pub fn render(&mut self, frame: &Frame) -> Image {
        let device = &self.gpu.device;
        let view = self.texture.create_view(&Default::default());
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("offscreen"),
        });
        self.scene
            .render(device, &self.gpu.queue, &mut encoder, &view, self.size, None, frame);
        encoder.copy_texture_to_buffer(
            self.texture.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &self.readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(self.padded_row_bytes),
                    rows_per_image: Some(self.size.1),
                },
            },
            wgpu::Extent3d {
                width: self.size.0,
                height: self.size.1,
                depth_or_array_layers: 1,
            },
        );
        self.gpu.queue.submit([encoder.finish()]);
        let slice = self.readback.slice(..);
        slice.map_async(wgpu::MapMode::Read, |_| {});
        device
            .poll(wgpu::PollType::wait_indefinitely())
            .expect("the device answers");
        let mut rgba = Vec::with_capacity((self.size.0 * self.size.1 * 4) as usize);
        {
            let data = slice.get_mapped_range().expect("the readback buffer is mapped");
            for row in data.chunks(self.padded_row_bytes as usize).take(self.size.1 as usize) {
                rgba.extend_from_slice(&row[..(self.size.0 * 4) as usize]);
            }
        }
        self.readback.unmap();
        Image {
            width: self.size.0,
            height: self.size.1,
            rgba,
        }
    }
}
