//! Worley's original point process: a Poisson-distributed number of feature points in each
//! cell, each uniform in its cell, so the points form a Poisson process of intensity `density`
//! (points per unit area, or volume) with no trace of the lattice. The jittered grid of the rest
//! of this crate (one point per cell) is faster and runs on every backend; this is the
//! reference it is measured against (isotropy, distributions), on the CPU in scalar code.
//!
//! ## The search is exact
//!
//! Cells are visited in rings of growing Chebyshev radius `r` around the sample's cell. Every
//! point of a cell in ring `r + 1` or beyond is at least `r + m` away, where `m` is the
//! sample's distance to the nearest face of its own cell (`min(l_i, 1 - l_i)` over the axes of
//! its local offset `l`). So once `k` points are found and the `k`-th nearest is no farther than
//! `r + m`, no unvisited cell can hold a nearer one, and F1..Fk are final. The ring count is
//! capped (a density so low that the cap is reached is refused when the process is made).
//!
//! ## Points
//!
//! A cell's count comes from a 32-bit draw of `pcg4d` over its coordinates and the seed, through
//! the inverse of the Poisson distribution function (Worley used a table of it); the points'
//! coordinates are the following draws of the same hash. Like the jittered grid, integer cells
//! are hashed, never float bits.

use std::num::Wrapping;

use crate::hash::{STEP, pcg4d};

/// Rings searched at most: enough for any density the constructor accepts (a line needs more
/// rings than a plane for the same number of points).
const fn max_rings(d: usize) -> i32 {
    if d == 1 { 256 } else { 12 }
}
/// Largest count a cell can draw (the distribution's tail beyond it is cut).
const MAX_POINTS: usize = 64;

/// A Poisson process of feature points over the integer lattice of `D` dimensions.
#[derive(Clone, Debug, PartialEq)]
pub struct Poisson<const D: usize> {
    density: f32,
    seed: u32,
    /// Cumulative Poisson probabilities of 0, 1, 2, ... points, as 32-bit thresholds.
    thresholds: Vec<u64>,
}

/// A feature point found by [`Poisson::nearest`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PoissonFeature<const D: usize> {
    /// Euclidean distance from the sample.
    pub distance: f32,
    /// The point.
    pub point: [f32; D],
    /// Its cell's 32-bit id.
    pub cell_id: u32,
}

/// A density the Poisson process cannot take.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("the density of a Poisson process must be from {min} to {max} points per cell, not {value}")]
pub struct DensityError {
    /// What was asked for.
    pub value: f32,
    /// The least accepted.
    pub min: f32,
    /// The most accepted.
    pub max: f32,
}

impl<const D: usize> Poisson<D> {
    /// Least density accepted: the ring cap still proves F4 for all but a vanishing share.
    pub const MIN_DENSITY: f32 = 0.25;
    /// Most density accepted.
    pub const MAX_DENSITY: f32 = 16.0;

    /// A process with `density` points per cell on average, pattern `seed`.
    pub fn new(density: f32, seed: u32) -> Result<Self, DensityError> {
        const { assert!(D >= 1 && D <= 4, "1 to 4 dimensions") };
        if !(Self::MIN_DENSITY..=Self::MAX_DENSITY).contains(&density) {
            return Err(DensityError { value: density, min: Self::MIN_DENSITY, max: Self::MAX_DENSITY });
        }
        let lambda = f64::from(density);
        let mut p = (-lambda).exp();
        let mut cumulative = 0.0;
        let mut thresholds = Vec::with_capacity(MAX_POINTS);
        for n in 0..MAX_POINTS {
            cumulative += p;
            thresholds.push((cumulative.min(1.0) * 4_294_967_296.0) as u64);
            p *= lambda / (n + 1) as f64;
        }
        Ok(Poisson { density, seed, thresholds })
    }

    /// Points per cell on average.
    #[must_use]
    pub fn density(&self) -> f32 {
        self.density
    }

    /// The first hash words of `cell`: its id and the draw of its count.
    fn cell_words(&self, cell: [i32; D]) -> [u32; 4] {
        let mut w = [0x9e37_79b9u32, 0x85eb_ca6b, 0xc2b2_ae35, 0x27d4_eb2f];
        for (a, c) in cell.iter().enumerate() {
            w[a] = *c as u32;
        }
        w[3] ^= self.seed.wrapping_mul(0x2c1b_3c6d);
        pcg4d(w.map(Wrapping)).map(|v| v.0)
    }

    /// Calls `visit` with every feature point of `cell` and the cell's id.
    pub fn points_in(&self, cell: [i32; D], mut visit: impl FnMut([f32; D], u32)) {
        let first = self.cell_words(cell);
        let draw = u64::from(first[0]);
        let count = self.thresholds.iter().position(|&t| draw < t).unwrap_or(MAX_POINTS);
        let mut state = first;
        for i in 0..count {
            state = pcg4d([state[0], state[1], state[2], state[3] ^ i as u32].map(Wrapping)).map(|v| v.0);
            let mut p = [0.0; D];
            for (a, x) in p.iter_mut().enumerate() {
                *x = cell[a] as f32 + (state[a] >> 8) as f32 * STEP;
            }
            visit(p, first[1]);
        }
    }

    /// The `k` feature points nearest to `p`, nearest first, exactly (see the module docs);
    /// fewer only if the ring cap is reached, which the accepted densities make vanishingly
    /// rare.
    #[must_use]
    pub fn nearest(&self, p: [f32; D], k: usize) -> Vec<PoissonFeature<D>> {
        let cell: [i32; D] = std::array::from_fn(|a| p[a].floor() as i32);
        let margin =
            (0..D).map(|a| (p[a] - cell[a] as f32).min(1.0 - (p[a] - cell[a] as f32))).fold(1.0, f32::min);
        let mut best: Vec<PoissonFeature<D>> = Vec::with_capacity(k + 1);
        for r in 0..=max_rings(D) {
            for_ring::<D>(r, |offset| {
                let c: [i32; D] = std::array::from_fn(|a| cell[a] + offset[a]);
                self.points_in(c, |q, cell_id| {
                    let distance = euclidean(p, q);
                    if best.len() < k || distance < best[k - 1].distance {
                        let at = best.partition_point(|f| f.distance <= distance);
                        best.insert(at, PoissonFeature { distance, point: q, cell_id });
                        best.truncate(k);
                    }
                });
            });
            if best.len() == k && best[k - 1].distance <= r as f32 + margin {
                break;
            }
        }
        best
    }
}

/// Distance from `p` to `q`, computed one way everywhere so searches compare exactly.
#[must_use]
pub fn euclidean<const D: usize>(p: [f32; D], q: [f32; D]) -> f32 {
    (0..D).map(|a| (q[a] - p[a]) * (q[a] - p[a])).sum::<f32>().sqrt()
}

/// Calls `visit` with every offset of Chebyshev length exactly `r`.
fn for_ring<const D: usize>(r: i32, mut visit: impl FnMut([i32; D])) {
    let side = 2 * r + 1;
    let total = (side as usize).pow(D as u32);
    for i in 0..total {
        let mut rest = i;
        let mut o = [0i32; D];
        for x in &mut o {
            *x = (rest % side as usize) as i32 - r;
            rest /= side as usize;
        }
        if o.iter().any(|x| x.abs() == r) {
            visit(o);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rings_cover_each_offset_once() {
        let mut seen = std::collections::HashSet::new();
        for r in 0..4 {
            for_ring::<3>(r, |o| assert!(seen.insert(o), "{o:?} twice"));
        }
        assert_eq!(seen.len(), 7 * 7 * 7);
    }

    #[test]
    fn counts_follow_the_poisson_law() {
        let process = Poisson::<2>::new(1.5, 7).unwrap();
        let mut histogram = [0usize; 8];
        let n = 200_000;
        for i in 0..n {
            let mut count = 0;
            process.points_in([i % 1000, i / 1000], |_, _| count += 1);
            histogram[count.min(7)] += 1;
        }
        let mut p = (-1.5f64).exp();
        for (k, &observed) in histogram.iter().enumerate().take(7) {
            let expected = p * n as f64;
            let sigma = expected.sqrt();
            assert!(
                (observed as f64 - expected).abs() < 5.0 * sigma + 1.0,
                "{k} points: {observed} vs {expected:.0}"
            );
            p *= 1.5 / (k + 1) as f64;
        }
    }

    #[test]
    fn bad_densities_are_refused() {
        assert!(Poisson::<2>::new(0.1, 0).unwrap_err().to_string().contains("0.25 to 16"));
        assert!(Poisson::<3>::new(f32::NAN, 0).is_err());
    }
}
