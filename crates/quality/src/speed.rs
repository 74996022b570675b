//! How fast each hash runs: scalar code on one thread, SIMD lanes on all cores, and recorded as
//! a GPU program, in hashes per second.

use std::time::Instant;

use rayon::prelude::*;
use worley_gpu::Gpu;
use worley_shade::lanes::{F32x16, LaneKernel, U32x16, dispatch};
use worley_shade::{Grid, Real, RecF32, RecU32, Recorder, Tuple, Uint, UniformValues};

use crate::hashes::CellHash;

/// Hashes per second of one hash on each backend.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Speed {
    /// Scalar code, one thread.
    pub scalar: f64,
    /// SIMD lanes, all cores.
    pub lanes: f64,
    /// The GPU (GPU time where the adapter has timestamps), if there is one.
    pub gpu: Option<f64>,
}

/// Hashes of `n` cells in a row, folded so the work cannot be skipped.
#[inline(always)]
fn sweep(start: u32, n: u32, hash: impl Fn(U32x16) -> U32x16) -> u32 {
    let ramp = U32x16(std::array::from_fn(|i| i as u32));
    let mut acc = U32x16::splat(0);
    let mut i = 0;
    while i < n {
        acc = acc ^ hash(ramp + U32x16::splat(start.wrapping_add(i)));
        i += 16;
    }
    acc.0.iter().fold(0, |a, b| a ^ b)
}

/// A run of cells `(start.., 7)` under seed 3, in lanes.
struct Run {
    hash: CellHash,
    start: u32,
    n: u32,
}

impl LaneKernel for Run {
    type Output = u32;
    #[inline(always)]
    fn run(self) -> u32 {
        let (y, seed) = (U32x16::splat(7), U32x16::splat(3));
        let (start, n) = (self.start, self.n);
        // One loop per hash, so the choice is made once, outside it.
        macro_rules! sweep_each {
            ($($h:ident),*) => {
                match self.hash {
                    $(CellHash::$h => sweep(
                        start,
                        n,
                        #[inline(always)]
                        |x| CellHash::$h.hash::<F32x16>(x, y, seed),
                    ),)*
                }
            };
        }
        sweep_each!(Pcg3d, XxHash32, Murmur3, Perm289)
    }
}

/// The hash of the cell at each grid position (its coordinates truncated), as a program.
pub fn program(hash: CellHash) -> Result<worley_shade::Program, worley_shade::ShadeError> {
    worley_shade::Program::record(hash.name(), |r: &mut Recorder| {
        let p: Tuple<RecF32, 2> = r.input("p");
        let h: RecU32 = hash.hash::<RecF32>(p.0[0].to_u32(), p.0[1].to_u32(), RecU32::splat(3));
        r.output("hash", h);
    })
}

/// Best of three timings of `f`, in seconds.
fn best(mut f: impl FnMut()) -> f64 {
    (0..3)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

/// Measures `hash` over `n` cells (a multiple of 2^20) on each backend; the GPU over a square
/// of `side`^2 cells.
pub fn measure(hash: CellHash, n: u32, gpu: Option<&Gpu>, side: u32) -> anyhow::Result<Speed> {
    let scalar_n = n / 8;
    let scalar = f64::from(scalar_n)
        / best(|| {
            let acc = (0..scalar_n).fold(0u32, |a, i| a ^ hash.of(i, 7, 3));
            std::hint::black_box(acc);
        });
    let chunk = 1 << 20;
    let lanes = f64::from(n)
        / best(|| {
            let acc = (0..n / chunk)
                .into_par_iter()
                .map(|c| dispatch(Run { hash, start: c * chunk, n: chunk }))
                .reduce(|| 0, |a, b| a ^ b);
            std::hint::black_box(acc);
        });
    let gpu = match gpu {
        Some(g) => {
            let program = program(hash)?;
            let kernel = g.kernel(&program, "p", 2)?;
            let grid = Grid::image(side, side, [0.0, 0.0], 1.0);
            let values = UniformValues::defaults(&program);
            kernel.render(&grid, &values)?; // compile and warm up
            let runs: Vec<f64> = (0..3)
                .map(|_| kernel.render(&grid, &values).map(|r| r.samples_per_second(grid.len())))
                .collect::<Result<_, _>>()?;
            Some(runs.into_iter().fold(0.0, f64::max))
        }
        None => None,
    };
    Ok(Speed { scalar, lanes, gpu })
}
