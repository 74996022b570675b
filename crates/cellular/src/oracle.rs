//! A brute-force reference: every cell within radius 3 of the sample, fully sorted. Slow, and
//! simple enough to trust: radius 3 holds the true F1..F4 in 1D-3D (a point outside is at
//! least 3 away, and F4 never exceeds about 2.5). The tests hold the exact search to it, and
//! `examples/exactness.rs` measures the paper's search against it.

use std::num::Wrapping;

use worley_shade::{Tuple, W32};

use crate::basis::{Lattice, Motion, feature_at};
use crate::exact::{Plan, Search};
use crate::metric::Metric;
use crate::noise::{Cellular, Noise};

/// A small deterministic generator (xorshift) for sample positions.
#[derive(Clone, Debug)]
pub struct Rng(pub u64);
impl Rng {
    /// The next 64 random bits.
    pub fn bits(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    /// A float in `[0, 1)`.
    pub fn unit(&mut self) -> f32 {
        (self.bits() >> 40) as f32 / (1u64 << 24) as f32
    }
    /// A cell coordinate in `[-1000, 1000]`.
    pub fn cell(&mut self) -> i32 {
        (self.bits() % 2001) as i32 - 1000
    }
}

/// The `k` nearest distances and ids by brute force over the radius-3 block.
#[must_use]
pub fn brute<const D: usize>(noise: &Noise, cell: [i32; D], local: [f32; D]) -> Vec<(f32, u32)> {
    brute_in(noise, &lattice(noise, None), cell, local)
}

/// The still (or, with `motion`, moving) lattice of `noise`, for scalar code.
#[must_use]
pub fn lattice<const D: usize>(noise: &Noise, motion: Option<Motion<f32>>) -> Lattice<f32, D> {
    let c = noise.config();
    let seed = noise.seed_offsets();
    let period = c.period.clone().unwrap_or_else(|| vec![1; D]);
    Lattice::<f32, D> {
        jitter: c.jitter,
        seed: Tuple::from_fn(|i| Wrapping(seed[i])),
        period: Tuple::from_fn(|i| period[i] as f32),
        motion,
    }
}

/// [`brute`] over an explicit lattice (for example one whose points move).
#[must_use]
pub fn brute_in<const D: usize>(
    noise: &Noise,
    lat: &Lattice<f32, D>,
    cell: [i32; D],
    local: [f32; D],
) -> Vec<(f32, u32)> {
    let c = noise.config();
    let plan = Plan::new(D, 1, c.metric, Search::Paper, c.period.is_some(), c.jitter);
    let cell_t: Tuple<W32, D> = Tuple::from_fn(|i| Wrapping(cell[i] as u32));
    let local_t: Tuple<f32, D> = Tuple(local);
    let mut all: Vec<(f32, f32, u32)> = (0..7usize.pow(D as u32))
        .map(|n| {
            let mut rest = n;
            let o: [i32; D] = std::array::from_fn(|_| {
                let v = (rest % 7) as i32 - 3;
                rest /= 7;
                v
            });
            let (key, f) = feature_at(&plan, lat, cell_t, local_t, o);
            (key, f.distance, f.id.0)
        })
        .collect();
    all.sort_by(|a, b| a.0.total_cmp(&b.0));
    all.iter().take(c.k).map(|&(_, d, id)| (d, id)).collect()
}

/// Mismatches of `noise` against the oracle over `n` random samples: F_i counted as wrong
/// when its distance differs.
#[must_use]
pub fn mismatches<const D: usize>(noise: &Noise, n: usize, seed: u64) -> Vec<usize> {
    let mut rng = Rng(seed);
    let mut wrong = vec![0; noise.config().k];
    for _ in 0..n {
        let cell: [i32; D] = std::array::from_fn(|_| rng.cell());
        let local: [f32; D] = std::array::from_fn(|_| rng.unit());
        let got = noise.sample_split(&cell, &local);
        let want = brute::<D>(noise, cell, local);
        for (i, w) in want.iter().enumerate() {
            if got.distances[i] != w.0 {
                wrong[i] += 1;
            }
        }
    }
    wrong
}

/// The case table every executor is held to: 1D-4D; F1..F4 under each metric (exact search,
/// but the paper's in 4D, where exact programs are very large); F1, F2 with the paper's search;
/// F1..F3 on a periodic lattice.
#[must_use]
pub fn case_table() -> Vec<Cellular> {
    let mut t = Vec::new();
    for dims in 1..=4 {
        let search = if dims == 4 { Search::Paper } else { Search::Exact };
        for metric in [
            Metric::Euclidean,
            Metric::SquaredEuclidean,
            Metric::Manhattan,
            Metric::Chebyshev,
            Metric::Minkowski(2.5),
        ] {
            t.push(Cellular::default().dims(dims).k(4).metric(metric).jitter(0.9).seed(3).search(search));
        }
        t.push(Cellular::default().dims(dims).k(2).search(Search::Paper));
        t.push(Cellular::default().dims(dims).k(3).period(&[3, 4, 5, 6][..dims]).search(search));
    }
    t
}
