//! A program's colour drawn into a texture that stays on the GPU: what a viewer shows.
//!
//! [`Canvas::draw`] runs a [`Kernel`] over a 2D grid into a storage buffer and, in the same
//! submission, a small second pass copies each sample's first three output words (linear RGB)
//! into an `Rgba16Float` texture that a renderer can sample, linear or sRGB-encoded (what a UI
//! renderer that blends in gamma space, such as egui's, expects of a texture). Nothing is read
//! back to the CPU; only the uniform values travel each frame, and no pipeline is built after
//! the first draw.

use std::sync::Arc;

use worley_shade::{Grid, UniformValues};

use crate::device::{Gpu, GpuError};
use crate::kernel::{Kernel, buffer, map_bytes};

/// The texture format of a canvas: linear RGB, filterable, writable from a compute shader.
pub const CANVAS_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;

/// How the canvas stores colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Encoding {
    /// Linear RGB, as the program computes it.
    Linear,
    /// sRGB-encoded RGB (the transfer function applied), for renderers that treat texture
    /// values as display colours.
    Srgb,
}

/// Copies RGB out of the kernel's output words into the canvas texture.
const BLIT: &str = r"
struct Blit { width: u32, height: u32, stride: u32, srgb: u32 }
@group(0) @binding(0) var<uniform> blit: Blit;
@group(0) @binding(1) var<storage, read> words: array<u32>;
@group(0) @binding(2) var image: texture_storage_2d<rgba16float, write>;

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if (id.x >= blit.width || id.y >= blit.height) {
        return;
    }
    let i = (id.y * blit.width + id.x) * blit.stride;
    let linear = vec3<f32>(bitcast<f32>(words[i]), bitcast<f32>(words[i + 1u]), bitcast<f32>(words[i + 2u]));
    var rgb = clamp(linear, vec3<f32>(0.0), vec3<f32>(1.0));
    if (blit.srgb != 0u) {
        rgb = select(1.055 * pow(rgb, vec3<f32>(1.0 / 2.4)) - 0.055, rgb * 12.92, rgb <= vec3<f32>(0.0031308));
    }
    textureStore(image, vec2<i32>(id.xy), vec4<f32>(rgb, 1.0));
}
";

/// A `width` x `height` texture that kernels draw their colour into, on the GPU.
#[derive(Debug)]
pub struct Canvas {
    gpu: Gpu,
    size: [u32; 2],
    encoding: Encoding,
    texture: wgpu::Texture,
    view: wgpu::TextureView,
    output: wgpu::Buffer,
    params: wgpu::Buffer,
    blit_params: wgpu::Buffer,
    blit: Arc<wgpu::ComputePipeline>,
}

impl Canvas {
    /// A black canvas of `width` x `height` pixels on `gpu`, storing colour as `encoding`.
    pub fn new(gpu: &Gpu, width: u32, height: u32, encoding: Encoding) -> Result<Canvas, GpuError> {
        let side = gpu.limits.max_texture_dimension_2d;
        if width == 0 || height == 0 || width > side || height > side {
            return Err(GpuError::TooLarge {
                size: [width, height, 1],
                why: format!("a canvas side must be 1 to {side} pixels"),
            });
        }
        let texture = gpu.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("canvas"),
            size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: CANVAS_FORMAT,
            usage: wgpu::TextureUsages::STORAGE_BINDING
                | wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        let uniform = wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST;
        Ok(Canvas {
            gpu: gpu.clone(),
            size: [width, height],
            encoding,
            texture,
            view,
            output: buffer(&gpu.device, "canvas output", 16, wgpu::BufferUsages::STORAGE),
            params: buffer(&gpu.device, "canvas params", 16, uniform),
            blit_params: buffer(&gpu.device, "canvas blit", 16, uniform),
            blit: gpu.pipeline(BLIT)?,
        })
    }

    /// Width and height in pixels.
    #[must_use]
    pub fn size(&self) -> [u32; 2] {
        self.size
    }

    /// The texture (format [`CANVAS_FORMAT`]).
    #[must_use]
    pub fn texture(&self) -> &wgpu::Texture {
        &self.texture
    }

    /// A view of the whole texture, for sampling.
    #[must_use]
    pub fn view(&self) -> &wgpu::TextureView {
        &self.view
    }

    /// Draws `kernel` (a 2D program whose first three outputs are linear RGB) over `grid`, whose
    /// size must be the canvas's, with `uniforms`. Submits the work and returns at once.
    pub fn draw(&mut self, kernel: &Kernel, grid: &Grid, uniforms: &UniformValues) -> Result<(), GpuError> {
        let [w, h] = self.size;
        let shader = kernel.shader();
        if grid.size != [w, h, 1] {
            return Err(GpuError::TooLarge {
                size: grid.size,
                why: format!("a {w}x{h} canvas draws a {w}x{h}x1 grid"),
            });
        }
        if shader.words_per_sample < 3 {
            return Err(GpuError::Wgpu(format!(
                "a canvas shows RGB, but the program has {} output words",
                shader.words_per_sample
            )));
        }
        let samples = u64::from(w) * u64::from(h);
        let bytes = samples * 4 * u64::from(shader.words_per_sample);
        if (samples as usize) > kernel.max_tile_samples() {
            return Err(GpuError::TooLarge { size: grid.size, why: "one dispatch's output buffer".into() });
        }
        let device = &self.gpu.device;
        if self.output.size() < bytes {
            self.output = buffer(device, "canvas output", bytes, wgpu::BufferUsages::STORAGE);
        }
        let params = shader.tile_params_bytes(grid, [0, 0, 0], grid.size, uniforms);
        if self.params.size() < params.len() as u64 {
            let usage = wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST;
            self.params = buffer(device, "canvas params", params.len() as u64, usage);
        }
        let queue = &self.gpu.queue;
        queue.write_buffer(&self.params, 0, &params);
        let srgb = u32::from(self.encoding == Encoding::Srgb);
        let blit: Vec<u8> =
            [w, h, shader.words_per_sample, srgb].iter().flat_map(|v| v.to_le_bytes()).collect();
        queue.write_buffer(&self.blit_params, 0, &blit);

        let program = kernel.bind_group(&self.params, &self.output);
        let copy = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("canvas blit"),
            layout: &self.blit.get_bind_group_layout(0),
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: self.blit_params.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: self.output.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 2, resource: wgpu::BindingResource::TextureView(&self.view) },
            ],
        });
        let wg = shader.workgroup_size;
        let mut enc =
            device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("canvas") });
        {
            let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("canvas"),
                timestamp_writes: None,
            });
            pass.set_pipeline(kernel.pipeline());
            pass.set_bind_group(0, &program, &[]);
            pass.dispatch_workgroups(w.div_ceil(wg[0]), h.div_ceil(wg[1]), 1);
            pass.set_pipeline(&self.blit);
            pass.set_bind_group(0, &copy, &[]);
            pass.dispatch_workgroups(w.div_ceil(8), h.div_ceil(8), 1);
        }
        queue.submit([enc.finish()]);
        match self.gpu.take_error() {
            Some(e) => Err(GpuError::Wgpu(e)),
            None => Ok(()),
        }
    }

    /// Reads the texture back: RGBA, four floats per pixel, row after row from the top. Waits
    /// for the GPU; meant for saving and for tests, not for every frame.
    pub fn read(&self) -> Result<Vec<f32>, GpuError> {
        let [w, h] = self.size;
        let row = (u64::from(w) * 8).next_multiple_of(u64::from(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT));
        let device = &self.gpu.device;
        let usage = wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST;
        let readback = buffer(device, "canvas readback", row * u64::from(h), usage);
        let mut enc = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("read") });
        enc.copy_texture_to_buffer(
            self.texture.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(row as u32),
                    rows_per_image: Some(h),
                },
            },
            wgpu::Extent3d { width: w, height: h, depth_or_array_layers: 1 },
        );
        let index = self.gpu.queue.submit([enc.finish()]);
        let bytes = map_bytes(&self.gpu, &readback, row * u64::from(h), index)?;
        let mut rgba = Vec::with_capacity((w * h * 4) as usize);
        for line in bytes.chunks_exact(row as usize) {
            let texels = &line[..w as usize * 8];
            rgba.extend(texels.chunks_exact(2).map(|c| f16_to_f32(u16::from_le_bytes([c[0], c[1]]))));
        }
        Ok(rgba)
    }
}

/// An IEEE half-precision float as `f32` (exact: every half is an `f32`).
fn f16_to_f32(h: u16) -> f32 {
    let sign = if h & 0x8000 != 0 { -1.0 } else { 1.0 };
    let exponent = i32::from((h >> 10) & 0x1f);
    let mantissa = f32::from(h & 0x3ff);
    sign * match exponent {
        0 => mantissa * 2f32.powi(-24),
        31 if mantissa == 0.0 => f32::INFINITY,
        31 => f32::NAN,
        e => (1.0 + mantissa / 1024.0) * 2f32.powi(e - 15),
    }
}

#[cfg(test)]
mod tests {
    use super::f16_to_f32;

    #[test]
    fn halves_become_floats() {
        assert_eq!(f16_to_f32(0x3c00), 1.0);
        assert_eq!(f16_to_f32(0xc000), -2.0);
        assert_eq!(f16_to_f32(0x3555), 0.333_251_95);
        assert_eq!(f16_to_f32(0x0001), 2f32.powi(-24));
        assert_eq!(f16_to_f32(0x7bff), 65504.0);
        assert!(f16_to_f32(0x7e00).is_nan());
    }
}
