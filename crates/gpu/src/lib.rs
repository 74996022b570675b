//! # worley-gpu: run recorded programs on the GPU
//!
//! [`Gpu`] finds an adapter headless (honouring `WGPU_BACKEND` and `WGPU_ADAPTER_NAME`) and
//! holds the device; it is separate from any work, so the CLI, the viewer and the tests share
//! one path. [`Gpu::kernel`] turns a [`Program`](worley_shade::Program) into a compute
//! pipeline — compiled once per distinct shader and cached — and [`Kernel::render`] evaluates
//! it over a [`Grid`](worley_shade::Grid) with the current uniform values (written to a buffer
//! each call: changing a uniform never rebuilds a pipeline), tiling grids larger than the
//! device's buffer limits, and reads the result back. Timings come from GPU timestamps where
//! the adapter has them, from the wall clock otherwise.
//!
//! On a headless Linux machine, where `XDG_RUNTIME_DIR` is often not set, Mesa's Vulkan
//! drivers print an error on every start; the workspace's binaries that open a GPU call
//! [`set_runtime_dir_if_missing`] first thing, which points it at a private folder.
//!
//! The output is the layout `worley_shade::Evaluator::run_grid` gives on the CPU: 32-bit words,
//! all output components of a sample, sample after sample.
//!
//! For a window, [`Canvas`] keeps the picture on the GPU: the kernel's first three outputs
//! (linear RGB) go into an `Rgba16Float` texture, linear or sRGB-encoded, that a renderer on the
//! same device samples
//! ([`Gpu::handles`] gives a renderer that device), with only the uniform values uploaded per
//! frame.
//!
//! ## Parity with the CPU
//!
//! The tests render the cellular case table (F1..F4 with deltas, gradients, cell coordinates,
//! ids and cellnoise; 1D-4D; every metric; the 3^d and exact searches; periodic lattices) on the
//! GPU and with `eval` on the CPU lanes. On lavapipe (Mesa 22.3.6, LLVM 15) every id and cell
//! coordinate matched (587,998 integer words; samples within 1e-4 of a tie between two
//! distances are left out, as either order is right), the largest distance difference was
//! 2.4e-7 and the largest difference of any other float output 6.0e-7 (the tests allow 1e-5
//! and 1e-3). `cargo test -p worley-gpu -- --nocapture` prints the figures.
//!
//! ## Speed
//!
//! `cargo run --release -p worley-gpu --example bench` prints samples per second of every
//! backend for 2D F1 and F1..F4 (exact search, jitter 1). On the 2-core development machine
//! (AMD EPYC, AVX2), whose "GPU" is lavapipe (Mesa's Vulkan on the CPU), timed by GPU
//! timestamps, medians of three runs (session 33; runs differed by up to 45%, and the
//! README says more):
//!
//! | case | size | CPU scalar, 1 thread | CPU lanes, 2 threads | `eval`, 2 threads | GPU (lavapipe) |
//! |---|---|---|---|---|---|
//! | 2D F1 | 512^2 | 2.6 M/s | 117.6 M/s | 18.5 M/s | 66.2 M/s |
//! | 2D F1 | 2048^2 | 2.7 M/s | 245.7 M/s | 20.8 M/s | 67.5 M/s |
//! | 2D F1..F4 | 512^2 | 1.6 M/s | 21.4 M/s | 5.8 M/s | 40.5 M/s |
//! | 2D F1..F4 | 2048^2 | 1.6 M/s | 39.6 M/s | 5.2 M/s | 36.5 M/s |
//!
//! `scripts/gpu-bench.sh` runs the same binary on a machine with a real GPU; no such machine
//! has run it yet, so there are no real-GPU figures here.

mod canvas;
mod device;
mod kernel;
mod runtime_dir;

pub use canvas::{CANVAS_FORMAT, Canvas, Encoding};
pub use device::{AdapterSummary, Gpu, GpuError, test_gpu};
pub use kernel::{Kernel, Rendered};
pub use runtime_dir::set_runtime_dir_if_missing;
/// The wgpu this crate is built on, for code that shares its device.
pub use wgpu;

/// Waits for a wgpu future (for code sharing the device, such as a window's renderer). On
/// native backends every wgpu future is ready at once; the loop only yields in case one is not.
pub fn block_on<F: std::future::Future>(fut: F) -> F::Output {
    let mut fut = std::pin::pin!(fut);
    let mut cx = std::task::Context::from_waker(std::task::Waker::noop());
    loop {
        if let std::task::Poll::Ready(v) = fut.as_mut().poll(&mut cx) {
            return v;
        }
        std::thread::yield_now();
    }
}
