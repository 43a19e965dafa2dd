//! Rendering one frame without a window, read back to RGBA pixels (for `dorsal screenshot` and the render tests).

use super::frame::Frame;
use super::gpu::Gpu;
use super::scene::{Coverage, SceneRenderer};
use dorsal_core::model::hull::MyringHull;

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
        let scene = SceneRenderer::new(&gpu.device, FORMAT, hull, gpu.scene_samples());
        let texture = target_texture(&gpu.device, size, FORMAT, &[], true);
        let (readback, padded_row_bytes) = readback_buffer(&gpu.device, size);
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
        self.scene.render(
            device,
            &self.gpu.queue,
            &mut encoder,
            &view,
            self.size,
            None,
            Coverage::Whole,
            frame,
        );
        self.gpu.queue.submit([encoder.finish()]);
        read_back(&self.gpu, &self.texture, &self.readback, self.padded_row_bytes)
    }
}

/// A colour texture that can be rendered into and read back, of `size` pixels, viewable as `view_formats` too, and
/// copied into when `copies` (as a desktop surface; a WebGL2 canvas is not).
pub fn target_texture(
    device: &wgpu::Device,
    size: (u32, u32),
    format: wgpu::TextureFormat,
    view_formats: &[wgpu::TextureFormat],
    copies: bool,
) -> wgpu::Texture {
    let copy_dst = if copies {
        wgpu::TextureUsages::COPY_DST
    } else {
        wgpu::TextureUsages::empty()
    };
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some("offscreen"),
        size: wgpu::Extent3d {
            width: size.0,
            height: size.1,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC | copy_dst,
        view_formats,
    })
}

/// A mappable buffer for [`read_back`] of a texture `size` pixels (4 bytes each), and its padded row length.
pub fn readback_buffer(device: &wgpu::Device, size: (u32, u32)) -> (wgpu::Buffer, u32) {
    let padded_row_bytes =
        (size.0 * 4).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size: (padded_row_bytes * size.1) as u64,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    (buffer, padded_row_bytes)
}

/// Copies `texture` (4 bytes a pixel, RGBA or BGRA) into `buffer` and reads it as RGBA rows, top to bottom.
pub fn read_back(gpu: &Gpu, texture: &wgpu::Texture, buffer: &wgpu::Buffer, padded_row_bytes: u32) -> Image {
    let (width, height) = (texture.width(), texture.height());
    let mut encoder = gpu.device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
        label: Some("readback"),
    });
    encoder.copy_texture_to_buffer(
        texture.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded_row_bytes),
                rows_per_image: Some(height),
            },
        },
        wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
    );
    gpu.queue.submit([encoder.finish()]);
    let slice = buffer.slice(..);
    slice.map_async(wgpu::MapMode::Read, |_| {});
    gpu.device
        .poll(wgpu::PollType::wait_indefinitely())
        .expect("the device answers");
    let mut rgba = Vec::with_capacity((width * height * 4) as usize);
    {
        let data = slice.get_mapped_range().expect("the readback buffer is mapped");
        for row in data.chunks(padded_row_bytes as usize).take(height as usize) {
            rgba.extend_from_slice(&row[..(width * 4) as usize]);
        }
    }
    buffer.unmap();
    if matches!(
        texture.format(),
        wgpu::TextureFormat::Bgra8Unorm | wgpu::TextureFormat::Bgra8UnormSrgb
    ) {
        rgba.chunks_exact_mut(4).for_each(|p| p.swap(0, 2));
    }
    Image { width, height, rgba }
}
