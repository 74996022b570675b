//! The basis functions F1..Fk: candidates from the cells around a sample, a selection network,
//! and the exact search's second look.
//!
//! Everything here is generic over [`Real`], so one definition is the scalar reference, the
//! SIMD kernel and (recorded) the GPU shader. A sample is given as an integer cell and a local
//! offset in it, so precision does not depend on the distance from the origin.

use worley_shade::{Bundle, LeafZip, Real, Tuple, Uint, array, unrolled};

use crate::exact::Plan;
use crate::hash::{Near, STEP, affine_state, hashed, offset_deltas, pcg3d, unit};
use crate::metric::Metric;
use crate::network::{Keyed, Selection, insert};

/// The run-time parameters of the lattice (uniforms on the GPU).
#[derive(Clone, Copy, Debug)]
pub struct Lattice<R: Real, const D: usize> {
    /// How far feature points stray from cell centres: 0 is a regular grid, 1 the full cell.
    pub jitter: R,
    /// Added to every cell coordinate before hashing (see [`crate::hash::seed_offset`]).
    pub seed: Tuple<R::U, D>,
    /// Period per axis in cells, for tileable output (used when the plan is periodic).
    pub period: Tuple<R, D>,
    /// Feature points moving on orbits (a dynamic texture), or still points.
    pub motion: Option<Motion<R>>,
}

/// Feature points on the move: each circles its jittered place, from its own starting angle
/// and in its own direction, once per unit of time, so an animation over one unit loops
/// seamlessly.
///
/// A point strays at most `jitter / 2` from its cell centre along each axis whatever the
/// `amount` (the orbit takes its room from the jitter), so the exact search's proof holds.
#[derive(Clone, Copy, Debug)]
pub struct Motion<R: Real> {
    /// Cosine of the angle turned so far (`2 pi time`).
    pub cos: R,
    /// Sine of the angle turned so far.
    pub sin: R,
    /// Share of the jitter spent on the orbit, 0 (still) to 1 (the points only circle).
    pub amount: R,
}

impl<R: Real> Motion<R> {
    /// The motion at `time` (in loops) with orbits taking `amount` of the jitter. The angle is
    /// computed once here, not per feature point.
    #[inline(always)]
    #[must_use]
    pub fn at(time: R, amount: R) -> Self {
        let turn = time.fract() * std::f32::consts::TAU;
        Motion { cos: turn.cos(), sin: turn.sin(), amount }
    }

    /// The offset of the point of cell `id`, whose still offset is `still` (each in
    /// `[-1/2, 1/2]`), at this time: the still offset and the orbit, mixed by `amount`.
    #[inline(always)]
    fn offset<const D: usize>(&self, id: R::U, still: Tuple<R, D>) -> Tuple<R, D> {
        let h = pcg3d([id, R::U::splat(0x2c1b_3c6d), R::U::splat(0x297a_2d39)]);
        // A starting direction (normalised from a random point of the square: no trig per
        // point), turned by the motion's angle one way or the other.
        let (a, b) = (unit::<R>(h[0]) * 2.0 - 1.0, unit::<R>(h[2]) * 2.0 - 1.0);
        let norm = (a * a + b * b).max(R::splat(1e-12)).inverse_sqrt();
        let (a, b) = (a * norm, b * norm);
        let spin = (R::from_i32(h[1].shr(31)) * 2.0 - 1.0) * self.sin;
        let (x, y) = (a * self.cos - b * spin, b * self.cos + a * spin);
        let circle = [x, y, -x, -y];
        let keep = R::one() - self.amount;
        let half = self.amount * 0.5;
        Tuple::from_fn(
            #[inline(always)]
            |i| still.0[i] * keep + half * circle[i],
        )
    }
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

/// A candidate feature point as it travels through the network: its key and one word of
/// payload. The per-point search packs the cell's offset from the sample's cell in it, 4 bits
/// per axis (biased by 8), and rebuilds the `k` winners from it afterwards, which costs less
/// than carrying them through every comparator; the region renderer carries the cell's id.
#[derive(Clone, Copy, Debug)]
pub struct Candidate<R: Real> {
    pub(crate) key: R,
    pub(crate) tag: R::U,
}

#[cfg(feature = "render")]
impl<R: Real> Candidate<R> {
    /// A candidate with sort key `key` and payload `tag`.
    #[inline(always)]
    pub(crate) fn new(key: R, tag: R::U) -> Self {
        Candidate { key, tag }
    }
}

impl<R: Real> Keyed<R> for Candidate<R> {
    #[inline(always)]
    fn key(&self) -> R {
        self.key
    }
    #[inline(always)]
    fn select(m: R::M, a: Self, b: Self) -> Self {
        Candidate { key: R::select(m, a.key, b.key), tag: R::U::select(m, a.tag, b.tag) }
    }
}

impl<R: Real> Bundle<R> for Candidate<R> {
    #[inline(always)]
    fn zip(self, o: Self, z: &mut impl LeafZip<R>) -> Self {
        Candidate { key: self.key.zip(o.key, z), tag: self.tag.zip(o.tag, z) }
    }
}

/// Packs a cell offset (each component in `[-7, 7]`) into a tag.
#[inline(always)]
fn pack<const D: usize>(offset: [i32; D]) -> u32 {
    let mut t = 0u32;
    for (a, &o) in offset.iter().enumerate() {
        t |= ((o + 8) as u32) << (4 * a);
    }
    t
}

/// The feature point of the cell with coordinates `c` (not yet wrapped): the cell's
/// coordinates (wrapped into `[0, period)` on a periodic lattice), the point's offset from the
/// cell's centre (already scaled by the jitter) and the cell's id: where feature points are,
/// for the winners, the exact search's ring and the region renderer's tables
/// ([`base_candidates`] takes the same steps, with the hash's affine part shared).
#[inline(always)]
pub(crate) fn cell_point<R: Real, const D: usize>(
    plan: &Plan,
    lat: &Lattice<R, D>,
    c: Tuple<R::U, D>,
) -> (Tuple<R::U, D>, Tuple<R, D>, R::U) {
    let (c, state) = cell_state(plan, lat, c);
    let (u, id) = hashed::<R, D>(state);
    (c, jittered(lat, u, id), id)
}

/// The cell with coordinates `c` (not yet wrapped), wrapped into `[0, period)` on a periodic
/// lattice, and its hash's [`affine_state`] (seed included): where [`cell_point`] and the
/// per-point search's periodic cells start.
#[inline(always)]
fn cell_state<R: Real, const D: usize>(
    plan: &Plan,
    lat: &Lattice<R, D>,
    c: Tuple<R::U, D>,
) -> (Tuple<R::U, D>, [R::U; 4]) {
    let c = wrapped(plan, lat, c);
    (c, affine_state(seeded(lat, c)))
}

/// Cell `c` wrapped into `[0, period)` on a periodic lattice (exact in f32 for
/// `|c| < 2^24`), or `c`.
#[inline(always)]
fn wrapped<R: Real, const D: usize>(plan: &Plan, lat: &Lattice<R, D>, c: Tuple<R::U, D>) -> Tuple<R::U, D> {
    if !plan.periodic {
        return c;
    }
    Tuple::from_fn(
        #[inline(always)]
        |i| {
            let f = R::from_i32(c.0[i]);
            let p = lat.period.0[i];
            (f - p * (f / p).floor()).to_i32()
        },
    )
}

/// Cell `c` with the seed's offset added, as the hash takes it.
#[inline(always)]
fn seeded<R: Real, const D: usize>(lat: &Lattice<R, D>, c: Tuple<R::U, D>) -> Tuple<R::U, D> {
    Tuple::from_fn(
        #[inline(always)]
        |i| c.0[i] + lat.seed.0[i],
    )
}

/// The offset of a cell's feature point from the cell's centre, scaled by the jitter, from the
/// cell's hashed uniforms in centred steps (`steps`, see [`crate::hash::centred`]) and id.
#[inline(always)]
fn jittered<R: Real, const D: usize>(lat: &Lattice<R, D>, steps: Tuple<R, D>, id: R::U) -> Tuple<R, D> {
    let Some(m) = lat.motion else {
        // `jitter * (u - 1/2)` in one multiplication, bit for bit.
        let scale = lat.jitter * STEP;
        return steps.map(
            #[inline(always)]
            |s| s * scale,
        );
    };
    let still = steps.map(
        #[inline(always)]
        |s| s * STEP,
    );
    m.offset(id, still).map(
        #[inline(always)]
        |s| lat.jitter * s,
    )
}

/// The feature point of the cell at offset `o` (also given as floats, `of`) from the sample's
/// cell, with its key: the one definition the ring's candidates and the winners are computed
/// by ([`base_candidates`] takes the same steps, with the same bits).
#[inline(always)]
fn feature<R: Real, const D: usize>(
    plan: &Plan,
    lat: &Lattice<R, D>,
    cell: Tuple<R::U, D>,
    local: Tuple<R, D>,
    o: Tuple<R::U, D>,
    of: Tuple<R, D>,
) -> (R, Feature<R, D>) {
    let (c, delta, id) = placed(plan, lat, cell, local, o, of);
    let key = plan.metric.key(delta);
    (key, Feature { distance: plan.metric.distance(key), delta, cell: c, id })
}

/// The cell, delta (feature point minus sample) and id of the feature point of the cell at
/// offset `o` (also given as floats, `of`) from the sample's cell.
#[inline(always)]
fn placed<R: Real, const D: usize>(
    plan: &Plan,
    lat: &Lattice<R, D>,
    cell: Tuple<R::U, D>,
    local: Tuple<R, D>,
    o: Tuple<R::U, D>,
    of: Tuple<R, D>,
) -> (Tuple<R::U, D>, Tuple<R, D>, R::U) {
    let (c, jittered, id) = cell_point(plan, lat, offset_cell(cell, o));
    (c, centred_delta(jittered, of.map(half_past), local), id)
}

/// The cell at offset `o` from `cell` (not yet wrapped).
#[inline(always)]
fn offset_cell<U: Uint, const D: usize>(cell: Tuple<U, D>, o: Tuple<U, D>) -> Tuple<U, D> {
    Tuple::from_fn(
        #[inline(always)]
        |i| cell.0[i] + o.0[i],
    )
}

/// Feature point minus sample, for a point `jittered` from the centre of its cell, that
/// centre at `centre` from the sample's cell, and the sample at `local` in its cell.
#[inline(always)]
fn centred_delta<R: Real, const D: usize>(
    jittered: Tuple<R, D>,
    centre: Tuple<R, D>,
    local: Tuple<R, D>,
) -> Tuple<R, D> {
    Tuple::from_fn(
        #[inline(always)]
        |i| delta_along(jittered.0[i], centre.0[i], local.0[i]),
    )
}

/// A cell offset `of` plus one half: where the centre of that cell is, from the sample's cell.
#[inline(always)]
pub(crate) fn half_past<R: Real>(of: R) -> R {
    of + 0.5
}

/// Feature point minus sample along one axis, from the point's jittered offset in its cell,
/// its cell's centre ([`half_past`]) and the sample's local offset: the one expression every
/// path computes a delta by, so that their bits agree.
#[inline(always)]
pub(crate) fn delta_along<R: Real>(jittered: R, centre: R, local: R) -> R {
    delta_from(placed_along(jittered, centre), local)
}

/// Where a feature point lies along one axis from the sample's cell: its jittered offset in
/// its cell plus that cell's centre. The first step of [`delta_along`], which region tables
/// take once per cell.
#[inline(always)]
pub(crate) fn placed_along<R: Real>(jittered: R, centre: R) -> R {
    jittered + centre
}

/// Feature point minus sample along one axis, from where the point lies ([`placed_along`]) and
/// the sample's local offset: the second step of [`delta_along`].
#[inline(always)]
pub(crate) fn delta_from<R: Real>(placed: R, local: R) -> R {
    placed - local
}

/// The constant `offset` as the offset tuples [`feature`] takes: integers and floats.
#[inline(always)]
fn offset_tuples<R: Real, const D: usize>(offset: [i32; D]) -> (Tuple<R::U, D>, Tuple<R, D>) {
    (
        Tuple::from_fn(
            #[inline(always)]
            |i| R::U::splat(offset[i] as u32),
        ),
        Tuple::from_fn(
            #[inline(always)]
            |i| R::splat(offset[i] as f32),
        ),
    )
}

/// The candidate in the cell at the constant `offset`.
#[inline(always)]
fn candidate<R: Real, const D: usize>(
    plan: &Plan,
    lat: &Lattice<R, D>,
    cell: Tuple<R::U, D>,
    local: Tuple<R, D>,
    offset: [i32; D],
) -> Candidate<R> {
    let (o, of) = offset_tuples(offset);
    Candidate { key: feature(plan, lat, cell, local, o, of).0, tag: R::U::splat(pack(offset)) }
}

/// The feature point a winning candidate stands for.
#[inline(always)]
fn winner<R: Real, const D: usize>(
    plan: &Plan,
    lat: &Lattice<R, D>,
    cell: Tuple<R::U, D>,
    local: Tuple<R, D>,
    c: Candidate<R>,
) -> Feature<R, D> {
    let o: Tuple<R::U, D> = Tuple::from_fn(
        #[inline(always)]
        |a| (c.tag.shr(4 * a as u32) & R::U::splat(15)) - R::U::splat(8),
    );
    let of = o.map(
        #[inline(always)]
        |x| R::from_i32(x),
    );
    feature(plan, lat, cell, local, o, of).1
}

/// The feature point of the cell at `offset` from the sample's cell, with its key: the
/// building block of the search, public for brute-force oracles.
#[inline(always)]
#[must_use]
pub fn feature_at<R: Real, const D: usize>(
    plan: &Plan,
    lat: &Lattice<R, D>,
    cell: Tuple<R::U, D>,
    local: Tuple<R, D>,
    offset: [i32; D],
) -> (R, Feature<R, D>) {
    let (o, of) = offset_tuples(offset);
    feature(plan, lat, cell, local, o, of)
}

/// The key of the nearest point any cell outside the `(2r+1)^D` block around the sample's cell
/// can hold: along each axis, the nearest box beyond the block, and the metric of that offset.
/// For Minkowski, a lower bound of it: the Chebyshev key raised to `p` (a key `sum |d_i|^p` is
/// at least `(max |d_i|)^p`), one `pow` where the shares would take `2 D`. Written out in every
/// kernel, those took over a third of the crate's release build time; at full jitter, where
/// every other axis' share is 0, the bound is the same.
#[inline(always)]
fn outside_key<R: Real, const D: usize>(metric: Metric, jitter: R, local: Tuple<R, D>, r: f32) -> R {
    let h = border_margin(jitter);
    metric.chosen(
        #[inline(always)]
        |metric| {
            outside_key_of(
                metric,
                local.map(
                    #[inline(always)]
                    |l| OutsideShares::at(metric, h, l, r),
                ),
            )
        },
    )
}

/// A sample's shares, along one axis, of [`outside_key`] (in the metric its keys are joined
/// in: Chebyshev's for Minkowski): inside the block, the gap to the box of the cells level with
/// it; across, the gap to the nearest box beyond the block. Region rows, whose samples share
/// every axis but the first, make the others' once per row.
#[derive(Clone, Copy)]
pub(crate) struct OutsideShares<R> {
    inside: R,
    across: R,
}

impl<R: Real> OutsideShares<R> {
    /// The shares of a sample at `l` along its axis, in `metric`, for points kept `h` from
    /// their cells' borders ([`border_margin`]) and a block of radius `r`.
    #[inline(always)]
    pub(crate) fn at(metric: Metric, h: R, l: R, r: f32) -> Self {
        let metric = joined_in(metric);
        OutsideShares {
            inside: metric.share(own_box_gap(h, l)),
            across: metric.share(h + l.min(R::one() - l) + r),
        }
    }
}

/// The metric [`outside_key`] joins its shares in: Chebyshev's for Minkowski (see there).
#[inline(always)]
fn joined_in(metric: Metric) -> Metric {
    match metric {
        Metric::Minkowski(_) => Metric::Chebyshev,
        other => other,
    }
}

/// [`outside_key`] from each axis' [`OutsideShares`], made in `metric`: the least over the
/// axes of the key across the block along that axis and inside it along the others, each
/// offset's shares picked by constant indices. (A rolled loop over the axes that built each
/// offset and its key afresh was vectorised by LLVM across the axes, into gathers and scatters
/// that took 40% of an exact 3D render.)
#[inline(always)]
pub(crate) fn outside_key_of<R: Real, const D: usize>(
    metric: Metric,
    shares: Tuple<OutsideShares<R>, D>,
) -> R {
    let joined = joined_in(metric);
    let mut best = R::splat(f32::INFINITY);
    unrolled::<D>(
        #[inline(always)]
        |i| {
            let offset: Tuple<R, D> = Tuple::from_fn(
                #[inline(always)]
                |a| if a == i { shares.0[a].across } else { shares.0[a].inside },
            );
            best = best.min(joined.joined(offset));
        },
    );
    match metric {
        Metric::Minkowski(p) => best.pow(R::splat(p)),
        _ => best,
    }
}

/// How far a feature point keeps from its cell's borders along each axis, `(1 - jitter) / 2`:
/// the point lies in `[h, 1 - h]` of its cell.
#[inline(always)]
pub(crate) fn border_margin<R: Real>(jitter: R) -> R {
    (R::one() - jitter) * 0.5
}

/// The gap along one axis from a sample at `l` in its cell to the span `[h, 1 - h]` that the
/// points of the cells level with it lie in (0 inside it).
#[inline(always)]
fn own_box_gap<R: Real>(h: R, l: R) -> R {
    (h - l).max(l - (R::one() - h)).max(R::zero())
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
    let best = search::<R, D, N, K>(
        plan,
        lat,
        (cell, local),
        #[inline(always)]
        |offset, _| R::U::splat(pack(offset)),
        #[inline(always)]
        |o| candidate(plan, lat, cell, local, o),
    );
    array(
        #[inline(always)]
        |k| winner(plan, lat, cell, local, best[k]),
    )
}

/// The distances and cell ids of the `K` nearest feature points to the sample at `local` in
/// `cell`, nearest first: [`nearest`]'s bits, without rebuilding the winners (the candidates
/// carry their ids), for renderers that need no more.
#[cfg(feature = "render")]
#[inline(always)]
#[must_use]
pub(crate) fn nearest_ids<R: Real, const D: usize, const N: usize, const K: usize>(
    plan: &Plan,
    lat: &Lattice<R, D>,
    cell: Tuple<R::U, D>,
    local: Tuple<R, D>,
) -> [(R, R::U); K] {
    let best = search::<R, D, N, K>(
        plan,
        lat,
        (cell, local),
        #[inline(always)]
        |_, id| id,
        #[inline(always)]
        |o| {
            let (key, f) = feature_at(plan, lat, cell, local, o);
            Candidate::new(key, f.id)
        },
    );
    distances_ids(plan.metric, &best)
}

/// The per-point search for the sample at `local` in `cell`: the selection network over the
/// base block's candidates, tagged by `tag` of their cell offset and id, then [`settle`], with
/// the ring's candidates from `ring`.
#[inline(always)]
fn search<R: Real, const D: usize, const N: usize, const K: usize>(
    plan: &Plan,
    lat: &Lattice<R, D>,
    (cell, local): (Tuple<R::U, D>, Tuple<R, D>),
    tag: impl Fn([i32; D], R::U) -> R::U,
    ring: impl Fn([i32; D]) -> Candidate<R>,
) -> [Candidate<R>; K] {
    assert!(K == plan.k, "K is the plan's k");
    let best = Selection::<N, K>::apply(base_candidates(plan, lat, cell, local, tag));
    settle(plan, lat.jitter, local, best, ring)
}

/// The distances and tags of the winners `best` (tags that are cell ids).
#[cfg(feature = "render")]
#[inline(always)]
pub(crate) fn distances_ids<R: Real, const K: usize>(
    metric: Metric,
    best: &[Candidate<R>; K],
) -> [(R, R::U); K] {
    array(
        #[inline(always)]
        |k| (metric.distance(best[k].key), best[k].tag),
    )
}

/// The candidates of the base block around the sample at `local` in `cell`, in block order,
/// each tagged by `tag` of its cell offset and id.
#[inline(always)]
fn base_candidates<R: Real, const D: usize, const N: usize>(
    plan: &Plan,
    lat: &Lattice<R, D>,
    cell: Tuple<R::U, D>,
    local: Tuple<R, D>,
    tag: impl Fn([i32; D], R::U) -> R::U,
) -> Tuple<Candidate<R>, N> {
    assert!(N == plan.base_cells(), "N is the plan's block size");
    let offsets: [[i32; D]; N] = const { block_offsets::<D, N>() };
    // Off a periodic lattice (where cells wrap, and the hash is not affine in the offset), the
    // cells share the affine part of their hashes.
    let near = (!plan.periodic).then(
        #[inline(always)]
        || Near::<R::U, D>::new(seeded(lat, cell)),
    );
    let deltas: [[u32; 4]; N] = const { offset_deltas::<D, N>(&block_offsets::<D, N>()) };
    let centres: [[f32; D]; N] = const { block_centres::<D, N>() };
    // Each cell's candidate made in one step: arrays of deltas between steps are copied when
    // LLVM does not unroll the loop. (The match on the metric stays in the loop: lifted out,
    // it would compile the whole loop, hash and all, once per metric.)
    Tuple::from_fn(
        #[inline(always)]
        |n| {
            // Only the hash's affine part differs between the two: the rest is written (and
            // compiled) once.
            let state = match near {
                Some(near) => near.at(deltas[n]),
                None => cell_state(plan, lat, offset_cell(cell, offset_tuples::<R, D>(offsets[n]).0)).1,
            };
            let (u, id) = hashed::<R, D>(state);
            let centre = Tuple::from_fn(
                #[inline(always)]
                |a| R::splat(centres[n][a]),
            );
            let delta = centred_delta(jittered(lat, u, id), centre, local);
            Candidate { key: plan.metric.key(delta), tag: tag(offsets[n], id) }
        },
    )
}

/// The `K` best `best` of the base block, with an exact plan made final: the wider search
/// where they are not provably the `K` nearest, taking the ring's candidates from `ring`. The
/// region renderer's tables take the same steps ([`unsure`], then the ring's cells in its
/// order, the same skipped), with the same bits.
#[inline(always)]
pub(crate) fn settle<R: Real, const D: usize, const K: usize>(
    plan: &Plan,
    jitter: R,
    local: Tuple<R, D>,
    best: [Candidate<R>; K],
    ring: impl Fn([i32; D]) -> Candidate<R>,
) -> [Candidate<R>; K] {
    let Some(unsure) = unsure(plan, plan.metric, jitter, local, &best) else {
        return best;
    };
    let search = RingSearch { plan, jitter, local, best, ring };
    R::lazy_select(
        unsure,
        // Out of line: inlined, the ring's loop made LLVM keep more of the base search's values
        // on the stack, and the 3^d search (whose plan has no ring) took 1.25x as long in 3D F4.
        #[inline(always)]
        || R::out_of_line::<RingSearches, _>(search),
        best,
    )
}

/// The exact search's ring for the `K` best `best` of the base block at the sample at `local`,
/// as [`settle`] hands it to [`Real::out_of_line`], with the ring's candidates from `ring`.
struct RingSearch<'a, R: Real, const D: usize, const K: usize, F> {
    plan: &'a Plan,
    jitter: R,
    local: Tuple<R, D>,
    best: [Candidate<R>; K],
    ring: F,
}

/// The home of the exact search's ring searches (see [`worley_shade::homes!`]).
struct RingSearches;

worley_shade::homes! { ring_searches => RingSearches }

impl<R: Real, const D: usize, const K: usize, F> worley_shade::LaneKernel for RingSearch<'_, R, D, K, F>
where
    F: Fn([i32; D]) -> Candidate<R>,
{
    type Output = [Candidate<R>; K];
    #[inline(always)]
    fn run(self) -> Self::Output {
        let reach = Reach::new(self.jitter, self.local);
        let mut wide = self.best;
        // The metric matched where keys are made, as in [`base_candidates`]: chosen once out
        // here, the loop was compiled once per metric, and an unoptimised build of the materials
        // ran out of a rayon thread's stack.
        let metric = self.plan.metric;
        for o in self.plan.ring_offsets::<D>() {
            // A cell whose point cannot come below the `K`-th key would leave the best as they
            // are ([`insert`] puts a candidate behind every key not above its own): its point
            // is not made. (The `K`-th key only falls along the ring. The lanes that are sure
            // take the base block's best, whatever this gives them.)
            let within = reach.least_key(metric, o).lt(wide[K - 1].key);
            wide = R::lazy_update(
                within,
                #[inline(always)]
                || {
                    let mut w = wide;
                    insert(&mut w, (self.ring)(o));
                    w
                },
                wide,
            );
        }
        wide
    }
}

/// What bounds the keys of the exact search's ring cells' points from one sample
/// ([`Reach::least_key`]), a few operations a cell, so that the ring's search makes only the
/// points that can enter the best.
#[derive(Clone, Copy)]
struct Reach<R: Real, const D: usize> {
    /// How far a point keeps from its cell's borders: `(1 - jitter) / 2`.
    h: R,
    /// The sample's offset in its cell.
    local: Tuple<R, D>,
}

/// The share of its bound that [`Reach::least_key`] gives up, for the rounding of keys and of
/// `pow`: the keys of ring cells are at least 1, their rounding errors some `1e-7`.
const REACH_SLACK: f32 = 1.0 - 1.0 / 1024.0;

impl<R: Real, const D: usize> Reach<R, D> {
    /// The reach of the sample at `local` in its cell, with points jittered by `jitter`.
    #[inline(always)]
    fn new(jitter: R, local: Tuple<R, D>) -> Self {
        Reach { h: border_margin(jitter), local }
    }

    /// A lower bound on the key, in `metric`, of the point of the cell at offset `o` (outside
    /// the base block) from the sample's cell. That point lies in the box `o + [h, 1 - h]^D`
    /// ([`outside_key`]); along each axis the gap from the sample at `l` to it is
    /// `o + h - l` for a cell above, `l - (o + 1 - h)` for one below, and for one level with
    /// the sample's cell the gap to its own box (0 inside it). For Minkowski the Chebyshev key
    /// raised to `p`, as in [`outside_key`].
    #[inline(always)]
    fn least_key(&self, metric: Metric, o: [i32; D]) -> R {
        let h = self.h;
        let gaps: Tuple<R, D> = Tuple::from_fn(
            #[inline(always)]
            |a| {
                let l = self.local.0[a];
                let o = o[a];
                match o.signum() {
                    1 => h - l + o as f32,
                    -1 => l + h - (o + 1) as f32,
                    _ => own_box_gap(h, l),
                }
            },
        );
        let key = match metric {
            Metric::Minkowski(p) => Metric::Chebyshev.key(gaps).pow(R::splat(p)),
            other => other.key(gaps),
        };
        key * REACH_SLACK
    }
}

/// The lanes whose `K` best `best` of the base block an exact plan's wider search must settle:
/// those whose `K`-th key exceeds the least key a point outside the block can have
/// ([`outside_key`]); `None` where the plan searches no further than the block. No lane with a
/// NaN key is unsure.
#[inline(always)]
pub(crate) fn unsure<R: Real, const D: usize, const K: usize>(
    plan: &Plan,
    metric: Metric,
    jitter: R,
    local: Tuple<R, D>,
    best: &[Candidate<R>; K],
) -> Option<R::M> {
    unsure_of(
        plan.searches_ring(),
        best,
        #[inline(always)]
        || outside_key(metric, jitter, local, plan.base_radius as f32),
    )
}

/// [`unsure`] from the bound that `bound` makes ([`outside_key`]'s, asked for only where the
/// plan `searches_ring`).
#[inline(always)]
pub(crate) fn unsure_of<R: Real, const K: usize>(
    searches_ring: bool,
    best: &[Candidate<R>; K],
    bound: impl FnOnce() -> R,
) -> Option<R::M> {
    searches_ring.then(
        #[inline(always)]
        || best[K - 1].key.gt(bound()),
    )
}

/// The width `w = 2r+1` along each axis of a block of `n = w^d` cells, as a constant.
pub(crate) const fn block_width(d: usize, n: usize) -> usize {
    let mut w: usize = 1;
    while w.pow(d as u32) < n {
        w += 2;
    }
    w
}

/// The radius `r` of a block of `n = (2r+1)^d` cells, as a constant.
pub(crate) const fn block_radius(d: usize, n: usize) -> i32 {
    (block_width(d, n) as i32 - 1) / 2
}

/// The `n`-th offset of the `(2r+1)^D` block, first axis fastest.
pub(crate) const fn block_offset<const D: usize>(n: usize, r: i32) -> [i32; D] {
    let w = (2 * r + 1) as usize;
    let mut rest = n;
    let mut o = [0; D];
    let mut a = 0;
    while a < D {
        o[a] = (rest % w) as i32 - r;
        rest /= w;
        a += 1;
    }
    o
}

/// Every offset of the base block of `N` cells, in [`block_offset`]'s order: a constant, so
/// that kernels do not compute it per sample.
pub(crate) const fn block_offsets<const D: usize, const N: usize>() -> [[i32; D]; N] {
    let r = block_radius(D, N);
    let mut out = [[0; D]; N];
    let mut n = 0;
    while n < N {
        out[n] = block_offset::<D>(n, r);
        n += 1;
    }
    out
}

/// The centres of the base block's cells from the sample's cell, [`half_past`] of each offset
/// of [`block_offsets`] (the same bits: small integers and halves are exact in `f32`).
pub(crate) const fn block_centres<const D: usize, const N: usize>() -> [[f32; D]; N] {
    let offsets = block_offsets::<D, N>();
    let mut out = [[0.0; D]; N];
    let mut n = 0;
    while n < N {
        let mut a = 0;
        while a < D {
            out[n][a] = offsets[n][a] as f32 + 0.5;
            a += 1;
        }
        n += 1;
    }
    out
}

/// Splits a float position into cell (two's-complement bits) and local offset in `[0, 1)`.
#[inline(always)]
#[must_use]
pub fn split<R: Real, const D: usize>(p: Tuple<R, D>) -> (Tuple<R::U, D>, Tuple<R, D>) {
    let f = p.floor();
    (
        f.map(
            #[inline(always)]
            |x| x.to_i32(),
        ),
        p - f,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn block_centres_are_the_offsets_half_past() {
        fn check<const D: usize, const N: usize>() {
            for (c, o) in block_centres::<D, N>().iter().zip(&block_offsets::<D, N>()) {
                for (&c, &o) in c.iter().zip(o) {
                    assert_eq!(c.to_bits(), half_past(o as f32).to_bits(), "the centre of offset {o}");
                }
            }
        }
        check::<1, 5>();
        check::<2, 9>();
        check::<3, 27>();
        check::<4, 81>();
    }

    /// Every ring cell's point has a key no smaller than [`Reach::least_key`] gives it, for
    /// samples anywhere in their cell (its borders too), in every metric, at every jitter up to
    /// the plan's, with points still and moving: the ring's search skips no point it needs.
    #[test]
    fn ring_points_lie_beyond_their_reach() {
        use std::num::Wrapping;

        use crate::exact::Search;
        use crate::oracle::Rng;

        fn check<const D: usize>(samples: usize) {
            let metrics = [
                Metric::Euclidean,
                Metric::SquaredEuclidean,
                Metric::Manhattan,
                Metric::Chebyshev,
                Metric::Minkowski(1.5),
                Metric::Minkowski(3.0),
            ];
            let mut rng = Rng(0x9e37_79b9);
            let edges = [0.0, 0.5, 1.0 - f32::EPSILON / 2.0];
            for metric in metrics {
                let plan = Plan::new(D, 4, metric, Search::Exact, false, 1.0);
                assert!(plan.ring_cells() > 0, "{D}D F4 at full jitter searches a ring");
                for jitter in [1.0, 0.6, 0.2] {
                    for motion in [None, Some(Motion::at(0.3, 0.5))] {
                        let lat = Lattice::<f32, D> {
                            jitter,
                            seed: Tuple::from_fn(|i| Wrapping(i as u32 * 7919)),
                            period: Tuple::from_fn(|_| 1.0),
                            motion,
                        };
                        for s in 0..samples {
                            let cell = Tuple::from_fn(|_| Wrapping(rng.cell() as u32));
                            let local = Tuple::from_fn(|_| match s % 4 {
                                0 => edges[rng.bits() as usize % edges.len()],
                                _ => rng.unit(),
                            });
                            let reach = Reach::new(jitter, local);
                            for o in plan.ring_offsets::<D>() {
                                let (key, _) = feature_at(&plan, &lat, cell, local, o);
                                let least = reach.least_key(metric, o);
                                assert!(
                                    key >= least,
                                    "{D}D {metric:?} jitter {jitter}: cell {o:?} from {local:?} has key {key}, below its reach {least}"
                                );
                                // And no looser than the slack: the gap to the cell's box is
                                // the largest of the gaps to its two ends and 0.
                                let h = (1.0 - jitter) / 2.0;
                                let gaps: Tuple<f32, D> = Tuple::from_fn(|a| {
                                    let (lo, hi) = (o[a] as f32 + h, (o[a] + 1) as f32 - h);
                                    (lo - local.0[a]).max(local.0[a] - hi).max(0.0)
                                });
                                let bound = match metric {
                                    Metric::Minkowski(p) => Metric::Chebyshev.key(gaps).powf(p),
                                    other => other.key(gaps),
                                };
                                assert!(
                                    (least - bound * REACH_SLACK).abs() <= 1e-5 * bound,
                                    "{D}D {metric:?}: cell {o:?} from {local:?} has reach {least}, not {bound} less the slack"
                                );
                            }
                        }
                    }
                }
            }
        }
        check::<1>(4000);
        check::<2>(2000);
        check::<3>(400);
        check::<4>(40);
    }
}
