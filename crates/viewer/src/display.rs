//! Where the material is drawn: on the GPU into a texture the window samples directly, or, when
//! there is no GPU adapter, on the CPU into an egui texture.
//!
//! On the GPU each material's program becomes one compute pipeline, built the first time the
//! material is shown; after that a frame only uploads the uniform values, dispatches, and lets
//! egui sample the [`Canvas`] texture (registered once per canvas size). Nothing goes through
//! the CPU. A picture is only redrawn when the material, a value or the size changed.

use std::collections::HashMap;

use eframe::{egui, egui_wgpu};
use worley_cli::backend::Renderer;
use worley_gpu::{Canvas, Encoding, Gpu, Kernel, wgpu};
use worley_materials::{Image, Material, view_grid};
use worley_shade::UniformValues;

/// The backend that draws, with what it drew last.
pub struct Display {
    backend: Backend,
    drawn: Option<(&'static str, UniformValues, [u32; 2])>,
}

enum Backend {
    Gpu(Box<OnGpu>),
    Cpu { why: String, texture: Option<egui::TextureHandle> },
}

impl Display {
    /// Draws on `gpu`, whose device the window's renderer also uses.
    #[must_use]
    pub fn gpu(gpu: Gpu, render: &egui_wgpu::RenderState) -> Display {
        let kernels = Kernels { gpu, built: HashMap::new() };
        let backend = Backend::Gpu(Box::new(OnGpu { kernels, render: render.clone(), canvas: None }));
        Display { backend, drawn: None }
    }

    /// Draws on the CPU; `why` says why there is no GPU (shown on screen).
    #[must_use]
    pub fn cpu(why: impl Into<String>) -> Display {
        Display { backend: Backend::Cpu { why: why.into(), texture: None }, drawn: None }
    }

    /// The CLI's renderer for the same backend (for offscreen renders and its description).
    fn renderer(&self) -> Renderer {
        match &self.backend {
            Backend::Gpu(g) => Renderer::Gpu(Box::new(g.kernels.gpu.clone())),
            Backend::Cpu { .. } => Renderer::Cpu,
        }
    }

    /// What draws, in words (shown on screen).
    #[must_use]
    pub fn describe(&self) -> String {
        match &self.backend {
            Backend::Gpu(_) => self.renderer().describe(),
            Backend::Cpu { why, .. } => format!("{} ({why})", self.renderer().describe()),
        }
    }

    /// Whether the GPU draws.
    #[must_use]
    pub fn on_gpu(&self) -> bool {
        matches!(self.backend, Backend::Gpu(_))
    }

    /// Compute pipelines built so far, on the GPU.
    #[must_use]
    pub fn pipelines_created(&self) -> Option<usize> {
        match &self.backend {
            Backend::Gpu(g) => Some(g.kernels.gpu.pipelines_created()),
            Backend::Cpu { .. } => None,
        }
    }

    /// Makes the picture of `material` with `values` at `size` pixels current, drawing only if
    /// something changed, and returns the texture that shows it.
    pub fn update(
        &mut self,
        ctx: &egui::Context,
        material: &'static dyn Material,
        values: &UniformValues,
        size: [u32; 2],
    ) -> anyhow::Result<egui::TextureId> {
        let mut stale = self
            .drawn
            .as_ref()
            .is_none_or(|(name, v, s)| *name != material.name() || v != values || *s != size);
        let id = match &mut self.backend {
            Backend::Gpu(g) => {
                let OnGpu { kernels, render, canvas } = &mut **g;
                if canvas.as_ref().is_none_or(|(c, _)| c.size() != size) {
                    // egui blends in gamma space and takes texture values as sRGB-encoded colour.
                    let fresh = Canvas::new(&kernels.gpu, size[0], size[1], Encoding::Srgb)?;
                    let device = kernels.gpu.device();
                    let mut r = render.renderer.write();
                    let nearest = wgpu::FilterMode::Nearest;
                    let id = match canvas.take() {
                        Some((_, id)) => {
                            r.update_egui_texture_from_wgpu_texture(device, fresh.view(), nearest, id);
                            id
                        }
                        None => r.register_native_texture(device, fresh.view(), nearest),
                    };
                    *canvas = Some((fresh, id));
                    stale = true;
                }
                let (canvas, id) = canvas.as_mut().expect("made above");
                if stale {
                    canvas.draw(kernels.get(material)?, &view_grid(size[0], size[1]), values)?;
                }
                *id
            }
            Backend::Cpu { texture, .. } => {
                // No texture yet means nothing was drawn, so `stale` holds.
                if stale {
                    let image = color_image(&material.render(values, size[0], size[1])?);
                    match texture {
                        Some(t) => t.set(image, egui::TextureOptions::NEAREST),
                        None => {
                            *texture =
                                Some(ctx.load_texture("material", image, egui::TextureOptions::NEAREST));
                        }
                    }
                }
                texture.as_ref().expect("made above").id()
            }
        };
        self.drawn = Some((material.name(), values.clone(), size));
        Ok(id)
    }

    /// The picture last drawn on the GPU, read back as sRGB-encoded RGBA floats; for tests.
    pub fn read(&self) -> anyhow::Result<Vec<f32>> {
        match &self.backend {
            Backend::Gpu(g) => match &g.canvas {
                Some((c, _)) => Ok(c.read()?),
                None => anyhow::bail!("nothing drawn on the GPU yet"),
            },
            Backend::Cpu { .. } => anyhow::bail!("the CPU draws"),
        }
    }

    /// `material` rendered offscreen at `width` x `height`, on the same backend.
    pub fn render(
        &self,
        material: &'static dyn Material,
        values: &UniformValues,
        width: u32,
        height: u32,
    ) -> anyhow::Result<Image> {
        self.renderer().render(material, values, width, height)
    }
}

/// An image's colour as an egui texture image (sRGB bytes).
fn color_image(image: &Image) -> egui::ColorImage {
    egui::ColorImage::from_rgb([image.width as usize, image.height as usize], &image.rgb8())
}

/// The GPU's part: the kernels, the window's renderer, the canvas and its texture id there.
struct OnGpu {
    kernels: Kernels,
    render: egui_wgpu::RenderState,
    canvas: Option<(Canvas, egui::TextureId)>,
}

/// Each material's compute kernel, built the first time it is drawn.
struct Kernels {
    gpu: Gpu,
    built: HashMap<&'static str, Kernel>,
}

impl Kernels {
    fn get(&mut self, material: &'static dyn Material) -> anyhow::Result<&Kernel> {
        Ok(match self.built.entry(material.name()) {
            std::collections::hash_map::Entry::Occupied(k) => k.into_mut(),
            std::collections::hash_map::Entry::Vacant(slot) => {
                slot.insert(self.gpu.kernel(material.program(), "p", 2)?)
            }
        })
    }
}
