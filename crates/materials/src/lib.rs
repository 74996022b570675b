//! # worley-materials: the paper's cellular materials, written once
//!
//! Each material is shading code generic over [`worley_shade::Real`] (a [`Shader`]): the same
//! source renders natively on all cores with SIMD lanes ([`Material::render`]) and, recorded,
//! is the program the GPU runs ([`Material::program`]). Parameters are declared once, where the
//! code uses them (see [`params`]); the program's uniforms are the list every tool shows.
//!
//! ```no_run
//! let stone = worley_materials::get("stone")?;
//! let mut values = stone.defaults();
//! worley_materials::set(stone, &mut values, "scale", "6")?;
//! stone.render(&values, 512, 512)?.save_png("stone.png").expect("writable");
//! # Ok::<(), worley_materials::MaterialError>(())
//! ```
//!
//! The materials, after the paper's figure: (a) [`CellRamp`] and (b) [`Borders`], colour
//! mappings of F1 and F2 - F1; (c) [`Stone`] and (d) [`Hammered`], bump-mapped from the
//! analytic gradients ([`dual`]); (e) [`Tiles`], cellnoise colours; (f) [`StainedGlass`],
//! made by shader algebra from a separate [`glass`] shader; and [`Fractal`] (four octaves)
//! and [`Weighted`] (F1..F4). Every one takes `time` (feature points circle, and an animation
//! over one unit loops) and the view's parameters: flat or on a lit sphere
//! ([`view`]), pan, zoom and light.

pub mod cells;
pub mod color;
pub mod dual;
mod error;
mod image;
pub mod library;
mod material;
pub mod params;
mod preset;
mod render;
mod values;
pub mod view;

use std::sync::OnceLock;

pub use error::{MaterialError, closest};
pub use image::Image;
pub use library::{
    Borders, CellRamp, Fractal, Hammered, StainedGlass, Stone, Tiles, Weighted, glass, glass_program,
};
pub use material::{Material, Shaded, Shader, pixel, record};
pub use preset::{Preset, PresetError};
pub use render::{MAX_SIDE, check_size, evaluate};
pub use values::{describe, set, set_words};
pub use view::view_grid;

use material::Entry;

/// Every material, in the order of the paper's figure, then the extras.
pub fn all() -> &'static [Box<dyn Material>] {
    static ALL: OnceLock<Vec<Box<dyn Material>>> = OnceLock::new();
    ALL.get_or_init(|| {
        vec![
            Box::new(Entry::new(CellRamp::default())),
            Box::new(Entry::new(Borders::default())),
            Box::new(Entry::new(Stone::default())),
            Box::new(Entry::new(Hammered::default())),
            Box::new(Entry::new(Tiles::default())),
            Box::new(Entry::new(StainedGlass::default())),
            Box::new(Entry::new(Fractal::default())),
            Box::new(Entry::new(Weighted::default())),
        ]
    })
}

/// The material called `name`, or an error suggesting the closest name.
pub fn get(name: &str) -> Result<&'static dyn Material, MaterialError> {
    all().iter().find(|m| m.name() == name).map(|m| &**m).ok_or_else(|| MaterialError::Unknown {
        name: name.to_string(),
        suggestion: closest(name, all().iter().map(|m| m.name())),
    })
}
