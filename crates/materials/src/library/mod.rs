//! The materials: the paper's six examples and more, each in its own module.

mod fractal;
mod glass;
mod metal;
mod ramps;
mod stone;
mod tiles;

pub use fractal::Fractal;
pub use glass::{StainedGlass, glass, glass_program};
pub use metal::Hammered;
pub use ramps::{Borders, CellRamp, Weighted};
pub use stone::Stone;
pub use tiles::Tiles;
