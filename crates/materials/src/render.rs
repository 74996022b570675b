//! Rendering a material natively (SIMD lanes on all cores) or through the interpreter.

use rayon::prelude::*;
use worley_shade::{Dispatcher, Evaluator, F32x16, Grid, Home, LaneKernel, Real, Tuple, UniformValues};

use crate::error::MaterialError;
use crate::image::Image;
use crate::library::{Borders, CellRamp, Fractal, Hammered, StainedGlass, Stone, Tiles, Weighted};
use crate::material::{Material, Shader, pixel};
use crate::params::Layout;
use crate::view::view_grid;

/// Largest width or height of an image.
pub const MAX_SIDE: u32 = 16384;

/// Checks that a `width` x `height` image can be made.
pub fn check_size(width: u32, height: u32) -> Result<(), MaterialError> {
    if (1..=MAX_SIDE).contains(&width) && (1..=MAX_SIDE).contains(&height) {
        Ok(())
    } else {
        Err(MaterialError::Size { width, height })
    }
}

// Each material's kernels in a codegen unit of their own: through one dispatcher, LLVM
// optimised all of them in one unit, on one thread.
worley_shade::homes! {
    cell_ramp => CellRamp,
    borders => Borders,
    stone => Stone,
    hammered => Hammered,
    tiles => Tiles,
    stained_glass => StainedGlass,
    fractal => Fractal,
    weighted => Weighted,
}

/// The native renderer: rows on all cores, 16 pixels at a time on the widest instruction set.
/// Pixel `(x, y)` is the scalar [`pixel`] at the view grid's point, bit for bit.
pub(crate) fn native<S: Shader + Home>(
    shader: &S,
    layout: &Layout,
    values: &UniformValues,
    width: u32,
    height: u32,
    channels: Vec<String>,
) -> Result<Image, MaterialError> {
    check_size(width, height)?;
    let grid = view_grid(width, height);
    let n = channels.len();
    let mut data = vec![0f32; width as usize * height as usize * n];
    // Each row a task of its own: rayon's adaptive splitting runs up to a quarter of the rows
    // as one task, which an idle core cannot share.
    data.par_chunks_mut(width as usize * n).enumerate().with_max_len(1).for_each(|(y, row)| {
        S::Unit::dispatch(Row { shader, layout, values, grid: &grid, y: y as u32, row, n });
    });
    Ok(Image { width, height, channels, data })
}

/// One row of pixels, rendered under [`Dispatcher::dispatch`].
struct Row<'a, S> {
    shader: &'a S,
    layout: &'a Layout,
    values: &'a UniformValues,
    grid: &'a Grid,
    y: u32,
    row: &'a mut [f32],
    n: usize,
}

impl<S: Shader> LaneKernel for Row<'_, S> {
    type Output = ();
    #[inline(always)]
    fn run(self) {
        let Row { shader, layout, values, grid, y, row, n } = self;
        let width = grid.size[0] as usize;
        let (fy, fz) = (y as f32, 0.0f32);
        let mut x0 = 0;
        while x0 < width {
            let fx = F32x16::ramp(x0 as f32);
            let pos = Tuple([axis(grid, 0, fx, fy, fz), axis(grid, 1, fx, fy, fz)]);
            let out = pixel(shader, &mut layout.reader(values), pos);
            let lanes = (width - x0).min(16);
            for lane in 0..lanes {
                let px = &mut row[(x0 + lane) * n..(x0 + lane + 1) * n];
                for (c, v) in px.iter_mut().enumerate() {
                    *v = if c < 3 { out.color.0[c].0[lane] } else { out.channels[c - 3].0[lane] };
                }
            }
            x0 += 16;
        }
    }
}

/// Component `c` of the grid points at `x = fx` (16 of them), in [`Grid::point`]'s order of
/// operations: `((origin + x * sx) + y * sy) + z * sz`.
#[inline(always)]
fn axis(grid: &Grid, c: usize, fx: F32x16, fy: f32, fz: f32) -> F32x16 {
    (F32x16::splat(grid.origin[c]) + fx * grid.step[0][c]) + fy * grid.step[1][c] + fz * grid.step[2][c]
}

/// Renders `material` through the [`Evaluator`] (the recorded program on the CPU): the
/// reference the native and GPU renders are compared with.
pub fn evaluate(
    material: &dyn Material,
    values: &UniformValues,
    width: u32,
    height: u32,
) -> Result<Image, MaterialError> {
    check_size(width, height)?;
    let words = Evaluator::new(material.program()).run_grid("p", &view_grid(width, height), values)?;
    Ok(Image::from_words(width, height, material.channels(), &words))
}
