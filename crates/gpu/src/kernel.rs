//! A program as a compute pipeline, rendered over grids in tiles.

use std::sync::{Arc, mpsc};
use std::time::{Duration, Instant};

use worley_shade::wgsl::{self, ComputeShader};
use worley_shade::{Grid, Program, UniformValues};

use crate::device::{Gpu, GpuError};

/// A compiled program, ready to render grids; made by [`Gpu::kernel`].
#[derive(Clone, Debug)]
pub struct Kernel {
    gpu: Gpu,
    shader: ComputeShader,
    pipeline: Arc<wgpu::ComputePipeline>,
}

/// The result of [`Kernel::render`].
#[derive(Clone, Debug, PartialEq)]
pub struct Rendered {
    /// Output words, sample after sample (the layout of `Evaluator::run_grid`).
    pub words: Vec<u32>,
    /// Time the compute passes took on the GPU, if the adapter has timestamps.
    pub gpu_seconds: Option<f64>,
    /// Wall-clock time of the whole render, upload and readback included.
    pub wall_seconds: f64,
    /// Number of tiles the grid was split into.
    pub tiles: usize,
}

impl Rendered {
    /// Samples per second: by GPU time where known, else by wall-clock time.
    #[must_use]
    pub fn samples_per_second(&self, samples: usize) -> f64 {
        samples as f64 / self.gpu_seconds.unwrap_or(self.wall_seconds).max(1e-12)
    }
}

impl Gpu {
    /// The program as a compute pipeline over a `dims`-dimensional grid (1 to 3), the input
    /// `position` taking the grid point. The pipeline is compiled on first use and shared by
    /// every kernel of the same shader.
    pub fn kernel(&self, program: &Program, position: &str, dims: u32) -> Result<Kernel, GpuError> {
        let shader = wgsl::compute(program, position, dims)?;
        let pipeline = self.pipeline(&shader.source)?;
        Ok(Kernel { gpu: self.clone(), shader, pipeline })
    }
}

pub(crate) fn buffer(
    device: &wgpu::Device,
    label: &str,
    size: u64,
    usage: wgpu::BufferUsages,
) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size,
        usage,
        mapped_at_creation: false,
    })
}

impl Kernel {
    /// The compute shader this kernel runs.
    #[must_use]
    pub fn shader(&self) -> &ComputeShader {
        &self.shader
    }

    /// The compute pipeline.
    pub(crate) fn pipeline(&self) -> &wgpu::ComputePipeline {
        &self.pipeline
    }

    /// The pipeline's bindings: the parameter block and the output words.
    pub(crate) fn bind_group(&self, params: &wgpu::Buffer, output: &wgpu::Buffer) -> wgpu::BindGroup {
        self.gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("worley program"),
            layout: &self.pipeline.get_bind_group_layout(0),
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: params.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: output.as_entire_binding() },
            ],
        })
    }

    /// Most samples one dispatch may write, from the device's buffer limits.
    #[must_use]
    pub fn max_tile_samples(&self) -> usize {
        let l = &self.gpu.limits;
        let bytes = l.max_storage_buffer_binding_size.min(l.max_buffer_size);
        (bytes / (4 * u64::from(self.shader.words_per_sample.max(1)))) as usize
    }

    /// Evaluates the program at every point of `grid` with `uniforms`, in as few tiles as the
    /// device allows.
    pub fn render(&self, grid: &Grid, uniforms: &UniformValues) -> Result<Rendered, GpuError> {
        self.render_tiled(grid, uniforms, self.max_tile_samples())
    }

    /// As [`Kernel::render`], with tiles of at most `tile_samples` samples (memory stays
    /// bounded by one tile's output).
    pub fn render_tiled(
        &self,
        grid: &Grid,
        uniforms: &UniformValues,
        tile_samples: usize,
    ) -> Result<Rendered, GpuError> {
        let start = Instant::now();
        let wg = self.shader.workgroup_size;
        let max_groups = self.gpu.limits.max_compute_workgroups_per_dimension;
        let budget = tile_samples.min(self.max_tile_samples()).max(1);
        // Tile extents: whole rows first, then whole planes.
        let [sx, sy, sz] = grid.size;
        let tx = sx.min(budget as u32).min(max_groups.saturating_mul(wg[0]));
        let ty = sy.min((budget / tx.max(1) as usize).max(1) as u32).min(max_groups.saturating_mul(wg[1]));
        let tz = sz
            .min((budget / (tx.max(1) * ty.max(1)) as usize).max(1) as u32)
            .min(max_groups.saturating_mul(wg[2]));
        if tx == 0 || ty == 0 || tz == 0 {
            return Err(GpuError::TooLarge { size: grid.size, why: "empty tile".into() });
        }
        let wps = self.shader.words_per_sample as usize;
        let mut words = vec![0u32; grid.len() * wps];
        let tile_bytes = (tx as u64) * (ty as u64) * (tz as u64) * 4 * wps as u64;
        let device = &self.gpu.device;
        let usage = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC;
        let out = buffer(device, "output", tile_bytes, usage);
        let readback = buffer(
            device,
            "readback",
            tile_bytes,
            wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        );
        let params = buffer(
            device,
            "params",
            u64::from(self.shader.params_size),
            wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        );
        let bind = self.bind_group(&params, &out);
        let timer = self.gpu.adapter().timestamps.then(|| Timer::new(device));
        let mut gpu_seconds = timer.as_ref().map(|_| 0.0);
        let mut tiles = 0;
        for bz in (0..sz).step_by(tz as usize) {
            for by in (0..sy).step_by(ty as usize) {
                for bx in (0..sx).step_by(tx as usize) {
                    let size = [tx.min(sx - bx), ty.min(sy - by), tz.min(sz - bz)];
                    let bytes = self.shader.tile_params_bytes(grid, [bx, by, bz], size, uniforms);
                    self.gpu.queue.write_buffer(&params, 0, &bytes);
                    let mut enc = device
                        .create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("tile") });
                    {
                        let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
                            label: Some("tile"),
                            timestamp_writes: timer.as_ref().map(Timer::writes),
                        });
                        pass.set_pipeline(&self.pipeline);
                        pass.set_bind_group(0, &bind, &[]);
                        pass.dispatch_workgroups(
                            size[0].div_ceil(wg[0]),
                            size[1].div_ceil(wg[1]),
                            size[2].div_ceil(wg[2]),
                        );
                    }
                    let n = size.iter().map(|&s| s as u64).product::<u64>() * 4 * wps as u64;
                    enc.copy_buffer_to_buffer(&out, 0, &readback, 0, n);
                    if let Some(t) = &timer {
                        t.resolve(&mut enc);
                    }
                    let index = self.gpu.queue.submit([enc.finish()]);
                    let tile = self.read(&readback, n, index)?;
                    if let (Some(t), Some(total)) = (&timer, gpu_seconds.as_mut()) {
                        *total += t.seconds(&self.gpu)?;
                    }
                    scatter(&mut words, &tile, grid.size, [bx, by, bz], size, wps);
                    tiles += 1;
                }
            }
        }
        Ok(Rendered { words, gpu_seconds, wall_seconds: start.elapsed().as_secs_f64(), tiles })
    }

    /// Waits for submission `index` and reads the first `n` bytes of `buf` as words.
    fn read(&self, buf: &wgpu::Buffer, n: u64, index: wgpu::SubmissionIndex) -> Result<Vec<u32>, GpuError> {
        let words = map_words(&self.gpu, buf, n, index)?;
        if let Some(e) = self.gpu.take_error() {
            return Err(GpuError::Wgpu(e));
        }
        Ok(words)
    }
}

/// Maps `buf`, waits for `index`, and copies out `n` bytes as little-endian words.
fn map_words(
    gpu: &Gpu,
    buf: &wgpu::Buffer,
    n: u64,
    index: wgpu::SubmissionIndex,
) -> Result<Vec<u32>, GpuError> {
    let bytes = map_bytes(gpu, buf, n, index)?;
    Ok(bytes.chunks_exact(4).map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect())
}

/// Maps `buf`, waits for `index`, and copies out its first `n` bytes.
pub(crate) fn map_bytes(
    gpu: &Gpu,
    buf: &wgpu::Buffer,
    n: u64,
    index: wgpu::SubmissionIndex,
) -> Result<Vec<u8>, GpuError> {
    let (tx, rx) = mpsc::channel();
    buf.slice(..n).map_async(wgpu::MapMode::Read, move |r| {
        let _ = tx.send(r);
    });
    gpu.device
        .poll(wgpu::PollType::Wait { submission_index: Some(index), timeout: Some(Duration::from_secs(120)) })
        .map_err(|e| GpuError::Wgpu(format!("waiting for the GPU: {e}")))?;
    rx.recv_timeout(Duration::from_secs(10))
        .map_err(|_| GpuError::Wgpu("the buffer was never mapped".into()))?
        .map_err(|e| GpuError::Wgpu(format!("mapping the output: {e}")))?;
    let bytes = buf.slice(..n).get_mapped_range().map_err(|e| GpuError::Wgpu(e.to_string()))?.to_vec();
    buf.unmap();
    Ok(bytes)
}

/// Copies a tile's samples into their places in the whole grid's output.
fn scatter(words: &mut [u32], tile: &[u32], grid: [u32; 3], base: [u32; 3], size: [u32; 3], wps: usize) {
    let row = size[0] as usize * wps;
    for z in 0..size[2] as usize {
        for y in 0..size[1] as usize {
            let src = (z * size[1] as usize + y) * row;
            let (gy, gz) = (base[1] as usize + y, base[2] as usize + z);
            let dst = ((gz * grid[1] as usize + gy) * grid[0] as usize + base[0] as usize) * wps;
            words[dst..dst + row].copy_from_slice(&tile[src..src + row]);
        }
    }
}

/// Timestamps around one compute pass.
struct Timer {
    set: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    read: wgpu::Buffer,
}

impl Timer {
    fn new(device: &wgpu::Device) -> Timer {
        let size = 2 * wgpu::QUERY_SIZE as u64;
        Timer {
            set: device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("timestamps"),
                ty: wgpu::QueryType::Timestamp,
                count: 2,
            }),
            resolve: buffer(
                device,
                "timestamps",
                size,
                wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            ),
            read: buffer(
                device,
                "timestamps read",
                size,
                wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            ),
        }
    }
    fn writes(&self) -> wgpu::ComputePassTimestampWrites<'_> {
        wgpu::ComputePassTimestampWrites {
            query_set: &self.set,
            beginning_of_pass_write_index: Some(0),
            end_of_pass_write_index: Some(1),
        }
    }
    fn resolve(&self, enc: &mut wgpu::CommandEncoder) {
        enc.resolve_query_set(&self.set, 0..2, &self.resolve, 0);
        let size: u64 = 2 * wgpu::QUERY_SIZE as u64;
        enc.copy_buffer_to_buffer(&self.resolve, 0, &self.read, 0, size);
    }
    /// The last pass's duration (its results were copied by the submission just waited for).
    fn seconds(&self, gpu: &Gpu) -> Result<f64, GpuError> {
        let idx = gpu.queue.submit([]);
        let w = map_words(gpu, &self.read, 16, idx)?;
        let t0 = u64::from(w[0]) | (u64::from(w[1]) << 32);
        let t1 = u64::from(w[2]) | (u64::from(w[3]) << 32);
        Ok(t1.wrapping_sub(t0) as f64 * f64::from(gpu.queue.get_timestamp_period()) * 1e-9)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scatter_places_tiles() {
        let grid = [4, 3, 1];
        let mut words = vec![0u32; 12];
        scatter(&mut words, &[1, 2, 3, 4], grid, [2, 1, 0], [2, 2, 1], 1);
        assert_eq!(words, vec![0, 0, 0, 0, 0, 0, 1, 2, 0, 0, 3, 4]);
    }
}
