//! The distributions of F1 and F2, against what is known without the hash: for the Poisson
//! process, theory; for the jittered grid, an independent simulation (the same point process
//! with its jitter drawn by a 64-bit SplitMix generator instead of `pcg3d`, and a brute-force
//! search).
//!
//! For a planar Poisson process of intensity `λ`, the number of points within `r` is Poisson
//! with mean `λπr²`, so `P(F_k ≤ r)` is a gamma distribution in `λπr²`, which gives
//! `E[F_k] = Γ(k + 1/2) / (Γ(k) √(λπ))` and `E[F_k²] = k / (λπ)`: `E[F1] = 1 / (2√λ)`,
//! `E[F2] = 3 / (4√λ)`, `Var F1 = (4 - π) / (4πλ)`, `Var F2 = (32 - 9π) / (16πλ)`.

use crate::process::{Process, Sampler, at_random_points};

/// Means and variances of F1 and F2, with the standard errors of the means.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Moments {
    /// The means of F1 and F2.
    pub mean: [f64; 2],
    /// Var F1, Var F2.
    pub variance: [f64; 2],
    /// Standard errors of the means (zero for theory).
    pub error: [f64; 2],
}

impl Moments {
    fn of(samples: &[[f64; 2]]) -> Moments {
        let n = samples.len() as f64;
        let mut m = Moments { mean: [0.0; 2], variance: [0.0; 2], error: [0.0; 2] };
        for k in 0..2 {
            let mean = samples.iter().map(|s| s[k]).sum::<f64>() / n;
            let var = samples.iter().map(|s| (s[k] - mean).powi(2)).sum::<f64>() / (n - 1.0);
            m.mean[k] = mean;
            m.variance[k] = var;
            m.error[k] = (var / n).sqrt();
        }
        m
    }
}

/// The theory for a planar Poisson process of `density` points per unit area.
#[must_use]
pub fn poisson_theory(density: f64) -> Moments {
    let pi = std::f64::consts::PI;
    let mean = [0.5 / density.sqrt(), 0.75 / density.sqrt()];
    let second = [1.0 / (pi * density), 2.0 / (pi * density)];
    Moments {
        mean,
        variance: [second[0] - mean[0] * mean[0], second[1] - mean[1] * mean[1]],
        error: [0.0; 2],
    }
}

/// F1 and F2 of `process` at `n` random points spread over a wide square (so they see many
/// independent cells).
pub fn measured(process: Process, n: usize, seed: u64) -> anyhow::Result<Moments> {
    let sampler = Sampler::new(process, seed as u32)?;
    Ok(Moments::of(&random_points(n, seed, |x, y| {
        let s = sampler.nearest(x, y);
        [f64::from(s.distance[0]), f64::from(s.distance[1])]
    })))
}

/// F1 and F2 of the jittered grid simulated independently of the hash.
#[must_use]
pub fn grid_simulation(jitter: f64, n: usize, seed: u64) -> Moments {
    Moments::of(&random_points(n, seed ^ 0xabcd, |x, y| {
        let (cx, cy) = (x.floor() as i64, y.floor() as i64);
        let mut best = [f64::INFINITY; 2];
        for dy in -3..=3 {
            for dx in -3..=3 {
                let (px, py) = feature(cx + dx, cy + dy, jitter, seed);
                let d = ((px - x).powi(2) + (py - y).powi(2)).sqrt();
                if d < best[0] {
                    best = [d, best[0]];
                } else if d < best[1] {
                    best[1] = d;
                }
            }
        }
        best
    }))
}

/// The feature point of cell `(x, y)`: its centre plus `jitter` times a uniform offset drawn
/// by SplitMix64 from the cell's coordinates.
fn feature(x: i64, y: i64, jitter: f64, seed: u64) -> (f64, f64) {
    let mut state = (x as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15)
        ^ (y as u64).wrapping_mul(0xc2b2_ae3d_27d4_eb4f)
        ^ seed;
    let mut next = || {
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        (z ^ (z >> 31)) as f64 / 2f64.powi(64)
    };
    let (u, v) = (next(), next());
    (x as f64 + 0.5 + jitter * (u - 0.5), y as f64 + 0.5 + jitter * (v - 0.5))
}

/// `f` at `n` random points of `[0, 4000)^2`, on all cores.
fn random_points(n: usize, seed: u64, f: impl Fn(f64, f64) -> [f64; 2] + Sync) -> Vec<[f64; 2]> {
    at_random_points(n, seed.wrapping_mul(1000), 4000.0, f)
}
