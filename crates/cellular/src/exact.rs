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
//! points: the grid check is a proof, not a sample. Both sides are symmetric under
//! permutations of the axes too (the block is, and every metric), so only the grid points
//! whose coordinates are in order are evaluated: 969 of 4913 in 3D, 495 of 6561 in 4D (with
//! half the steps). A 3D plan takes about 0.2 ms to build and a 4D one 0.4 ms (2.6 and 13 ms
//! on the whole grid). Where `R` is the base radius the base search is exact as it stands and
//! no second look is recorded; otherwise the samples that fail the per-sample test look at the
//! ring of cells between the base block and radius `R`, in a lazy region.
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

    /// Whether the exact search looks beyond the base block (for the samples it is unsure of).
    #[must_use]
    pub(crate) fn searches_ring(&self) -> bool {
        self.exact_radius > self.base_radius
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
/// docs for the argument): the bound holds at every point of the grid over `[0, 1/2]^d` whose
/// coordinates are in order ([`ordered_points`]).
fn provably_exact(d: usize, k: usize, metric: Metric, j: f64, base: usize, r: usize) -> bool {
    holds_on(ordered_points(d, grid_steps(d)), (d, k, metric, j), (base, r))
}

/// Whether the [`slack`] is below `-d s` at each of `points` (indices on the grid of
/// [`grid_steps`] steps of `s` along each axis of `[0, 1/2]`), for `d` dimensions, the `k`
/// nearest, `metric` and jitter `j`, and a search of radius `r` around a base block of radius
/// `base`.
fn holds_on(
    points: impl Iterator<Item = [usize; 4]>,
    (d, k, metric, j): (usize, usize, Metric, f64),
    (base, r): (usize, usize),
) -> bool {
    let s = 0.5 / grid_steps(d) as f64;
    let centres = cell_centres(d, base);
    let mut ub = vec![0.0f64; centres.len()];
    points.into_iter().all(|p| {
        let l = p.map(|i| i as f64 * s);
        slack(k, metric, j, (&centres, r), &l[..d], &mut ub) <= -(d as f64) * s
    })
}

/// The steps of [`provably_exact`]'s grid along each axis of `[0, 1/2]` in `d` dimensions.
fn grid_steps(d: usize) -> usize {
    if d >= 4 { 8 } else { 16 }
}

/// The centres of the cells of the block of radius `base` in `d` dimensions, from the centre's
/// cell: each offset plus one half.
fn cell_centres(d: usize, base: usize) -> Vec<[f64; 4]> {
    let bw = 2 * base + 1;
    (0..bw.pow(d as u32))
        .map(|c| std::array::from_fn(|a| ((c / bw.pow(a as u32)) % bw) as f64 - base as f64 + 0.5))
        .collect()
}

/// The points of a grid of `steps + 1` values per axis in `d` dimensions whose indices do not
/// decrease along the axes, in lexical order: one of each set of points that a permutation of
/// the axes maps onto each other, `C(steps + d, d)` of `(steps + 1)^d` (969 of 4913 in 3D with
/// 16 steps). Rounding each coordinate of a sample to the grid keeps their order, so a sample
/// with ordered coordinates is as near one of these as to any point of the whole grid.
fn ordered_points(d: usize, steps: usize) -> impl Iterator<Item = [usize; 4]> {
    std::iter::successors(Some([0; 4]), move |p| {
        let a = (0..d).rev().find(|&a| p[a] < steps)?;
        let mut next = *p;
        next[a..d].fill(p[a] + 1);
        Some(next)
    })
}

/// `UB_k(l) - bound_r(l)` for the sample at `l` (see the module docs): how far inside the search of
/// radius `r` the `k`-th nearest point is sure to lie, where it is negative, with the centres of
/// the base block's cells (`o + 1/2`) in `centres`. The same for every permutation of `l`'s
/// coordinates, since the block and every metric are symmetric under permutations of the axes, and
/// under `l_i -> 1 - l_i`. `ub` holds a key for each of the block's cells.
fn slack(
    k: usize,
    metric: Metric,
    j: f64,
    (centres, r): (&[[f64; 4]], usize),
    l: &[f64],
    ub: &mut [f64],
) -> f64 {
    let d = l.len();
    let h = (1.0 - j) / 2.0;
    for (centre, u) in centres.iter().zip(ub.iter_mut()) {
        let v: [f64; 4] =
            std::array::from_fn(|a| if a < d { (centre[a] - l[a]).abs() + j / 2.0 } else { 0.0 });
        *u = metric.norm_f64(&v[..d]);
    }
    let upper = *ub.select_nth_unstable_by(k - 1, f64::total_cmp).1;
    let mut inside = [0.0f64; 4];
    for (e, &x) in inside.iter_mut().zip(l) {
        *e = (h - x).max(x - 1.0 + h).max(0.0);
    }
    let bound = (0..d)
        .map(|i| {
            let mut w = inside;
            w[i] = r as f64 + h + l[i].min(1.0 - l[i]);
            metric.norm_f64(&w[..d])
        })
        .fold(f64::INFINITY, f64::min);
    upper - bound
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashSet;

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

    /// The point of number `n` of the whole grid of `steps + 1` values per axis in `d`
    /// dimensions, by its indices.
    fn grid_point(d: usize, steps: usize, n: usize) -> [usize; 4] {
        std::array::from_fn(|a| if a < d { n / (steps + 1).pow(a as u32) % (steps + 1) } else { 0 })
    }

    #[test]
    fn ordered_points_stand_for_every_point_of_the_grid() {
        for d in 1..=4 {
            let steps = grid_steps(d);
            let ordered: HashSet<[usize; 4]> = ordered_points(d, steps).collect();
            let binomial = (1..=d).fold(1, |c, i| c * (steps + i) / i);
            assert_eq!(ordered_points(d, steps).count(), binomial, "{d}D: C(steps + d, d) points");
            assert_eq!(ordered.len(), binomial, "{d}D: none twice");
            for n in 0..(steps + 1).pow(d as u32) {
                let mut p = grid_point(d, steps, n);
                p[..d].sort_unstable();
                assert!(ordered.contains(&p), "{d}D: {p:?}");
            }
        }
    }

    const METRICS: [Metric; 4] =
        [Metric::Euclidean, Metric::Manhattan, Metric::Chebyshev, Metric::Minkowski(3.0)];

    #[test]
    fn the_slack_is_the_same_for_samples_with_permuted_or_mirrored_coordinates() {
        let mut state = 0x2545_f491_u32;
        let mut unit = move || {
            state = state.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            f64::from(state >> 8) / f64::from(1u32 << 24)
        };
        for d in 2..=4 {
            let centres = cell_centres(d, 1);
            let mut ub = vec![0.0; centres.len()];
            for (metric, k, j) in
                METRICS.iter().flat_map(|&m| (1..=4).flat_map(move |k| [(m, k, 1.0), (m, k, 0.6)]))
            {
                for _ in 0..50 {
                    let l: Vec<f64> = (0..d).map(|_| unit()).collect();
                    let slack_at = |l: &[f64], ub: &mut [f64]| slack(k, metric, j, (&centres, 2), l, ub);
                    let at = slack_at(&l, &mut ub);
                    let mut rotated = l.clone();
                    rotated.rotate_left(1);
                    let mut swapped = l.clone();
                    swapped.swap(0, 1);
                    let mut mirrored = l.clone();
                    mirrored[d - 1] = 1.0 - mirrored[d - 1];
                    for other in [rotated, swapped, mirrored] {
                        let there = slack_at(&other, &mut ub);
                        assert!(
                            (at - there).abs() < 1e-12,
                            "{d}D {metric:?} k {k} j {j}: {l:?} {at}, {other:?} {there}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn the_ordered_grid_finds_the_radius_the_whole_grid_does() {
        let on_the_whole_grid = |d: usize, k: usize, metric: Metric, j: f64, r: usize| {
            let steps = grid_steps(d);
            let whole = (0..(steps + 1).pow(d as u32)).map(|n| grid_point(d, steps, n));
            holds_on(whole, (d, k, metric, j), (1, r))
        };
        for d in 2..=4 {
            for (metric, k, j) in
                METRICS.iter().flat_map(|&m| (1..=4).flat_map(move |k| [(m, k, 1.0), (m, k, 0.8)]))
            {
                let whole = (1..).find(|&r| on_the_whole_grid(d, k, metric, j, r)).unwrap();
                let ordered = (1..).find(|&r| provably_exact(d, k, metric, j, 1, r)).unwrap();
                assert_eq!(ordered, whole, "{d}D {metric:?} k {k} jitter {j}");
            }
        }
    }
}
