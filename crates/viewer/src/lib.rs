//! # worley-viewer: design a cellular material interactively
//!
//! The paper's point was interactivity: drag a parameter and see the texture change at once.
//! The viewer shows any material of [`worley_materials`] with a control for every parameter it
//! declares (made from the declaration: name, range, doc as the tooltip, never written per
//! material), flat or on a lit sphere, panned by dragging and zoomed by scrolling, animated.
//!
//! It draws with [`worley_gpu`]: the window's renderer (eframe's wgpu integration) runs on the
//! device [`worley_gpu::Gpu`] found, each material's program is one compute pipeline, and a
//! frame writes the uniform values, dispatches into a [`worley_gpu::Canvas`] texture and lets
//! egui sample it; moving a slider never builds a pipeline. Without a GPU adapter the window
//! opens with OpenGL and the material is drawn on the CPU, which the window says.
//!
//! It saves images (offscreen, at any size), presets (the TOML that `worley render --preset`
//! reads) and the material's WGSL, and remembers its state between runs ([`ViewerState`]).
//! `--screenshot FILE --frames N` draws N frames, saves the window and exits: the tests use it.

pub mod app;
pub mod controls;
pub mod display;
pub mod options;
pub mod state;

pub use app::{Outcome, Viewer};
pub use display::Display;
pub use options::{Options, Start};
pub use state::ViewerState;

/// The window's options for a session drawing on `gpu` (wgpu on its device) or, without one,
/// on the CPU (an OpenGL window).
#[must_use]
pub fn native_options(size: (u32, u32), gpu: Option<&worley_gpu::Gpu>) -> eframe::NativeOptions {
    let viewport = eframe::egui::ViewportBuilder::default()
        .with_title("worley viewer")
        .with_app_id("worley-viewer")
        .with_inner_size([size.0 as f32, size.1 as f32]);
    match gpu {
        Some(gpu) => eframe::NativeOptions {
            viewport,
            renderer: eframe::Renderer::Wgpu,
            wgpu_options: eframe::egui_wgpu::WgpuConfiguration {
                wgpu_setup: wgpu_setup(gpu),
                ..Default::default()
            },
            ..Default::default()
        },
        None => eframe::NativeOptions { viewport, renderer: eframe::Renderer::Glow, ..Default::default() },
    }
}

/// The egui wgpu setup that shares `gpu`'s device, so the window samples what the compute
/// pipelines draw.
#[must_use]
pub fn wgpu_setup(gpu: &worley_gpu::Gpu) -> eframe::egui_wgpu::WgpuSetup {
    let (instance, adapter, device, queue) = gpu.handles();
    eframe::egui_wgpu::WgpuSetup::Existing(eframe::egui_wgpu::WgpuSetupExisting {
        instance,
        adapter,
        device,
        queue,
    })
}
