//! The basis functions F1..Fk: candidates from the cells around a sample, a selection network,
//! and the exact search's second look.
//!
//! Everything here is generic over [`Real`], so one definition is the scalar reference, the
//! SIMD kernel and (recorded) the GPU shader. A sample is given as an integer cell and a local
//! offset in it, so precision does not depend on the distance from the origin.

use worley_shade::{Bundle, LeafZip, Real, Tuple, Uint};

use crate::exact::Plan;
use crate::hash::cell_hash;
use crate::metric::Metric;
use crate::network::Keyed;

/// The run-time parameters of the lattice (uniforms on the GPU).
#[derive(Clone, Copy, Debug)]
pub struct Lattice<R: Real, const D: usize> {
    /// How far feature points stray from cell centres: 0 is a regular grid, 1 the full cell.
    pub jitter: R,
    /// Added to every cell coordinate before hashing (see [`crate::hash::seed_offset`]).
    pub seed: Tuple<R::U, D>,
    /// Period per axis in cells, for tileable output (used when the plan is periodic).
    pub period: Tuple<R, D>,
}

/// One of the nearest feature points to a sample.
#[derive(Clone, Copy, Debug)]
pub struct Feature<R: Real, const D: usize> {
    /// The metric's distance from the sample (F_k for the k-th nearest).
    pub distance: R,
    /// Feature point minus sample point.
    pub delta: Tuple<R, D>,
    /// The integer coordinates of the point's cell (two's-complement bits; wrapped into
    /// `[0, period)` on a periodic lattice).
    pub cell: Tuple<R::U, D>,
    /// A 32-bit hash identifying the cell.
    pub id: R::U,
}

impl<R: Real, const D: usize> Feature<R, D> {
    /// The gradient of this basis function with respect to the sample position.
    #[inline(always)]
    #[must_use]
    pub fn gradient(&self, metric: Metric) -> Tuple<R, D> {
        metric.gradient(self.delta, self.distance)
    }
    /// Three random values in `[0, 1)`, constant over the cell (cellnoise).
    #[inline(always)]
    #[must_use]
    pub fn cellnoise(&self) -> Tuple<R, 3> {
        crate::hash::cellnoise::<R>(self.id)
    }
}

/// A candidate feature point as it travels through the network: its key and its payload.
#[derive(Clone, Copy, Debug)]
pub struct Candidate<R: Real, const D: usize> {
    key: R,
    delta: Tuple<R, D>,
    cell: Tuple<R::U, D>,
    id: R::U,
}

impl<R: Real, const D: usize> Keyed<R> for Candidate<R, D> {
    #[inline(always)]
    fn key(&self) -> R {
        self.key
    }
    #[inline(always)]
    fn select(m: R::M, a: Self, b: Self) -> Self {
        Candidate {
            key: R::select(m, a.key, b.key),
            delta: Tuple::select_all(m, a.delta, b.delta),
            cell: a.cell.zip_map(b.cell, |x, y| R::U::select(m, x, y)),
            id: R::U::select(m, a.id, b.id),
        }
    }
}

impl<R: Real, const D: usize> Bundle<R> for Candidate<R, D> {
    #[inline(always)]
    fn zip(self, o: Self, z: &mut impl LeafZip<R>) -> Self {
        Candidate {
            key: self.key.zip(o.key, z),
            delta: self.delta.zip(o.delta, z),
            cell: self.cell.zip(o.cell, z),
            id: self.id.zip(o.id, z),
        }
    }
}

/// The candidate in the cell at `offset` from the sample's cell.
#[inline(always)]
fn candidate<R: Real, const D: usize>(
    plan: &Plan,
    lat: &Lattice<R, D>,
    cell: Tuple<R::U, D>,
    local: Tuple<R, D>,
    offset: [i32; D],
) -> Candidate<R, D> {
    let mut c: Tuple<R::U, D> = Tuple::from_fn(|i| cell.0[i] + R::U::splat(offset[i] as u32));
    if plan.periodic {
        // Wrap into [0, period): exact in f32 for |cell| < 2^24.
        c = Tuple::from_fn(|i| {
            let f = R::from_i32(c.0[i]);
            let p = lat.period.0[i];
            (f - p * (f / p).floor()).to_i32()
        });
    }
    let (u, id) = cell_hash::<R, D>(Tuple::from_fn(|i| c.0[i] + lat.seed.0[i]));
    let delta: Tuple<R, D> =
        Tuple::from_fn(|i| (lat.jitter * (u.0[i] - 0.5) + (offset[i] as f32 + 0.5)) - local.0[i]);
    Candidate { key: plan.metric.key(delta), delta, cell: c, id }
}

/// The feature point of the cell at `offset` from the sample's cell, unsorted: the building
/// block of the search, public for brute-force oracles.
#[inline(always)]
#[must_use]
pub fn feature_at<R: Real, const D: usize>(
    plan: &Plan,
    lat: &Lattice<R, D>,
    cell: Tuple<R::U, D>,
    local: Tuple<R, D>,
    offset: [i32; D],
) -> (R, Feature<R, D>) {
    let c = candidate(plan, lat, cell, local, offset);
    (c.key, Feature { distance: plan.metric.distance(c.key), delta: c.delta, cell: c.cell, id: c.id })
}

/// Inserts `c` into the sorted list `best` (a bubble pass of `K` comparators).
#[inline(always)]
fn insert<R: Real, const D: usize, const K: usize>(
    best: [Candidate<R, D>; K],
    c: Candidate<R, D>,
) -> [Candidate<R, D>; K] {
    let mut best = best;
    let mut carry = c;
    for slot in best.iter_mut() {
        let smaller = carry.key.lt(slot.key);
        let (lo, hi) = (Keyed::select(smaller, carry, *slot), Keyed::select(smaller, *slot, carry));
        *slot = lo;
        carry = hi;
    }
    best
}

/// The key of the nearest point any cell outside the `(2r+1)^D` block around the sample's cell
/// can hold: along each axis, the nearest box beyond the block, and the metric of that offset.
#[inline(always)]
fn outside_key<R: Real, const D: usize>(metric: Metric, jitter: R, local: Tuple<R, D>, r: f32) -> R {
    let h = (R::one() - jitter) * 0.5;
    let zero = R::zero();
    // Distance along each axis to the nearest box among the cells in the block.
    let inside: Tuple<R, D> = local.map(|l| (h - l).max(l - (R::one() - h)).max(zero));
    let mut best = R::splat(f32::INFINITY);
    for i in 0..D {
        let l = local.0[i];
        let across = h + l.min(R::one() - l) + r;
        let mut v = inside;
        v.0[i] = across;
        best = best.min(metric.key(v));
    }
    best
}

/// The `K` nearest feature points to the sample at `local` in `cell`, nearest first.
///
/// `N` must be the plan's base block size `(2 r0 + 1)^D`. With an exact plan, samples whose
/// `K`-th candidate is not provably final look further, in a lazy region (only where needed).
#[inline(always)]
#[must_use]
pub fn nearest<R: Real, const D: usize, const N: usize, const K: usize>(
    plan: &Plan,
    lat: &Lattice<R, D>,
    cell: Tuple<R::U, D>,
    local: Tuple<R, D>,
) -> [Feature<R, D>; K] {
    assert!(N == plan.base_cells() && K == plan.k, "N and K are the plan's block size and k");
    let r0 = plan.base_radius as i32;
    let offsets: [[i32; D]; N] = std::array::from_fn(|n| block_offset::<D>(n, r0));
    let cands: Tuple<Candidate<R, D>, N> = Tuple::from_fn(|n| candidate(plan, lat, cell, local, offsets[n]));
    let sorted = plan.network.apply(cands);
    let mut best: [Candidate<R, D>; K] = std::array::from_fn(|k| sorted.0[k]);
    if plan.exact_radius > plan.base_radius {
        let bound = outside_key(plan.metric, lat.jitter, local, plan.base_radius as f32);
        let unsure = best[K - 1].key.gt(bound);
        best = R::lazy_select(
            unsure,
            || {
                let mut wide = best;
                for o in plan.ring_offsets::<D>() {
                    wide = insert(wide, candidate(plan, lat, cell, local, o));
                }
                wide
            },
            best,
        );
    }
    best.map(|c| Feature { distance: plan.metric.distance(c.key), delta: c.delta, cell: c.cell, id: c.id })
}

/// The `n`-th offset of the `(2r+1)^D` block, first axis fastest.
pub(crate) fn block_offset<const D: usize>(n: usize, r: i32) -> [i32; D] {
    let w = (2 * r + 1) as usize;
    let mut rest = n;
    std::array::from_fn(|_| {
        let o = (rest % w) as i32 - r;
        rest /= w;
        o
    })
}

/// Splits a float position into cell (two's-complement bits) and local offset in `[0, 1)`.
#[inline(always)]
#[must_use]
pub fn split<R: Real, const D: usize>(p: Tuple<R, D>) -> (Tuple<R::U, D>, Tuple<R, D>) {
    let f = p.floor();
    (f.map(|x| x.to_i32()), p - f)
}
