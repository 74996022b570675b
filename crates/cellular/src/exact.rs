//! Which cells to search: the paper's `3^d` block, or an exact search with a proof.
//!
//! ## The bound
//!
//! A feature point of the cell at integer offset `o` lies in the box
//! `o + [h, 1 - h]^d` with `h = (1 - j) / 2` for jitter `j`. For a sample at local position
//! `l` in `[0, 1)^d`, every cell outside the block of radius `r` (offsets with some
//! `|o_i| > r`) has its box at least this far away, in any of our metrics: along an axis `i`
//! the nearest such box is `r + h + min(l_i, 1 - l_i)` away, and along every other axis `m` at
//! least `e_m = max(0, h - l_m, l_m - 1 + h)` (the distance to the nearest box inside the
//! block). The bound is the metric of that offset vector, minimised over `i`; it is exact for
//! the nearest outside box, since farther rings only add distance.
//!
//! **Per sample.** After the base search, if the `k`-th smallest key is at most the bound,
//! no point outside can be nearer: the result is final. This test costs a few operations and
//! passes for almost every sample. For Minkowski it uses a lower bound of the bound, one `pow`
//! instead of one per axis: the Chebyshev bound raised to `p` (`sum |x_i|^p >= max |x_i|^p`),
//! the same at full jitter, where every `e_m` is 0. A lower bound only sends more samples to
//! the wider search; the search of radius `R` below is exact either way.
//!
//! **Per configuration.** The `k`-th nearest point is never farther than `UB_k(l)`, the `k`-th
//! smallest over the base block's cells of the *largest* distance its box allows
//! (`|o_i + 1/2 - l_i| + j/2` per axis). If `UB_k(l) <= bound_R(l)` for every `l`, a search of
//! radius `R` is exact for every sample. [`Plan::new`] finds the smallest such `R` for the
//! dimension, `k`, metric and maximum jitter: it evaluates `UB_k - bound_R` on a grid over
//! `[0, 1/2]^d` (both sides are symmetric under `l_i -> 1 - l_i`) with spacing `s`, and
//! requires it to stay below `-d s`. Both sides are 1-Lipschitz in the L1 norm of `l` (every
//! metric here is dominated by L1), so the difference moves by at most `d s` between grid
//! points: the grid check is a proof, not a sample. Where `R` is the base radius the base
//! search is exact as it stands and no second look is recorded; otherwise the samples that fail
//! the per-sample test look at the ring of cells between the base block and radius `R`, in a
//! lazy region.
//!
//! **In the ring.** The ring's cells are visited nearest first, and a cell whose box is
//! farther than the `k`-th key found so far (the same bound, for one cell's box) is skipped:
//! its point could not enter the best, so skipping it keeps every bit.

use crate::metric::Metric;

/// How the nearest feature points are searched.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Search {
    /// The paper's search of the `3^d` cells around the sample (more in 1D for `k > 3`). Fast;
    /// with high jitter a rare sample gets a farther point than the true k-th nearest.
    Paper,
    /// The true F1..Fk for every sample: the base search, a per-sample proof that it is final,
    /// and a wider search where it is not.
    #[default]
    Exact,
}

/// The structural choices of a search, fixed when code is generated for it.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// The metric.
    pub metric: Metric,
    /// Whether cell coordinates wrap (tileable output).
    pub periodic: bool,
    /// Number of dimensions.
    pub dims: usize,
    /// Radius of the base block (1: the `3^d` cells).
    pub base_radius: u32,
    /// Number of nearest points searched for.
    pub k: usize,
    /// Radius that makes the search exact (equal to `base_radius` when nothing more is needed
    /// or the search is [`Search::Paper`]).
    pub exact_radius: u32,
    ring: Vec<[i32; 4]>,
}

impl Plan {
    /// The plan for `dims` dimensions, `k` nearest points, `metric`, jitter up to `max_jitter`.
    #[must_use]
    pub fn new(
        dims: usize,
        k: usize,
        metric: Metric,
        search: Search,
        periodic: bool,
        max_jitter: f32,
    ) -> Plan {
        let mut base_radius = 1;
        while (2 * base_radius + 1usize).pow(dims as u32) < k {
            base_radius += 1;
        }
        let exact_radius = match search {
            Search::Paper => base_radius,
            Search::Exact => (base_radius..)
                .find(|&r| provably_exact(dims, k, metric, max_jitter as f64, base_radius, r))
                .expect("some radius is exact"),
        };
        let (b, e) = (base_radius as i32, exact_radius as i32);
        let w = (2 * e + 1) as usize;
        let mut ring = (0..w.pow(dims as u32))
            .map(|n| {
                let mut rest = n;
                let mut o = [0i32; 4];
                for c in o.iter_mut().take(dims) {
                    *c = (rest % w) as i32 - e;
                    rest /= w;
                }
                o
            })
            .filter(|o| o.iter().any(|c| c.abs() > b))
            .collect::<Vec<_>>();
        // Nearest cells first, so the `k`-th key falls early and the farther cells are skipped.
        ring.sort_by_key(|o: &[i32; 4]| o.iter().map(|c| (c.abs() - b).max(0).pow(2)).sum::<i32>());
        Plan {
            metric,
            periodic,
            dims,
            base_radius: base_radius as u32,
            k,
            exact_radius: exact_radius as u32,
            ring,
        }
    }

    /// Number of cells in the base block.
    #[must_use]
    pub fn base_cells(&self) -> usize {
        (2 * self.base_radius as usize + 1).pow(self.dims as u32)
    }

    /// Number of extra cells the wider search visits.
    #[must_use]
    pub fn ring_cells(&self) -> usize {
        self.ring.len()
    }

    /// The offsets of the wider search's extra cells.
    pub fn ring_offsets<const D: usize>(&self) -> impl Iterator<Item = [i32; D]> + '_ {
        self.ring.iter().map(|o| worley_shade::array(|i| o[i]))
    }
}

/// Whether a search of radius `r` finds the true `k` nearest for every sample (see the module
/// docs for the argument).
fn provably_exact(d: usize, k: usize, metric: Metric, j: f64, base: usize, r: usize) -> bool {
    let steps: usize = if d >= 4 { 8 } else { 16 };
    let s = 0.5 / steps as f64;
    let h = (1.0 - j) / 2.0;
    let bw = 2 * base + 1;
    let cells = bw.pow(d as u32);
    let points = (steps + 1).pow(d as u32);
    let mut ub = vec![0.0f64; cells];
    let mut v = vec![0.0f64; d];
    for p in 0..points {
        let mut rest = p;
        let l: Vec<f64> = (0..d)
            .map(|_| {
                let x = (rest % (steps + 1)) as f64 * s;
                rest /= steps + 1;
                x
            })
            .collect();
        for (c, u) in ub.iter_mut().enumerate() {
            let mut rest = c;
            for (a, vi) in v.iter_mut().enumerate() {
                let o = (rest % bw) as f64 - base as f64;
                rest /= bw;
                *vi = (o + 0.5 - l[a]).abs() + j / 2.0;
            }
            *u = metric.norm_f64(&v);
        }
        ub.sort_by(f64::total_cmp);
        let upper = ub[k - 1];
        let inside: Vec<f64> = l.iter().map(|&x| (h - x).max(x - 1.0 + h).max(0.0)).collect();
        let mut bound = f64::INFINITY;
        for i in 0..d {
            let mut w = inside.clone();
            w[i] = r as f64 + h + l[i].min(1.0 - l[i]);
            bound = bound.min(metric.norm_f64(&w));
        }
        if upper - bound > -(d as f64) * s {
            return false;
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_exact_configurations_need_no_second_look() {
        // Small jitter: the 3^d block provably holds the nearest points.
        assert_eq!(Plan::new(2, 1, Metric::Euclidean, Search::Exact, false, 0.5).exact_radius, 1);
        assert_eq!(Plan::new(3, 2, Metric::Euclidean, Search::Exact, false, 0.25).exact_radius, 1);
        assert_eq!(Plan::new(1, 2, Metric::Euclidean, Search::Exact, false, 0.9).exact_radius, 1);
        // Full jitter: a wider look is needed; a 5x5 block is enough in 2D for F1..F4.
        let p = Plan::new(2, 4, Metric::Euclidean, Search::Exact, false, 1.0);
        assert_eq!((p.base_radius, p.exact_radius, p.ring_cells()), (1, 2, 16));
        assert_eq!(Plan::new(2, 4, Metric::Euclidean, Search::Paper, false, 1.0).exact_radius, 1);
        assert_eq!(Plan::new(1, 4, Metric::Euclidean, Search::Paper, false, 1.0).base_cells(), 5);
    }
}
