//! Rendering a region band by band, each cell's feature point made once.
//!
//! Along a row of a region (axis 0 varies, the other axes are fixed) neighbouring samples share
//! their cells, and the per-point search hashes the same cells again and again. The renderer takes
//! the rows in bands (one task each); for rows in the same cells along the other axes it hashes
//! every cell they can reach once, 16 at a time, into a [`Table`], and per row it computes each
//! entry's share of the key along the other axes, which is the same for every sample of the row
//! ([`Metric::rest_key`]). Each chunk of up to 16 samples in one cell then builds a candidate from
//! two broadcasts (where the point lies along axis 0 from the chunk's cell, and that share) and its
//! lanes' axis-0 deltas, instead of hashing; so do the candidates of the exact search's ring, where
//! a chunk needs them. The base block's points and ids are gathered into one record per cell when
//! a table is made, so that a chunk finds them all in one place; its key shares, which change
//! from row to row, are read from the table's lines in 2D, a run of consecutive entries
//! per line of the block ([`Table::base_row`]), and gathered into records per row in 3D (see
//! [`Table::BY_LINE`]). In 3D a chunk visits only the candidates that can be among the `k`
//! nearest to one of its lanes ([`Table::contenders`], found for all of a row's chunks before
//! they are searched). Every row of a region is cut into the same chunks, so the chunks' cells
//! and lanes along axis 0 are found once per render ([`row_chunks`]). Tables are made in 2D and
//! 3D with AVX2 or AVX-512, where they pay for their code: a 1D row has no other rows to share
//! its table with, and renders faster point by point ([`table_samples`]).
//!
//! The table holds exactly what the per-point search computes for a cell ([`cell_point`]), and a
//! chunk builds each candidate's key from it by the same operations in the same order
//! ([`Metric::key`] joins axis 0's share last for this), then runs the same selection network over
//! the same candidates in the same order and the per-point path's exact search in its own steps
//! (the test of [`settle`](crate::basis::settle), [`unsure`](crate::basis::unsure), then the ring's
//! cells in the same order, from the table), so every sample gets the per-point path's bits, ties
//! included. (The candidates a 3D chunk skips are beaten by `k` others in every lane, and the
//! streamed networks keep the first of equal keys, so skipping them keeps the bits:
//! [`Selection::streamed_among`]; the ring cells a chunk's search skips cannot enter its `k` best:
//! [`Table::ring_inserted`].) Where the network allows, it runs [streamed](Selection::streamed):
//! each candidate is made where the network takes it, and only the best `k` are live at once (all
//! 27 of a 3D chunk spilled to the stack otherwise). Rows with few samples per cell, whose chunks
//! would leave most lanes idle, take the per-point path itself: below 4 a cell, or more where
//! tables pay less ([`table_samples`]).

use std::mem::MaybeUninit;

use worley_shade::lanes::LANES;
use worley_shade::{Dispatcher, F32x16, Home, LaneKernel, M32x16, Mask, Real, Tuple, U32x16, Uint, array};

use crate::basis::{
    Candidate, Lattice, OutsideShares, block_centres, block_offset, block_offsets, block_radius, block_width,
    border_margin, cell_point, delta_along, delta_from, distances_ids, half_past, nearest_ids,
    outside_key_of, placed_along, unsure_of,
};
use crate::exact::Plan;
use crate::metric::Metric;
use crate::network::{Selection, insert};
use crate::noise::Noise;

/// Where a row of a region lies along the axes other than 0: the cell and the local offset
/// along each (axis 0's entries unused).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Place {
    /// The row's cell along axes 1...
    pub(crate) cell: [i32; 4],
    /// The row's local offset along axes 1...
    pub(crate) local: [f32; 4],
}

/// Consecutive rows of a region, or one segment of a long row ([`Band::first`]), rendered by
/// one task: axis 0 varies along a row; the output slices hold the rows one after the other,
/// `K` distances and ids per sample.
pub(crate) struct Band<'a> {
    pub(crate) noise: &'a Noise,
    /// Cell and local offset of every row's first sample along axis 0.
    pub(crate) x0: (i32, f32),
    /// The index along axis 0 of the band's first sample in each of its rows: 0 but in a
    /// segment of a row rendered point by point.
    pub(crate) first: usize,
    /// Spacing between samples, in cells.
    pub(crate) spacing: f32,
    /// Where each row lies along the other axes.
    pub(crate) rows: &'a [Place],
    /// The chunks every row is cut into along axis 0 ([`row_chunks`]): the same for every row
    /// of a region, so found once per render, and only where it renders [`from_tables`] (a 1D
    /// row spent more time there than in its per-point search).
    pub(crate) chunks: &'a [CellChunk],
    /// Where the rows' distances go; every one is written.
    pub(crate) distances: &'a mut [MaybeUninit<f32>],
    /// Where the rows' ids go; every one is written.
    pub(crate) ids: &'a mut [MaybeUninit<u32>],
}

impl Band<'_> {
    /// Samples per row of the band (of the segment, where the band is one).
    fn row_len<const K: usize>(&self) -> usize {
        self.distances.len() / (K * self.rows.len())
    }
}

/// Renders `band` with SIMD lanes on the widest instruction set the CPU has: from tables where
/// [`from_tables`] says so and the CPU has AVX2 or AVX-512, point by point otherwise.
pub(crate) fn run_band<const D: usize, const N: usize, const K: usize>(band: Band<'_>)
where
    Shape<D, K>: Home,
{
    type Unit<const D: usize, const K: usize> = <Shape<D, K> as Home>::Unit;
    // Tables only in 2D and 3D, so that no 1D or 4D table kernel is compiled.
    let band = if const { D == 2 || D == 3 } && from_tables(D, K, band.spacing) {
        match Unit::<D, K>::dispatch_wide(TableBand::<D, N, K>(band)) {
            Ok(()) => return,
            Err(TableBand(band)) => band,
        }
    } else {
        band
    };
    Unit::<D, K>::dispatch(PointBand::<D, N, K>(band));
}

/// Whether rows of `dims` dimensions, the `k` nearest points and `spacing` render from tables:
/// in 2D and 3D, where a cell holds [`table_samples`] samples or more along axis 0. (In 4D, 27
/// lines of table per row buy less, and in 1D a row has no other rows to share its table with:
/// the per-point path serves.) Only then does a render need its rows' chunks ([`row_chunks`]).
pub(crate) fn from_tables(dims: usize, k: usize, spacing: f32) -> bool {
    (2..=3).contains(&dims) && spacing * table_samples(dims, k) <= 1.0
}

/// The fewest samples a cell must hold along axis 0 for rows of `d` dimensions and the `k`
/// nearest points to render from tables. A table's chunk costs about the same however few of
/// its 16 lanes hold samples; the per-point path fills every lane but hashes each lane's cells,
/// and for F3 and F4 at high jitter searches more of the exact search's ring, where a table's
/// chunk skips the ring cells out of its lanes' reach. Chosen where the two cost about the
/// same (session 35, AVX2, one thread, exact search, jitter 1, 1024^2 in 2D and 128^3 in 3D; ns
/// a sample, per point against tables, at 4 samples a cell and at 2): 2D F1 15 against 7.4, 12
/// against 15; 2D F3 31 against 28, 27 against 45; 2D F4 53 against 45, 43 against 59; 3D F1
/// 27 against 20, 27 against 41; 3D F2 41 against 30, 32 against 54; 3D F3 88 against 43, 39
/// against 66; 3D F4 188 against 77, 74 against 99. 2D F2 at 8 (11 against 8.0; at 4, 11
/// against 15). In 1D, where tables were made until session 35, the per-point path was faster
/// at every spacing measured, 64 samples a cell included (F1 2.2 against 6.3, F2 5.4 against
/// 7.0), once renders that take it stopped cutting their row into chunks. Since session 37 the
/// per-point search skips the ring cells out of a lane's reach too, out of line, and F4 moved
/// (the same way, best of 4, per point against tables): 2D F4 at 4 samples a cell 31 against
/// 43, at 8 30 against 25; 3D F4 at 4 68-71 against 130-134, at 8 63-67 against 76-82, at 16
/// 57-59 against 45-53. F3 moved too (session 38, best of 3 runs of 4): 2D F3 at 4 samples a
/// cell 18 against 26, at 8 17 against 15; 3D F3 at 4 49 against 70, at 8 45 against 40; 3D F2
/// stayed (at 4, 34 against 26).
const fn table_samples(d: usize, k: usize) -> f32 {
    match (d, k) {
        (2, 2..=4) | (3, 3) => 8.0,
        (3, 4) => 16.0,
        _ => 4.0,
    }
}

/// The renderer's kernels for `D` dimensions and the `K` nearest points, whose [`Home`] is a module
/// of their own. Through one dispatcher, the 64 kernels there were then (16 shapes, each point by
/// point and from tables, each for AVX2 and AVX-512) sat in one codegen unit, which LLVM optimised
/// on one thread: the crate's release build used one core of two.
pub(crate) struct Shape<const D: usize, const K: usize>;

worley_shade::homes! {
    d1k1 => Shape<1, 1>, d1k2 => Shape<1, 2>, d1k3 => Shape<1, 3>, d1k4 => Shape<1, 4>,
    d2k1 => Shape<2, 1>, d2k2 => Shape<2, 2>, d2k3 => Shape<2, 3>, d2k4 => Shape<2, 4>,
    d3k1 => Shape<3, 1>, d3k2 => Shape<3, 2>, d3k3 => Shape<3, 3>, d3k4 => Shape<3, 4>,
    d4k1 => Shape<4, 1>, d4k2 => Shape<4, 2>, d4k3 => Shape<4, 3>, d4k4 => Shape<4, 4>,
}

/// Where sample `i + j` of a row lies along axis 0, counted from the row's first cell: the one
/// formula the renderer places samples by, in scalar arithmetic. Lane `j` of
/// [`positions`]`(i)` has the same bits (`i + j` is below 2^24, so the sum is exact either way).
#[inline(always)]
fn position(x0: f32, spacing: f32, i: usize, j: usize) -> f32 {
    (i as f32 + j as f32) * spacing + x0
}

/// The positions of samples `i..i + 16` of a row, lane `j` at [`position`]`(i, j)`.
#[inline(always)]
fn positions(x0: f32, spacing: f32, i: usize) -> F32x16 {
    F32x16::ramp(i as f32) * spacing + x0
}

/// A chunk's cells and local offsets: along axis 0 `cell0` and `local0`, along the other axes
/// the row's at `place`.
#[inline(always)]
fn lanes_at<const D: usize>(
    place: &Place,
    cell0: U32x16,
    local0: F32x16,
) -> (Tuple<U32x16, D>, Tuple<F32x16, D>) {
    (
        Tuple::from_fn(
            #[inline(always)]
            |a| if a == 0 { cell0 } else { U32x16::splat(place.cell[a] as u32) },
        ),
        Tuple::from_fn(
            #[inline(always)]
            |a| if a == 0 { local0 } else { F32x16::splat(place.local[a]) },
        ),
    )
}

/// The lanes of chunk `i` of a row at `place`: their cells (axis 0 varying) and local offsets.
#[inline(always)]
fn chunk<const D: usize>(
    (x0, spacing): ((i32, f32), f32),
    place: &Place,
    i: usize,
) -> (Tuple<U32x16, D>, Tuple<F32x16, D>) {
    let q = positions(x0.1, spacing, i);
    let fl = q.floor();
    lanes_at(place, U32x16::splat(x0.0 as u32) + fl.to_i32(), q - fl)
}

/// A band rendered point by point: the per-point search on each chunk.
struct PointBand<'a, const D: usize, const N: usize, const K: usize>(Band<'a>);

impl<const D: usize, const N: usize, const K: usize> LaneKernel for PointBand<'_, D, N, K> {
    type Output = ();
    #[inline(always)]
    fn run(self) {
        let band = self.0;
        let n = band.row_len::<K>();
        let lat = band.noise.lattice::<F32x16, D>(U32x16::splat);
        let rows = band.distances.chunks_mut(n * K).zip(band.ids.chunks_mut(n * K));
        for (place, (distances, ids)) in band.rows.iter().zip(rows) {
            for i in (0..n).step_by(LANES) {
                let (c, l) = chunk::<D>((band.x0, band.spacing), place, band.first + i);
                let found = nearest_ids::<F32x16, D, N, K>(band.noise.plan(), &lat, c, l);
                store(found, (i, (n - i).min(LANES), false), distances, ids);
            }
        }
    }
}

/// A band rendered from tables, chunk by chunk, each chunk in one cell; rows in the same cells
/// along the other axes share one table's feature points.
struct TableBand<'a, const D: usize, const N: usize, const K: usize>(Band<'a>);

impl<const D: usize, const N: usize, const K: usize> LaneKernel for TableBand<'_, D, N, K>
where
    Shape<D, K>: Home,
{
    type Output = ();
    #[inline(always)]
    fn run(self) {
        let band = self.0;
        if D < 2 || D > 3 {
            unreachable!("rows have tables in 2D and 3D");
        }
        debug_assert_eq!(band.first, 0, "rows rendered from tables are whole");
        let plan = band.noise.plan();
        let lat = band.noise.lattice::<F32x16, D>(U32x16::splat);
        let n = band.row_len::<K>();
        // The row's first and last cells along axis 0: its first and last chunks' cells.
        let ends = match (band.chunks.first(), band.chunks.last()) {
            (Some(first), Some(last)) => (first.cell, last.cell),
            _ => unreachable!("a row has samples"),
        };
        let mut table = Table::<D, N>::new(plan.exact_radius, plan.ring_offsets::<D>(), ends);
        let mut hashed: Option<[i32; 4]> = None;
        // The row's chunks that the exact search is unsure of (the first so many).
        let none = Unsure {
            chunk: 0,
            best: [Candidate::new(F32x16::zero(), U32x16::splat(0)); K],
            lanes: M32x16::splat(false),
        };
        let mut deferred = vec![none; if Self::DEFERS_RING { band.chunks.len() } else { 0 }];
        // The candidates each chunk of the row visits ([`Table::contenders`]).
        let mut among = vec![0; if Table::<D, N>::PRUNES { band.chunks.len() } else { 0 }];
        let rows = band.distances.chunks_mut(n * K).zip(band.ids.chunks_mut(n * K));
        for (place, (distances, ids)) in band.rows.iter().zip(rows) {
            if hashed != Some(place.cell) {
                table.hash(plan, &lat, place.cell);
                hashed = Some(place.cell);
            }
            table.measure(plan.metric, place.local, Self::DEFERS_RING);
            // The metric chosen once per row: each chunk's candidates, exactness test and
            // distances then take their constants from outside the loop.
            plan.metric.chosen(
                #[inline(always)]
                |metric| {
                    let mut pending = 0;
                    let base = table.base_row();
                    let bound = RowBound::<D>::new(plan, metric, lat.jitter, place.local);
                    // Every chunk's candidates chosen before any chunk is searched. Chosen in
                    // the chunk loop, each chunk's search waited on its bound, its tests and
                    // then its candidates' loads, and the chunks hardly overlapped: 3D F1 and F2
                    // renders took 12% and 7% longer so (AVX2), with 4% fewer instructions.
                    if Table::<D, N>::PRUNES {
                        for (among, part) in among.iter_mut().zip(band.chunks) {
                            *among = Table::<D, N>::contenders::<K>(
                                &base,
                                metric,
                                table.cell_at(part.cell),
                                part.span,
                            );
                        }
                    }
                    for (chunk, part) in band.chunks.iter().enumerate() {
                        let visits = if Table::<D, N>::PRUNES { among[chunk] } else { 0 };
                        let (best, lanes) =
                            table.base_nearest::<K>(metric, &bound, (part.cell, part.local0), visits, &base);
                        let best = match lanes {
                            Some(lanes) if !Self::DEFERS_RING => F32x16::lazy_select(
                                lanes,
                                #[inline(always)]
                                || {
                                    table.ring_all(
                                        metric,
                                        (table.cell_at(part.cell), place.local),
                                        part.local0,
                                        best,
                                    )
                                },
                                best,
                            ),
                            Some(lanes) if lanes.any() => {
                                deferred[pending] = Unsure { chunk, best, lanes };
                                pending += 1;
                                best
                            }
                            _ => best,
                        };
                        store(distances_ids(metric, &best), (part.start, part.len, true), distances, ids);
                    }
                    // The exact search's ring for the chunks that need it, after the row's
                    // chunks: a call in their loop made every chunk keep its values on the
                    // stack (no vector register survives a call; 2D F1 took 36% more
                    // instructions so).
                    for u in &deferred[..pending] {
                        let part = &band.chunks[u.chunk];
                        let best = table.settled::<K>(metric, part, u.best, u.lanes);
                        store(distances_ids(metric, &best), (part.start, part.len, false), distances, ids);
                    }
                },
            );
        }
    }
}

impl<const D: usize, const N: usize, const K: usize> TableBand<'_, D, N, K> {
    /// Whether the chunks that the exact search is unsure of search its ring after the row's
    /// other chunks, skipping the ring cells out of their lanes' reach ([`Table::settled`]), or
    /// in the chunk loop, every ring cell ([`Table::ring_all`]). For F3 and F4 nearly every
    /// 3D chunk at jitter 1 needs the ring, and skipping most of its 98 cells made 3D F4 take
    /// a third of the instructions. F1 and F2 need it in few chunks (about one in 600 in 3D F1
    /// at jitter 1), and the deferred search's bookkeeping made the 2D F1 chunk loop longer
    /// (193 instructions against 184, AVX2). Rows that defer measure the key shares of the
    /// table's ring lines too ([`Table::measure`]); the others compute a ring cell's share
    /// where they insert it ([`Table::ring_rest`]): in 3D, measuring the ring's 16 lines
    /// (beside the base block's 9) for every row took a sixth of an exact F1 render's
    /// instructions.
    const DEFERS_RING: bool = K >= 3;
}

/// A row's part of the bound that proves a chunk's `K` best final
/// ([`unsure`](crate::basis::unsure)): its samples' shares along the axes but the first, the same
/// for the whole row, made once per row. (Made per chunk, with the plan's radii loaded there, the
/// exact search's test took a 2D F1 chunk from 149 instructions to 220; 189 so, AVX2.)
#[derive(Clone, Copy)]
struct RowBound<const D: usize> {
    /// Whether the exact search looks beyond the base block ([`Plan::searches_ring`]).
    searches_ring: bool,
    /// How far points keep from their cells' borders ([`border_margin`]).
    h: F32x16,
    /// The base block's radius.
    r: f32,
    /// The row's shares along each axis (axis 0's unused).
    shares: [OutsideShares<F32x16>; D],
}

impl<const D: usize> RowBound<D> {
    /// The bound's part for the row at `local` along the other axes, in the chosen `metric`.
    #[inline(always)]
    fn new(plan: &Plan, metric: Metric, jitter: F32x16, local: [f32; 4]) -> Self {
        let (h, r) = (border_margin(jitter), plan.base_radius as f32);
        let shares = array(
            #[inline(always)]
            |a| OutsideShares::at(metric, h, F32x16::splat(local[a]), r),
        );
        RowBound { searches_ring: plan.searches_ring(), h, r, shares }
    }

    /// The lanes of the row's chunk at `local0` along axis 0 whose `K` best `best` the exact
    /// search must settle: [`unsure`](crate::basis::unsure)'s, bit for bit.
    #[inline(always)]
    fn unsure<const K: usize>(
        &self,
        metric: Metric,
        local0: F32x16,
        best: &[Candidate<F32x16>; K],
    ) -> Option<M32x16> {
        unsure_of(
            self.searches_ring,
            best,
            #[inline(always)]
            || {
                let shares: Tuple<OutsideShares<F32x16>, D> = Tuple::from_fn(
                    #[inline(always)]
                    |a| {
                        if a == 0 {
                            OutsideShares::at(metric, self.h, local0, self.r)
                        } else {
                            self.shares[a]
                        }
                    },
                );
                outside_key_of(metric, shares)
            },
        )
    }
}

/// A run of up to 16 samples of a row in one cell along axis 0, as [`row_chunks`] cuts rows.
#[derive(Clone, Copy, Debug)]
pub(crate) struct CellChunk {
    /// The first sample's index in the row.
    start: usize,
    /// How many samples (lanes past the cell repeat lane 0, so they cost no extra search).
    len: usize,
    /// The samples' cell along axis 0.
    cell: u32,
    /// The lanes' local offsets along axis 0.
    local0: F32x16,
    /// The least and the greatest of them.
    span: (f32, f32),
}

/// The chunks of a row of `n` samples along axis 0, each in one cell (the same for every row
/// of a region): each lane has the cell and local offset [`chunk`] gives it; the cells and
/// counts are found from the first lane with scalar arithmetic (positions grow along a row).
pub(crate) fn row_chunks(x0: (i32, f32), spacing: f32, n: usize) -> Vec<CellChunk> {
    let mut chunks = Vec::new();
    let mut i = 0;
    while i < n {
        let at = |j: usize| position(x0.1, spacing, i, j);
        let floor = at(0).floor();
        let next = floor + 1.0;
        // The first lane in the next cell: estimated, then made exact.
        let mut m = (((next - x0.1) / spacing).ceil() - i as f32).clamp(1.0, LANES as f32) as usize;
        while m > 1 && at(m - 1) >= next {
            m -= 1;
        }
        while m < LANES && at(m) < next {
            m += 1;
        }
        let q = positions(x0.1, spacing, i);
        let local0 = F32x16::select(q.lt(F32x16::splat(next)), q - floor, F32x16::splat(at(0) - floor));
        let cell = (x0.0 as u32).wrapping_add(<f32 as Real>::to_i32(floor).0);
        let len = m.min(n - i);
        let span =
            local0.0.iter().fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), &x| (lo.min(x), hi.max(x)));
        chunks.push(CellChunk { start: i, len, cell, local0, span });
        i += len;
    }
    chunks
}

/// Writes the first `m` lanes of `found` as samples `i..i + m`; for F1 with `ahead`, all 16
/// where the row has room: the lanes past `m` are then written again by a later chunk of the
/// row, and a chunk shorter than a vector is stored as whole vectors too.
#[inline(always)]
fn store<const K: usize>(
    found: [(F32x16, U32x16); K],
    (i, m, ahead): (usize, usize, bool),
    d: &mut [MaybeUninit<f32>],
    id: &mut [MaybeUninit<u32>],
) {
    if K == 1 {
        // The chunk taken apart in each branch, not once before them: taken apart before,
        // its four vectors went to the stack on every chunk, for the cold branch (a 2D F1
        // chunk ran 170 instructions so, 163 this way; AVX2).
        if m == LANES || (ahead && i + LANES <= d.len()) {
            let (dist, cell_id) = found[0];
            // A whole vector: stored from its registers. (Copied lane by lane, as a part is,
            // it went through the stack first: 8 more instructions a chunk in 2D F1.) F2 and
            // above write their lanes one by one, and write only the first `m`.
            let d: &mut [MaybeUninit<f32>; LANES] =
                (&mut d[i..i + LANES]).try_into().expect("a lane's worth");
            *d = dist.0.map(MaybeUninit::new);
            let id: &mut [MaybeUninit<u32>; LANES] =
                (&mut id[i..i + LANES]).try_into().expect("a lane's worth");
            *id = cell_id.0.map(MaybeUninit::new);
        } else {
            let (dist, cell_id) = found[0];
            store_part(&dist, &cell_id, i..i + m, d, id);
        }
        return;
    }
    // Interleaved: sample after sample, its K values in a row. A whole vector's samples are
    // a run of known length: no write checks its bounds (they took 26 instructions a sample
    // for F2, a quarter of a 3D F2 render).
    let (start, end) = (i * K, if m == LANES { (i + LANES) * K } else { (i + m) * K });
    let (d, id) = (&mut d[start..end], &mut id[start..end]);
    for (k, (dist, cell_id)) in found.iter().enumerate() {
        let samples = d.chunks_exact_mut(K).zip(id.chunks_exact_mut(K));
        for ((d, id), (&x, &c)) in samples.zip(dist.0.iter().zip(&cell_id.0)) {
            d[k].write(x);
            id[k].write(c);
        }
    }
}

/// Writes the first lanes of an F1 chunk as `samples`, where [`store`] cannot write them all:
/// out of line, so that the chunk loop keeps its whole vectors in registers.
#[cold]
#[inline(never)]
fn store_part(
    dist: &F32x16,
    cell_id: &U32x16,
    samples: std::ops::Range<usize>,
    d: &mut [MaybeUninit<f32>],
    id: &mut [MaybeUninit<u32>],
) {
    put(&mut d[samples.clone()], &dist.0);
    put(&mut id[samples], &cell_id.0);
}

/// Writes `v` into `out`, as far as the shorter goes.
#[inline(always)]
fn put<T: Copy>(out: &mut [MaybeUninit<T>], v: &[T]) {
    for (o, &x) in out.iter_mut().zip(v) {
        o.write(x);
    }
}

/// The feature points of every cell a row's chunks can draw on, for the rows in one cell along
/// the other axes: along axis 0 from `radius` cells before the row's first cell to `radius`
/// after its last, one line for each offset of the other axes within `radius` (the base block,
/// and the exact search's ring where it has one), and the base block's points and ids gathered
/// per cell; for the row being rendered, each entry's share of the key along the other axes.
struct Table<const D: usize, const N: usize> {
    /// How far the table reaches from a chunk's cell along every axis: the base block's
    /// radius, or the exact search's where it looks further.
    radius: i32,
    /// The row's first axis-0 cell.
    first: u32,
    /// Entries per line (a multiple of 16).
    width: usize,
    /// The other axes' offsets of each line (axis 0's entry is `-radius`), computed once: the
    /// divisions that find them took a tenth of an exact 3D render when redone per row. The
    /// lines within the base block along the other axes come first: every row needs their key
    /// shares, and only the exact search's ring reads the others'.
    line_offsets: Vec<[i32; D]>,
    /// How many lines lie within the base block along the other axes.
    base_lines: usize,
    /// Each line's index, for lines numbered by their offsets (axis 1 fastest, from `-radius`).
    line_at: Vec<usize>,
    /// Jittered offsets: line `m`, axis `a`, entry `e` at `(m * D + a) * width + e`.
    offsets: Vec<f32>,
    /// Cell ids: line `m`, entry `e` at `m * width + e`.
    ids: Vec<u32>,
    /// The key's share along the other axes ([`Metric::rest_key`]) of each entry, for the
    /// row being rendered: line `m`, entry `e` at `m * width + e`.
    rest: Vec<f32>,
    /// Per candidate, the index of its axis-0 offset for a chunk in the row's first cell.
    offset_at: [usize; N],
    /// Per candidate, the index of its id and key share for a chunk in the row's first cell.
    id_at: [usize; N],
    /// The exact search's ring, in its order: where each cell's entries lie for a chunk in the
    /// row's first cell (empty where the search has no ring).
    ring: Vec<RingCell<D>>,
    /// Per cell of the row (from its first), the base block's candidates in block order: where
    /// each feature point lies along axis 0 from the cell ([`placed_along`]). A record per cell,
    /// so that a chunk finds its candidates with one bounds check, not one per candidate.
    placed: Vec<[f32; N]>,
    /// Per cell of the row, the base block's candidates' ids.
    cell_ids: Vec<[u32; N]>,
    /// Per cell of the row, the base block's candidates' key shares along the other axes
    /// ([`Table::rest`]'s entries), for the row being rendered, where chunks do not read them
    /// from the lines ([`Table::BY_LINE`]; empty there).
    cell_rest: Vec<[f32; N]>,
}

impl<const D: usize, const N: usize> Table<D, N> {
    /// Whether chunks read the base block's key shares from the table's lines
    /// ([`Table::base_row`]) rather than from records gathered per cell and row
    /// ([`Table::cell_rest`]): where LLVM writes a chunk's candidates out (the 9 of 2D),
    /// reading the lines saves the gather, and costs a bounds check per chunk. In 3D
    /// it keeps the 27 in a loop, where the lines cost a division and a check per candidate:
    /// the 3D F1 kernel ran 1155 instructions a chunk with them (AVX2), 786 with records; 2D F1
    /// 216 with the lines, 238 with records.
    const BY_LINE: bool = N <= 9;

    /// Whether chunks visit only the base block's candidates that can be among their `K`
    /// nearest points ([`Table::contenders`]): in 3D, where the 27 ran in a loop of 18
    /// instructions a candidate (AVX2, F1), and the F1 kernel went from 770 instructions a
    /// chunk to 550; a whole 3D F2 render took 17% fewer. (In 2D the 9 are written out one
    /// after the other; not tried there.)
    const PRUNES: bool = LANES < N && N <= 2 * LANES;

    /// An empty table reaching `radius` cells around chunks whose cells along axis 0 run from
    /// `first` to `last`, with the exact search's `ring` (within `radius`).
    #[inline(always)]
    fn new(radius: u32, ring: impl Iterator<Item = [i32; D]>, (first, last): (u32, u32)) -> Self {
        let radius = (radius as i32).max(block_radius(D, N));
        let offsets = const { block_offsets::<D, N>() };
        let cells = last.wrapping_sub(first) as usize + 1;
        let entries = cells + 2 * radius as usize;
        let width = entries.div_ceil(LANES) * LANES;
        let span = 2 * radius as usize + 1;
        let lines = span.pow(D as u32 - 1);
        let mut table = Table {
            radius,
            first,
            width,
            line_offsets: Vec::new(),
            base_lines: 0,
            line_at: vec![0; lines],
            offsets: vec![0.0; lines * D * width],
            ids: vec![0; lines * width],
            rest: vec![0.0; lines * width],
            offset_at: [0; N],
            id_at: [0; N],
            ring: Vec::new(),
            placed: vec![[0.0; N]; cells],
            cell_ids: vec![[0; N]; cells],
            cell_rest: vec![[0.0; N]; if Self::BY_LINE { 0 } else { cells }],
        };
        let base = block_radius(D, N);
        let beyond = |o: &[i32; D]| o[1..].iter().any(|c| c.abs() > base);
        let mut numbered: Vec<(usize, [i32; D])> =
            (0..lines).map(|m| (m, block_offset::<D>(m * span, radius))).collect();
        numbered.sort_by_key(|(_, o)| beyond(o));
        for (line, &(m, o)) in numbered.iter().enumerate() {
            table.line_at[m] = line;
            table.line_offsets.push(o);
            table.base_lines += usize::from(!beyond(&o));
        }
        for (n, o) in offsets.iter().enumerate() {
            (table.offset_at[n], table.id_at[n]) = table.at(o);
        }
        table.ring = ring
            .map(|o| {
                let (offset_at, id_at) = table.at(&o);
                RingCell { offset_at, id_at, centre: o.map(|c| half_past(c as f32)) }
            })
            .collect();
        table
    }

    /// Where the cell at offset `o` from a chunk in the row's first cell is: the index of its
    /// axis-0 offset, and of its id and key share.
    fn at(&self, o: &[i32; D]) -> (usize, usize) {
        let w = 2 * self.radius as usize + 1;
        let line = self.line_at[(1..D).rev().fold(0, |acc, a| acc * w + (o[a] + self.radius) as usize)];
        let x = (o[0] + self.radius) as usize;
        (line * D * self.width + x, line * self.width + x)
    }

    /// Fills the table with the feature points for rows in `cell` along the other axes.
    #[inline(always)]
    fn hash(&mut self, plan: &Plan, lat: &Lattice<F32x16, D>, cell: [i32; 4]) {
        let base = self.first.wrapping_sub(self.radius as u32);
        let width = self.width;
        let lane = U32x16(array(
            #[inline(always)]
            |i| i as u32,
        ));
        for (m, o) in self.line_offsets.iter().enumerate() {
            for e in (0..width).step_by(LANES) {
                let x = U32x16::splat(base.wrapping_add(e as u32)) + lane;
                let c: Tuple<U32x16, D> = Tuple::from_fn(
                    #[inline(always)]
                    |a| if a == 0 { x } else { U32x16::splat((cell[a] as u32).wrapping_add(o[a] as u32)) },
                );
                let (_, j, id) = cell_point(plan, lat, c);
                for a in 0..D {
                    let at = (m * D + a) * width + e;
                    self.offsets[at..at + LANES].copy_from_slice(&j.0[a].0);
                }
                self.ids[m * width + e..m * width + e + LANES].copy_from_slice(&id.0);
            }
        }
        let centres = const { block_centres::<D, N>() };
        gather(&mut self.placed, &self.offsets, &self.offset_at, |n, o| placed_along(o, centres[n][0]));
        gather_lines::<_, D, N>(&mut self.cell_ids, &self.ids, &self.id_at);
    }

    /// Computes the entries' key shares along the other axes for the row at `local` there, in
    /// the base block's lines and, with `ring`, in the others too ([`Table::line_offsets`]):
    /// the same deltas, by the same operations, as the per-point search's. Each line's offsets
    /// are sliced once per axis and read in runs of 16: indexed per run, with bounds checks
    /// and reloads of the slices from the stack, a run took 76 instructions in 3D (AVX2), 21
    /// so, and 3D F1 rows spent a sixth of their instructions here.
    #[inline(always)]
    fn measure(&mut self, metric: Metric, local: [f32; 4], ring: bool) {
        let width = self.width;
        let lines = if ring { self.line_offsets.len() } else { self.base_lines };
        let lines_offsets = self.offsets.chunks_exact(D * width);
        for ((o, jittered), shares) in
            self.line_offsets[..lines].iter().zip(lines_offsets).zip(self.rest.chunks_exact_mut(width))
        {
            // Each axis' offsets along the line in runs of 16, and the line's cell centre on it.
            let mut runs: [_; D] =
                std::array::from_fn(|a| jittered[a * width..(a + 1) * width].chunks_exact(LANES));
            let centres: [F32x16; D] = array(
                #[inline(always)]
                |a| half_past(F32x16::splat(o[a] as f32)),
            );
            for share in shares.chunks_exact_mut(LANES) {
                let v = rest_share::<F32x16, D>(
                    metric,
                    local,
                    #[inline(always)]
                    |a| {
                        let run = runs[a].next().expect("as many runs along each axis as of shares");
                        (F32x16(run.try_into().expect("a lane's worth")), centres[a])
                    },
                );
                share.copy_from_slice(&v.0);
            }
        }
        self.gather_rest();
    }

    /// Gathers the row's key shares into [`Table::cell_rest`], where chunks read them so.
    #[inline(always)]
    fn gather_rest(&mut self) {
        if !Self::BY_LINE {
            gather_lines::<_, D, N>(&mut self.cell_rest, &self.rest, &self.id_at);
        }
    }

    /// What the row being rendered reads of the base block, per cell of the row, sliced once
    /// per row so that a chunk's reads take one bounds check ([`BaseRow`]).
    ///
    /// Where chunks read the key shares along the other axes from the table's lines
    /// ([`Table::BY_LINE`]), the candidates of a line of the block (`w` of them, the block's
    /// width along axis 0) are consecutive entries of one line of the table, and line `l` of
    /// the view starts at the entry of candidate `l * w` for a chunk in the row's first cell,
    /// with as many entries as the row's cells reach (its cells and `w - 1` more). A check per
    /// line and record took 34 of a 2D F1 chunk's 205 instructions (AVX2).
    #[inline(always)]
    fn base_row(&self) -> BaseRow<'_, N> {
        let w = const { block_width(D, N) };
        const { assert!(!Self::BY_LINE || N / block_width(D, N) <= BASE_LINES, "the base block fits") };
        let cells = self.placed.len();
        BaseRow {
            placed: &self.placed,
            ids: &self.cell_ids[..cells],
            records: if Self::BY_LINE { &[] } else { &self.cell_rest[..cells] },
            lines: array(
                #[inline(always)]
                |l| {
                    if !Self::BY_LINE || l >= N / w {
                        return &[][..];
                    }
                    let first = self.id_at[l * w];
                    &self.rest[first..first + cells + w - 1]
                },
            ),
        }
    }

    /// The base block's key shares for a chunk in cell `at` of the row, as it reads them from
    /// the row's view `row` ([`Table::base_row`]): the runs of its lines that hold them
    /// (candidate `n`'s share is entry `n % w` of run `n / w`), or the cell's record, the
    /// other empty or zero ([`Table::BY_LINE`]).
    #[inline(always)]
    fn shares<'a>(row: &BaseRow<'a, N>, at: usize) -> ([&'a [f32]; BASE_LINES], &'a [f32; N]) {
        let w = const { block_width(D, N) };
        let runs = array(
            #[inline(always)]
            |l| if Self::BY_LINE && l < N / w { &row.lines[l][at..at + w] } else { &[][..] },
        );
        (runs, if Self::BY_LINE { const { &[0.0; N] } } else { &row.records[at] })
    }

    /// Base-block candidate `n`'s share, from [`Table::shares`].
    #[inline(always)]
    fn share((lines, record): &([&[f32]; BASE_LINES], &[f32; N]), n: usize) -> f32 {
        let w = const { block_width(D, N) };
        if Self::BY_LINE { lines[n / w][n % w] } else { record[n] }
    }

    /// The key of a feature point that lies at `placed` along axis 0 from the cell of lanes at
    /// `local0` ([`placed_along`]), whose key share along the other axes is `rest`.
    #[inline(always)]
    fn key(metric: Metric, placed: f32, rest: f32, local0: F32x16) -> F32x16 {
        let d0 = delta_from(F32x16::splat(placed), local0);
        metric.key_with_rest(d0, F32x16::splat(rest))
    }

    /// The candidate with [`Table::key`] and cell id `id`.
    #[inline(always)]
    fn candidate(metric: Metric, placed: f32, rest: f32, id: u32, local0: F32x16) -> Candidate<F32x16> {
        Candidate::new(Self::key(metric, placed, rest, local0), U32x16::splat(id))
    }

    /// The base block's candidates that can be among the `K` nearest to a lane of a chunk in
    /// cell `at` of the row whose lanes lie in `span` along axis 0, read from the row's view
    /// `row` ([`Table::base_row`]), as bits (candidate `n` at bit `n`; all of them with the
    /// Minkowski metric), where [`Table::PRUNES`]: every candidate left out has, in every lane,
    /// a larger key than `K` of those kept.
    ///
    /// Every metric's key but Minkowski's (whose power is not monotone to the last bit) grows
    /// with the size of the delta along axis 0 in floating point, so a candidate's key is at
    /// most its key at the largest delta ([`delta_sizes`]) and at least its key at the
    /// smallest. Of the own cell and the cells that share a face with it ([`bounding`]), the
    /// `K` whose largest keys are least bound the `K`-th nearest key in every lane (for `K = 1`
    /// the own cell alone, which is cheaper and nearly as tight): a candidate whose least key
    /// exceeds that bound is not among the `K` nearest in any lane, and those `K` are kept. In
    /// 3D that keeps about 7, 8, 11 and 14 of the 27 for F1 to F4 for a chunk that spans its
    /// cell (a simulation at jitter 1), and fewer for shorter chunks.
    #[inline(always)]
    fn contenders<const K: usize>(row: &BaseRow<'_, N>, metric: Metric, at: usize, span: (f32, f32)) -> u32 {
        if let Metric::Minkowski(_) = metric {
            return u32::MAX >> (32 - N);
        }
        let (placed, rest) = (&row.placed[at], &row.records[at]);
        let bound = if K == 1 {
            Self::largest_key(metric, placed[N / 2], rest[N / 2], span)
        } else {
            let (cells, count) = const { bounding::<D, N>() };
            let mut least = [f32::INFINITY; K];
            for &n in &cells[..count] {
                insert(&mut least, Self::largest_key(metric, placed[n], rest[n], span));
            }
            least[K - 1]
        };
        let most = F32x16::splat(bound);
        // Two vectors of candidates, the second overlapping the first.
        let bits = |from| Self::contending(metric, (placed, rest), from, span, most);
        bits(0) | bits(N - LANES) << (N - LANES)
    }

    /// The key at the largest delta along axis 0 from samples in `span` of a point at `placed`
    /// there ([`placed_along`]) whose key share along the other axes is `rest`: at least its
    /// key at every sample there ([`Table::contenders`]).
    #[inline(always)]
    fn largest_key(metric: Metric, placed: f32, rest: f32, span: (f32, f32)) -> f32 {
        let (_, largest) = delta_sizes(placed, span);
        metric.key_with_rest(largest, rest)
    }

    /// The key at the smallest delta along axis 0 from samples in `span` of a point at
    /// `placed` there whose key share along the other axes is `rest`: at most its key at every
    /// sample there ([`Table::ring_inserted`]).
    #[inline(always)]
    fn least_key(metric: Metric, placed: f32, rest: f32, span: (f32, f32)) -> f32 {
        let (least, _) = delta_sizes(placed, span);
        metric.key_with_rest(least, rest)
    }

    /// `best` with the exact search's ring inserted for a chunk in cell `at` of the row whose
    /// lanes lie at `local0`, between `span.0` and `span.1`, along axis 0: in the lanes
    /// `unsure`, every ring cell's candidate inserted in ring order, with the per-point
    /// search's bits ([`settle`](crate::basis::settle), which skips the cells whose boxes lie
    /// beyond a lane's `K`-th key), from the table's points. A ring cell whose
    /// least key over the span ([`Table::least_key`]) exceeds the largest `K`-th key of those
    /// lanes is skipped: the `K`-th key only falls as candidates go in, and [`insert`] leaves
    /// the best as they are for a candidate whose key is above it, so every unsure lane gets
    /// the same bits. (Unsure lanes hold no NaN key. With the Minkowski metric, whose key is
    /// not monotone in the delta to the last bit, none is skipped.)
    #[inline(always)]
    fn ring_inserted<const K: usize>(
        &self,
        metric: Metric,
        at: usize,
        (local0, span): (F32x16, (f32, f32)),
        mut best: [Candidate<F32x16>; K],
        unsure: M32x16,
    ) -> [Candidate<F32x16>; K] {
        let worst = F32x16::select(unsure, best[K - 1].key, F32x16::splat(f32::NEG_INFINITY));
        let worst = worst.0.iter().fold(f32::NEG_INFINITY, |a, &b| a.max(b));
        let skips = !matches!(metric, Metric::Minkowski(_));
        for cell in &self.ring {
            let (placed, id) = self.ring_point(at, cell);
            let rest = self.measured_rest(at, cell);
            if skips && Self::least_key(metric, placed, rest, span) > worst {
                continue;
            }
            insert(&mut best, Self::candidate(metric, placed, rest, id, local0));
        }
        best
    }

    /// `best` with every cell of the exact search's ring inserted in ring order, for a chunk in
    /// cell `at` of the row at `local` along the other axes, whose lanes lie at `local0` along
    /// axis 0: the per-point search's ring ([`settle`](crate::basis::settle)), all of it, with
    /// the table's points, each cell's key share along the other axes computed here
    /// ([`Table::ring_rest`]), not read from the table.
    #[inline(always)]
    fn ring_all<const K: usize>(
        &self,
        metric: Metric,
        (at, local): (usize, [f32; 4]),
        local0: F32x16,
        mut best: [Candidate<F32x16>; K],
    ) -> [Candidate<F32x16>; K] {
        for cell in &self.ring {
            let (placed, id) = self.ring_point(at, cell);
            let rest = self.ring_rest(metric, (at, local), cell);
            insert(&mut best, Self::candidate(metric, placed, rest, id, local0));
        }
        best
    }

    /// Ring cell `cell`'s key share along the other axes for a chunk in cell `at` of the row at
    /// `local` there, computed from its jittered offsets as [`Table::measure`]
    /// computes it, with the same bits, where rows do not measure the ring's lines.
    #[inline(always)]
    fn ring_rest(&self, metric: Metric, (at, local): (usize, [f32; 4]), cell: &RingCell<D>) -> f32 {
        rest_share::<f32, D>(
            metric,
            local,
            #[inline(always)]
            |a| (self.offsets[at + cell.offset_at + a * self.width], cell.centre[a]),
        )
    }

    /// Ring cell `cell`'s point along axis 0 from a chunk in cell `at` of the row
    /// ([`placed_along`]) and its id.
    #[inline(always)]
    fn ring_point(&self, at: usize, cell: &RingCell<D>) -> (f32, u32) {
        let placed = placed_along(self.offsets[at + cell.offset_at], cell.centre[0]);
        (placed, self.ids[at + cell.id_at])
    }

    /// Ring cell `cell`'s key share along the other axes for a chunk in cell `at` of the row
    /// as [`Table::measure`] measured it where it measured the ring's lines.
    #[inline(always)]
    fn measured_rest(&self, at: usize, cell: &RingCell<D>) -> f32 {
        self.rest[at + cell.id_at]
    }

    /// Of base-block candidates `from..from + 16` of a cell, whose points along axis 0 and key
    /// shares are `placed` and `rest`, as bits, those whose keys at samples in `span` along
    /// axis 0 can be as small as `most` ([`Table::contenders`]).
    #[inline(always)]
    fn contending(
        metric: Metric,
        (placed, rest): (&[f32; N], &[f32; N]),
        from: usize,
        (lo, hi): (f32, f32),
        most: F32x16,
    ) -> u32 {
        let lanes = |v: &[f32; N]| F32x16(v[from..from + LANES].try_into().expect("a lane's worth"));
        let (p, r) = (lanes(placed), lanes(rest));
        let (smallest, _) = delta_sizes(p, (lo, hi));
        let least = metric.key_with_rest(smallest, r);
        // `!(least > most)`: a NaN bound leaves its candidate in.
        (!least.gt(most)).bits()
    }

    /// The index of the row's cell `cell` along axis 0, from its first.
    #[inline(always)]
    fn cell_at(&self, cell: u32) -> usize {
        cell.wrapping_sub(self.first) as usize
    }

    /// The `K` nearest of the base block to the chunk of samples at `local0` along axis 0 in the
    /// row's cell `cell` there (the other axes are the row's: its key shares and `bound`), with the
    /// table's points as candidates (where [`Table::PRUNES`], those in `among`, its
    /// [`Table::contenders`]; `among` is unused elsewhere), and the lanes whose result the exact
    /// search must settle ([`unsure`](crate::basis::unsure); `None` where it has no ring): the
    /// per-point search's result where no lane is unsure, and [`Table::ring_all`] (F1, F2) or
    /// [`Table::settled`] (F3, F4, after the row's other chunks) makes it so where some are.
    /// `metric` is the plan's, [chosen](Metric::chosen) by the caller once per row, `bound` the
    /// row's part of the exact search's test ([`RowBound`]) and `row` the row's view of the base
    /// block ([`Table::base_row`]).
    #[inline(always)]
    fn base_nearest<const K: usize>(
        &self,
        metric: Metric,
        bound: &RowBound<D>,
        (cell, local0): (u32, F32x16),
        among: u32,
        row: &BaseRow<'_, N>,
    ) -> ([Candidate<F32x16>; K], Option<M32x16>) {
        let at = self.cell_at(cell);
        let (placed, ids, rest) = (&row.placed[at], &row.ids[at], Self::shares(row, at));
        // Along axis 0 the delta varies by lane; the other axes' share of the key is the row's.
        let best: [Candidate<F32x16>; K] = if Self::PRUNES && Selection::<N, K>::STREAMS {
            Selection::<N, K>::streamed_among(
                among,
                #[inline(always)]
                |n| Self::candidate(metric, placed[n], Self::share(&rest, n), ids[n], local0),
            )
        } else if Selection::<N, K>::STREAMS {
            // Each candidate made where the network takes it: the best few stay in registers.
            Selection::<N, K>::streamed(
                #[inline(always)]
                |n| Self::candidate(metric, placed[n], Self::share(&rest, n), ids[n], local0),
            )
        } else {
            Selection::<N, K>::apply(Tuple::from_fn(
                #[inline(always)]
                |n| Self::candidate(metric, placed[n], Self::share(&rest, n), ids[n], local0),
            ))
        };
        (best, bound.unsure(metric, local0, &best))
    }

    /// The `K` nearest to the lanes of chunk `part` of the row, from the base block's `best`
    /// ([`Table::base_nearest`]): in the lanes `unsure`, with the exact search's ring
    /// ([`Table::ring_inserted`]), searched out of line. Inlined into the chunk loop, whose
    /// every step carries the `K` best, the ring made LLVM's release build of the crate several
    /// times slower.
    #[inline(always)]
    fn settled<const K: usize>(
        &self,
        metric: Metric,
        part: &CellChunk,
        best: [Candidate<F32x16>; K],
        unsure: M32x16,
    ) -> [Candidate<F32x16>; K]
    where
        Shape<D, K>: Home,
    {
        let at = self.cell_at(part.cell);
        let ring = RingSearch { table: self, metric, at, local0: part.local0, span: part.span, best, unsure };
        let wide = F32x16::out_of_line::<Shape<D, K>, _>(ring);
        F32x16::lazy_select(
            unsure,
            #[inline(always)]
            || wide,
            best,
        )
    }
}

/// A chunk of a row whose result the exact search must settle: its index in the row's chunks,
/// the base block's `K` best, and the lanes not yet sure of them.
#[derive(Clone, Copy)]
struct Unsure<const K: usize> {
    chunk: usize,
    best: [Candidate<F32x16>; K],
    lanes: M32x16,
}

/// A [`Table`]'s base block as the chunks of the row being rendered read it
/// ([`Table::base_row`]): its records and lines, per cell of the row (from its first), all
/// cut to the row's cells, so that one bounds check covers a chunk's reads of all of them.
struct BaseRow<'a, const N: usize> {
    /// [`Table::placed`].
    placed: &'a [[f32; N]],
    /// [`Table::cell_ids`].
    ids: &'a [[u32; N]],
    /// [`Table::cell_rest`] (empty where [`Table::BY_LINE`]).
    records: &'a [[f32; N]],
    /// The base block's lines of [`Table::rest`], where [`Table::BY_LINE`] (empty elsewhere):
    /// line `l`, cell `at` of the row, candidate `l * w + i` at entry `at + i`.
    lines: [&'a [f32]; BASE_LINES],
}

/// Where a cell of the exact search's ring lies in a [`Table`] for a chunk in the row's first
/// cell (the next cell's entries follow).
struct RingCell<const D: usize> {
    /// The index of its axis-0 offset (its other axes' follow, `width` entries apart).
    offset_at: usize,
    /// The index of its id and key share.
    id_at: usize,
    /// Its centre along each axis from the chunk's cell ([`half_past`] of its offset).
    centre: [f32; D],
}

/// A chunk's search of the exact ring, as [`Table::settled`] hands it to
/// [`Real::out_of_line`]: [`Table::ring_inserted`]'s arguments.
struct RingSearch<'a, const D: usize, const N: usize, const K: usize> {
    table: &'a Table<D, N>,
    metric: Metric,
    at: usize,
    local0: F32x16,
    span: (f32, f32),
    best: [Candidate<F32x16>; K],
    unsure: M32x16,
}

impl<const D: usize, const N: usize, const K: usize> LaneKernel for RingSearch<'_, D, N, K> {
    type Output = [Candidate<F32x16>; K];
    #[inline(always)]
    fn run(self) -> Self::Output {
        // The metric chosen here again: the caller's constant does not reach a call.
        self.metric.chosen(
            #[inline(always)]
            |metric| {
                self.table.ring_inserted(metric, self.at, (self.local0, self.span), self.best, self.unsure)
            },
        )
    }
}

/// The key share along the other axes ([`Metric::rest_key`]) of a feature point whose jittered
/// offset and cell centre along axis `a` are `point(a)` (asked once for each of axes 1.., in
/// order), from a row at `local` there: the one expression by which [`Table::measure`] fills a
/// table's lines and [`Table::ring_rest`] computes a ring cell's share, so that their bits agree
/// (`D` at least 2).
#[inline(always)]
fn rest_share<R: Real, const D: usize>(
    metric: Metric,
    local: [f32; 4],
    mut point: impl FnMut(usize) -> (R, R),
) -> R {
    let d: Tuple<R, D> = Tuple::from_fn(
        #[inline(always)]
        |a| {
            if a == 0 {
                return R::zero();
            }
            let (jittered, centre) = point(a);
            delta_along(jittered, centre, R::splat(local[a]))
        },
    );
    metric.rest_key(d)
}

/// The least and the greatest size, as computed, of the delta along axis 0 ([`delta_from`])
/// from samples between `lo` and `hi` to a point at `p`: `p - x` rounds monotonically in `x`,
/// so it lies between `p - hi` and `p - lo`, and its size between these (0 where they
/// straddle it) and the larger of theirs.
#[inline(always)]
fn delta_sizes<R: Real>(p: R, (lo, hi): (f32, f32)) -> (R, R) {
    let (after, before) = (delta_from(p, R::splat(hi)), delta_from(p, R::splat(lo)));
    (after.max(-before).max(R::zero()), (-after).max(before))
}

/// The base block's own cell and the cells that share a face with it, by index in block
/// order, and how many there are: where [`Table::contenders`] bounds the `K`-th nearest key.
const fn bounding<const D: usize, const N: usize>() -> ([usize; 9], usize) {
    let offsets = block_offsets::<D, N>();
    let mut cells = [0; 9];
    let (mut n, mut count) = (0, 0);
    while n < N && count < cells.len() {
        let (mut a, mut size) = (0, 0);
        while a < D {
            size += offsets[n][a].unsigned_abs();
            a += 1;
        }
        if size <= 1 {
            cells[count] = n;
            count += 1;
        }
        n += 1;
    }
    (cells, count)
}

/// The most lines along axis 0 a base block has where chunks read them ([`Table::BY_LINE`]:
/// 2D, radius 1).
const BASE_LINES: usize = 3;

/// Fills the per-cell records `records` from the table array `entries`, where candidate `n`'s
/// entry for the row's first cell is at `at[n]` (and the next cell's at the next index), each
/// value `v` as `f(n, v)`: candidate by candidate, so that each reads one run of `entries`.
fn gather<T: Copy, U, const N: usize>(
    records: &mut [[U; N]],
    entries: &[T],
    at: &[usize; N],
    f: impl Fn(usize, T) -> U,
) {
    let cells = records.len();
    for (n, &start) in at.iter().enumerate() {
        for (record, &v) in records.iter_mut().zip(&entries[start..start + cells]) {
            record[n] = f(n, v);
        }
    }
}

/// [`gather`] without a change of values, line by line: the base block's candidates lie in
/// lines of consecutive entries (as wide as the block along axis 0), so each record takes a
/// line's values in one copy, each line's entries sliced once for all the cells (a check per
/// copy took half the 12 instructions of each of a 3D record's 9 copies, AVX2).
#[inline(always)]
fn gather_lines<T: Copy, const D: usize, const N: usize>(
    records: &mut [[T; N]],
    entries: &[T],
    at: &[usize; N],
) {
    let w = const { block_width(D, N) };
    let cells = records.len();
    for line in 0..N / w {
        // The line's entries for every cell, sliced once: each cell's run starts one further.
        let start = at[line * w];
        let runs = entries[start..start + cells + w - 1].windows(w);
        for (record, run) in records.iter_mut().zip(runs) {
            record[line * w..(line + 1) * w].copy_from_slice(run);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::basis::unsure;

    #[test]
    fn scalar_and_lane_positions_agree_bit_for_bit() {
        for &(x0, spacing) in &[(0.0f32, 1.0 / 16.0), (0.37, 0.013), (0.999_999, 1.0 / 3.0), (0.5, 0.07)] {
            for i in [0usize, 1, 15, 16, 17, 1000, 65_521, (1 << 20) - 16] {
                let lanes = positions(x0, spacing, i);
                for j in 0..LANES {
                    assert_eq!(
                        lanes.0[j].to_bits(),
                        position(x0, spacing, i, j).to_bits(),
                        "{x0} {spacing} {i} {j}"
                    );
                }
            }
        }
    }

    #[test]
    fn records_gathered_line_by_line_are_the_records_gathered_one_by_one() {
        fn check<const D: usize, const N: usize>(radius: u32) {
            let table = Table::<D, N>::new(radius, std::iter::empty(), (5, 40));
            let entries: Vec<u32> = (0..table.ids.len() as u32).collect();
            let cells = table.cell_ids.len();
            let (mut lines, mut one_by_one) = (vec![[0; N]; cells], vec![[0; N]; cells]);
            gather_lines::<_, D, N>(&mut lines, &entries, &table.id_at);
            gather(&mut one_by_one, &entries, &table.id_at, |_, v| v);
            assert_eq!(lines, one_by_one, "{D}D, radius {radius}");
        }
        check::<2, 9>(1);
        check::<2, 9>(2);
        check::<3, 27>(1);
        check::<3, 27>(2);
    }

    #[test]
    fn base_block_shares_read_as_chunks_read_them_are_each_candidates_entry() {
        fn check<const D: usize, const N: usize>(radius: u32) {
            let mut table = Table::<D, N>::new(radius, std::iter::empty(), (5, 40));
            table.rest = (0..table.rest.len()).map(|e| e as f32).collect();
            table.gather_rest();
            let row = table.base_row();
            for at in 0..table.cell_ids.len() {
                let shares = Table::<D, N>::shares(&row, at);
                for n in 0..N {
                    let want = table.rest[table.id_at[n] + at];
                    assert_eq!(
                        Table::<D, N>::share(&shares, n),
                        want,
                        "{D}D, radius {radius}, cell {at}, candidate {n}"
                    );
                }
            }
        }
        check::<2, 9>(1);
        check::<2, 9>(2);
        check::<3, 27>(1);
        check::<3, 27>(2);
    }

    /// `Table::contenders::<K>` on random 3D cells: every candidate left out has a larger key
    /// than the `K`-th least in every lane; on average `kept` of the 27 are kept.
    fn check_contenders<const K: usize>(kept: std::ops::Range<f64>) {
        let mut rng = crate::oracle::Rng(11 + K as u64);
        let offsets = block_offsets::<3, 27>();
        for metric in [Metric::Euclidean, Metric::SquaredEuclidean, Metric::Manhattan, Metric::Chebyshev] {
            let (mut total, trials) = (0, 3000);
            for trial in 0..trials {
                let mut table = Table::<3, 27>::new(1, std::iter::empty(), (0, 0));
                // Whole-cell points and samples at jitter 0 (ties), jittered ones otherwise.
                let jitter = if trial % 4 == 0 { 0.0 } else { rng.unit() };
                let (y, z) = if trial % 8 == 0 { (0.0, 0.5) } else { (rng.unit(), rng.unit()) };
                for (n, o) in offsets.iter().enumerate() {
                    let p = o.map(|c| c as f32 + 0.5 + jitter * (rng.unit() - 0.5));
                    table.placed[0][n] = p[0];
                    table.cell_rest[0][n] = metric.rest_key::<f32, 3>(Tuple([0.0, p[1] - y, p[2] - z]));
                }
                let lo = if trial % 2 == 0 { 0.0 } else { rng.unit() };
                let hi = lo + (1.0 - lo) * if trial % 3 == 0 { 1.0 } else { rng.unit() };
                let lanes: Vec<f32> =
                    (0..LANES).map(|j| (lo + (hi - lo) * j as f32 / 15.0).min(hi)).chain([hi]).collect();
                let among = Table::<3, 27>::contenders::<K>(&table.base_row(), metric, 0, (lo, hi));
                total += among.count_ones();
                for &x in &lanes {
                    let key = |n: usize| {
                        metric.key_with_rest(delta_from(table.placed[0][n], x), table.cell_rest[0][n])
                    };
                    let mut keys: Vec<f32> = (0..27).map(key).collect();
                    keys.sort_by(f32::total_cmp);
                    for n in (0..27).filter(|&n| among & 1 << n == 0) {
                        assert!(
                            key(n) > keys[K - 1],
                            "{metric:?}, k = {K}: {n} left out at {x} in {lo}..{hi}"
                        );
                    }
                }
            }
            let mean = f64::from(total) / f64::from(trials);
            assert!(kept.contains(&mean), "{metric:?} keeps {mean} of 27 on average for k = {K}");
        }
        let table = Table::<3, 27>::new(1, std::iter::empty(), (0, 0));
        assert_eq!(
            Table::<3, 27>::contenders::<K>(&table.base_row(), Metric::Minkowski(3.0), 0, (0.0, 1.0)),
            (1 << 27) - 1,
            "all of them"
        );
    }

    #[test]
    fn candidates_left_out_are_beaten_by_k_others_in_every_lane() {
        // Not every candidate kept: about 7, 8, 11 and 14 of 27 at jitter 1 for a whole cell.
        check_contenders::<1>(1.0..12.0);
        check_contenders::<2>(2.0..14.0);
        check_contenders::<3>(3.0..17.0);
        check_contenders::<4>(4.0..20.0);
    }

    /// `Table::ring_inserted::<K>` and `Table::ring_all::<K>` on hashed 3D tables at jitter 1,
    /// every metric, from the base block's best (or worse ones) in the lanes the search is
    /// unsure of (or random ones): in those lanes, their results are every ring cell's
    /// candidate inserted in ring order, with the key shares the table measured.
    fn check_ring<const K: usize>() {
        let mut rng = crate::oracle::Rng(23 + K as u64);
        for metric in [
            Metric::Euclidean,
            Metric::SquaredEuclidean,
            Metric::Manhattan,
            Metric::Chebyshev,
            Metric::Minkowski(3.0),
        ] {
            let noise =
                crate::Cellular::default().dims(3).k(K).jitter(1.0).metric(metric).seed(rng.bits() as u32);
            let noise = noise.build().expect("valid settings");
            let plan = noise.plan();
            assert!(plan.ring_cells() > 0, "{metric:?}, k = {K}: a ring to search");
            let lat = noise.lattice::<F32x16, 3>(U32x16::splat);
            let (mut skipped, mut searched, mut changed) = (0, 0, 0);
            for trial in 0..300 {
                let cell = [rng.cell() % 1000, rng.cell() % 1000, rng.cell() % 1000, 0];
                let x = cell[0] as u32;
                let mut table = Table::<3, 27>::new(plan.exact_radius, plan.ring_offsets::<3>(), (x, x));
                table.hash(plan, &lat, cell);
                let (y, z) = (rng.unit(), rng.unit());
                table.measure(metric, [0.0, y, z, 0.0], true);
                let lo = if trial % 2 == 0 { 0.0 } else { rng.unit() };
                let hi = lo + (1.0 - lo) * if trial % 3 == 0 { 1.0 } else { rng.unit() };
                let local0 = F32x16(array(|j| (lo + (hi - lo) * j as f32 / 15.0).min(hi)));
                let record = (&table.placed[0], &table.cell_rest[0], &table.cell_ids[0]);
                let mut best = Selection::<27, K>::streamed(|n| {
                    Table::<3, 27>::candidate(metric, record.0[n], record.1[n], record.2[n], local0)
                });
                if trial % 3 == 1 {
                    // Worse best keys than the base block's, which the ring mostly improves on:
                    // some ring cells go in, others are skipped.
                    let scale = 0.5 + 2.0 * rng.unit();
                    best = array(|k| {
                        let key = F32x16(array(|j| scale * (k + 1) as f32 * (1.0 + j as f32 / 16.0)));
                        Candidate::new(key, U32x16::splat(u32::MAX - k as u32))
                    });
                }
                // The lanes the search itself is unsure of where it has some, random ones (or all)
                // otherwise.
                let local = Tuple([local0, F32x16::splat(y), F32x16::splat(z)]);
                let own = unsure::<F32x16, 3, K>(plan, metric, lat.jitter, local, &best).expect("a ring");
                let lanes = if trial % 4 == 0 { u32::MAX } else { rng.bits() as u32 | 1 };
                let random = F32x16(array(|j| (lanes >> j & 1) as f32)).gt(F32x16::splat(0.5));
                let unsure = if own.any() { own } else { random };
                let skipping = table.ring_inserted(metric, 0, (local0, (lo, hi)), best, unsure);
                let inline = table.ring_all(metric, (0, [0.0, y, z, 0.0]), local0, best);
                let mut all = best;
                for o in plan.ring_offsets::<3>() {
                    let (offset_at, id_at) = table.at(&o);
                    let placed = placed_along(table.offsets[offset_at], half_past(o[0] as f32));
                    let rest = table.rest[id_at];
                    insert(
                        &mut all,
                        Table::<3, 27>::candidate(metric, placed, rest, table.ids[id_at], local0),
                    );
                }
                for j in (0..LANES).filter(|&j| unsure.lane(j)) {
                    for k in 0..K {
                        let b = &all[k];
                        changed += usize::from(b.key.0[j].to_bits() != best[k].key.0[j].to_bits());
                        for (a, search) in [(&skipping[k], "skipping"), (&inline[k], "inline")] {
                            assert_eq!(
                                (a.key.0[j].to_bits(), a.tag.0[j]),
                                (b.key.0[j].to_bits(), b.tag.0[j]),
                                "{metric:?}, k = {K}, {search}: lane {j}, F{} in {lo}..{hi}",
                                k + 1
                            );
                        }
                    }
                }
                // How many cells the search can skip (none for Minkowski): the test must see some.
                let worst =
                    (0..LANES).filter(|&j| unsure.lane(j)).map(|j| best[K - 1].key.0[j]).fold(0.0, f32::max);
                let skips = if matches!(metric, Metric::Minkowski(_)) {
                    0
                } else {
                    table
                        .ring
                        .iter()
                        .filter(|c| {
                            let (placed, _) = table.ring_point(0, c);
                            let rest = table.measured_rest(0, c);
                            Table::<3, 27>::least_key(metric, placed, rest, (lo, hi)) > worst
                        })
                        .count()
                };
                skipped += skips;
                searched += table.ring.len() - skips;
            }
            // Cells were skipped (but with Minkowski) and searched, and the ring changed results.
            assert!(
                (skipped > 0 || matches!(metric, Metric::Minkowski(_))) && searched > 0 && changed > 0,
                "{metric:?}, k = {K}: {skipped} ring cells skipped, {searched} searched, {changed} results changed"
            );
        }
    }

    #[test]
    fn ring_cells_skipped_change_no_lane_that_searches_the_ring() {
        check_ring::<1>();
        check_ring::<2>();
        check_ring::<3>();
        check_ring::<4>();
    }

    #[test]
    fn exact_3d_renders_settle_unsure_chunks_with_the_per_point_bits() {
        // 3D F1 and F2 at jitter 1, whose rows compute the ring cells' key shares only where a
        // chunk searches the ring (`Table::ring_all`): a sample whose F_k exceeds the bound on
        // every point outside the base block (at jitter 1, 1 + its least distance to a face of
        // its cell) was unsure after the base block, and its chunk searched the ring.
        for k in 1..=2 {
            let noise = crate::Cellular::default().dims(3).k(k).jitter(1.0).seed(11).build().expect("valid");
            let region =
                crate::Region { origin: vec![3.3, -7.1, 2.05], size: vec![64, 32, 32], spacing: 1.0 / 16.0 };
            let field = noise.render(&region).expect("a region");
            let mut unsure = 0;
            for (i, found) in field.distances.chunks(k).enumerate() {
                let index = [i % 64, i / 64 % 32, i / (64 * 32)].map(|x| x as u32);
                let (cell, local) = noise.region_point(&region, &index).expect("in the region");
                let sample = noise.sample_split(&cell, &local);
                let bits = |d: &[f32]| d.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(found), bits(&sample.distances), "k = {k}, sample {index:?}");
                assert_eq!(&field.ids[i * k..i * k + k], &sample.ids[..], "k = {k}, sample {index:?}");
                let face = local.iter().map(|&l| l.min(1.0 - l)).fold(f32::INFINITY, f32::min);
                unsure += usize::from(found[k - 1] > 1.0 + face);
            }
            assert!(unsure > 0, "k = {k}: no sample needed the ring");
        }
    }

    #[test]
    fn cell_chunks_hold_the_samples_of_one_cell() {
        let place = Place { cell: [0, 3, -2, 0], local: [0.0, 0.25, 0.75, 0.0] };
        for &(x0, spacing) in &[((-3, 0.9f32), 1.0 / 16.0), ((7, 0.01), 0.011), ((0, 0.5), 0.062_5)] {
            let n = 300;
            let chunks = row_chunks(x0, spacing, n);
            let mut i = 0;
            for ch in &chunks {
                assert_eq!(ch.start, i, "chunks follow each other");
                let m = ch.len;
                let (pc, pl) = chunk::<2>((x0, spacing), &place, i);
                assert!((1..=LANES).contains(&m));
                for j in 0..LANES {
                    // Lanes in lane 0's cell are the per-point lanes; past the cell, lane 0 again.
                    let same = pc.0[0].0[j] == pc.0[0].0[0];
                    assert!(j >= m || same, "{i} {j}");
                    let k = if same { j } else { 0 };
                    assert_eq!(ch.cell, pc.0[0].0[k], "{i} {j}");
                    assert_eq!(ch.local0.0[j].to_bits(), pl.0[0].0[k].to_bits(), "{i} {j}");
                    // The other axes are the row's, as the per-point lanes lay a chunk out.
                    let (c, l) = lanes_at::<2>(&place, U32x16::splat(ch.cell), ch.local0);
                    assert_eq!((c.0[1].0[j], l.0[1].0[j]), (3, 0.25));
                }
                // The chunk ends where the cell does (or at 16 samples, or the row's end).
                if m < LANES && i + m < n {
                    assert_ne!(pc.0[0].0[m], pc.0[0].0[0], "{i} {m}");
                }
                i += m;
            }
            assert_eq!(i, n, "the chunks cover the row");
        }
    }
}
