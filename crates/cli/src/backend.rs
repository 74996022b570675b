//! Where a render runs: the CPU (native SIMD lanes on all cores) or the GPU (the recorded
//! program through wgpu), chosen once per command.

use anyhow::Result;
use worley_gpu::Gpu;
use worley_materials::{Image, Material, view_grid};
use worley_shade::{Isa, UniformValues};

use crate::args::Backend;

/// A chosen backend.
pub enum Renderer {
    /// SIMD lanes on all cores.
    Cpu,
    /// A GPU adapter.
    Gpu(Box<Gpu>),
}

impl Renderer {
    /// The backend for `choice`: `auto` takes a GPU when one is found.
    pub fn new(choice: Backend) -> Result<Renderer> {
        Ok(match choice {
            Backend::Cpu => Renderer::Cpu,
            Backend::Gpu => Renderer::Gpu(Box::new(Gpu::new()?)),
            Backend::Auto => Gpu::new().map_or(Renderer::Cpu, |g| Renderer::Gpu(Box::new(g))),
        })
    }

    /// What runs, in words.
    pub fn describe(&self) -> String {
        match self {
            Renderer::Cpu => {
                format!("CPU, {} lanes on {} threads", Isa::active().name(), rayon::current_num_threads())
            }
            Renderer::Gpu(g) => format!("GPU, {} ({})", g.adapter().name, g.adapter().backend),
        }
    }

    /// `material` with `values` as a `width` x `height` view.
    pub fn render(
        &self,
        material: &dyn Material,
        values: &UniformValues,
        width: u32,
        height: u32,
    ) -> Result<Image> {
        match self {
            Renderer::Cpu => Ok(material.render(values, width, height)?),
            Renderer::Gpu(g) => {
                worley_materials::check_size(width, height)?;
                let kernel = g.kernel(material.program(), "p", 2)?;
                let out = kernel.render(&view_grid(width, height), values)?;
                Ok(Image::from_words(width, height, material.channels(), &out.words))
            }
        }
    }
}
