//! The point processes compared: the jittered grid of `worley-cellular` (one point per cell) at
//! a given jitter, and Worley's Poisson process, both sampled for F1, F2 and their gradients.

use rayon::prelude::*;
use worley_cellular::oracle::Rng;
use worley_cellular::{Cellular, Noise, Poisson};

/// A point process, as the study names it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Process {
    /// One point per cell, jittered by this much (0 to 1).
    Grid(f32),
    /// A Poisson number of points per cell, this many on average.
    Poisson(f32),
}

impl Process {
    /// Its name in tables and plots.
    #[must_use]
    pub fn name(self) -> String {
        match self {
            Process::Grid(j) => format!("grid, jitter {j}"),
            Process::Poisson(d) => format!("Poisson, {d} per cell"),
        }
    }
}

/// A process made ready to sample, pattern `seed`.
pub enum Sampler {
    /// The jittered grid (exact search).
    Grid(Noise),
    /// The Poisson process.
    Poisson(Poisson<2>),
}

/// F1 and F2 at a point, and their gradients (unit vectors from each feature point to it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Nearest {
    /// F1, F2.
    pub distance: [f32; 2],
    /// Gradients of F1 and F2.
    pub gradient: [[f32; 2]; 2],
}

impl Sampler {
    /// `process` with pattern `seed`.
    pub fn new(process: Process, seed: u32) -> anyhow::Result<Sampler> {
        Ok(match process {
            Process::Grid(j) => Sampler::Grid(Cellular::default().k(2).jitter(j).seed(seed).build()?),
            Process::Poisson(d) => Sampler::Poisson(Poisson::new(d, seed)?),
        })
    }

    /// F1, F2 and gradients at `(x, y)`.
    #[must_use]
    pub fn nearest(&self, x: f64, y: f64) -> Nearest {
        match self {
            Sampler::Grid(noise) => {
                let s = noise.sample(&[x, y]).expect("a finite point in range");
                Nearest {
                    distance: [s.distances[0], s.distances[1]],
                    gradient: [
                        [s.gradients[0][0], s.gradients[0][1]],
                        [s.gradients[1][0], s.gradients[1][1]],
                    ],
                }
            }
            Sampler::Poisson(process) => {
                let p = [x as f32, y as f32];
                let f = process.nearest(p, 2);
                let unit = |i: usize| {
                    let d = f[i].distance.max(1e-12);
                    [(p[0] - f[i].point[0]) / d, (p[1] - f[i].point[1]) / d]
                };
                Nearest { distance: [f[0].distance, f[1].distance], gradient: [unit(0), unit(1)] }
            }
        }
    }
}

/// `f` at `n` random points of `[0, side)^2`, on all cores: 64 chunks of points, chunk `c` drawn
/// by `Rng(base + c)`, results in order.
pub fn at_random_points<T: Send>(n: usize, base: u64, side: f64, f: impl Fn(f64, f64) -> T + Sync) -> Vec<T> {
    let chunks = 64;
    (0..chunks)
        .into_par_iter()
        .flat_map_iter(|c| {
            let mut rng = Rng(base.wrapping_add(c as u64));
            let f = &f;
            (0..n / chunks).map(move |_| {
                let x = f64::from(rng.unit()) * side;
                let y = f64::from(rng.unit()) * side;
                f(x, y)
            })
        })
        .collect()
}
