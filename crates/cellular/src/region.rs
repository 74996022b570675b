//! Rendering a region row by row, each cell's feature point made once.
//!
//! Along a row of a region (axis 0 varies, the other axes are fixed) neighbouring samples
//! share their cells, and the per-point search hashes the same cells again and again. The row
//! renderer hashes every cell the row can reach once, 16 at a time, into a [`Table`]; then each
//! chunk of up to 16 samples in one cell reads its candidates from the table (one broadcast
//! each, shared by its lanes) instead of hashing them. Tables are made in 1D to 3D with AVX2 or
//! AVX-512, where they pay for their code.
//!
//! The table holds exactly what the per-point search computes for a cell ([`cell_point`]), and
//! a chunk builds each candidate's key from it by the same operations in the same order, then
//! runs the same search ([`select`]) over the same candidates in the same order, so every
//! sample gets the per-point path's bits, ties included. Rows with fewer than 16 samples per
//! cell (a spacing above 1/16 cell), whose chunks would leave lanes idle, take the per-point
//! path itself.

use std::mem::MaybeUninit;

use worley_shade::lanes::LANES;
use worley_shade::{F32x16, LaneKernel, Real, Tuple, U32x16, Uint, array, dispatch, dispatch_wide};

use crate::basis::{
    Candidate, Lattice, block_offset, block_radius, cell_point, delta_along, feature_at, half_past, nearest,
    select,
};
use crate::exact::Plan;
use crate::noise::Noise;

/// One row of a region: axis 0 varies, the other axes are fixed; the output slices hold its
/// `K` distances and ids per sample.
pub(crate) struct Row<'a> {
    pub(crate) noise: &'a Noise,
    /// Cell and local offset of the row's first sample along axis 0.
    pub(crate) x0: (i32, f32),
    /// Spacing between samples, in cells.
    pub(crate) spacing: f32,
    /// Cell of the row along the other axes.
    pub(crate) cell: [i32; 4],
    /// Local offset of the row along the other axes.
    pub(crate) local: [f32; 4],
    /// Where the row's distances go; every one is written.
    pub(crate) distances: &'a mut [MaybeUninit<f32>],
    /// Where the row's ids go; every one is written.
    pub(crate) ids: &'a mut [MaybeUninit<u32>],
}

/// Renders `row` with SIMD lanes on the widest instruction set the CPU has: from tables where
/// cells hold 16 samples or more (1D to 3D, with AVX2 or AVX-512), point by point otherwise.
pub(crate) fn run_row<const D: usize, const N: usize, const K: usize>(row: Row<'_>) {
    // Tables pay where a cell holds 16 samples or more: chunks fill their lanes. (In 4D, 27
    // lines of table per row buy less, and the per-point path serves.)
    let row = if D <= 3 && row.spacing * LANES as f32 <= 1.0 {
        match dispatch_wide(TableRow::<D, N, K>(row)) {
            Ok(()) => return,
            Err(TableRow(row)) => row,
        }
    } else {
        row
    };
    dispatch(PointRow::<D, N, K>(row));
}

/// The lanes of chunk `i` of a row: their cells (axis 0 varying) and local offsets.
#[inline(always)]
fn chunk<const D: usize>(row: &Row<'_>, i: usize) -> (Tuple<U32x16, D>, Tuple<F32x16, D>) {
    let q = F32x16::ramp(i as f32) * row.spacing + row.x0.1;
    let fl = q.floor();
    let cx = U32x16::splat(row.x0.0 as u32) + fl.to_i32();
    (
        Tuple::from_fn(
            #[inline(always)]
            |a| if a == 0 { cx } else { U32x16::splat(row.cell[a] as u32) },
        ),
        Tuple::from_fn(
            #[inline(always)]
            |a| if a == 0 { q - fl } else { F32x16::splat(row.local[a]) },
        ),
    )
}

/// A row rendered point by point: the per-point search on each chunk.
struct PointRow<'a, const D: usize, const N: usize, const K: usize>(Row<'a>);

impl<const D: usize, const N: usize, const K: usize> LaneKernel for PointRow<'_, D, N, K> {
    type Output = ();
    #[inline(always)]
    fn run(self) {
        let row = self.0;
        let lat = row.noise.lattice::<F32x16, D>(U32x16::splat);
        let n = row.distances.len() / K;
        for i in (0..n).step_by(LANES) {
            let (c, l) = chunk::<D>(&row, i);
            let f = nearest::<F32x16, D, N, K>(row.noise.plan(), &lat, c, l);
            let found: [(F32x16, U32x16); K] = array(
                #[inline(always)]
                |k| (f[k].distance, f[k].id),
            );
            store(&found, i, (n - i).min(LANES), row.distances, row.ids);
        }
    }
}

/// A row rendered from its table, chunk by chunk, each chunk in one cell.
struct TableRow<'a, const D: usize, const N: usize, const K: usize>(Row<'a>);

impl<const D: usize, const N: usize, const K: usize> LaneKernel for TableRow<'_, D, N, K> {
    type Output = ();
    #[inline(always)]
    fn run(self) {
        let row = self.0;
        if D > 3 {
            unreachable!("rows have tables in 1D to 3D");
        }
        let plan = row.noise.plan();
        let lat = row.noise.lattice::<F32x16, D>(U32x16::splat);
        let r0 = block_radius(D, N);
        let offsets: [[i32; D]; N] = array(
            #[inline(always)]
            |n| block_offset::<D>(n, r0),
        );
        let n = row.distances.len() / K;
        let table = Table::<D, N>::new(plan, &lat, row_cells(row.x0, row.spacing, n), row.cell, &offsets, r0);
        let mut i = 0;
        while i < n {
            // A chunk holds the next samples in the same cell as sample i (up to 16); the lanes
            // past it repeat lane 0, so they cost no extra search.
            let (mut c, mut l) = chunk::<D>(&row, i);
            let first = c.0[0].0[0];
            let m = c.0[0].0[..LANES.min(n - i)].iter().take_while(|&&x| x == first).count();
            for lane in m..LANES {
                (c.0[0].0[lane], l.0[0].0[lane]) = (first, l.0[0].0[0]);
            }
            let found = table.nearest::<K>(plan, &lat, c, l);
            store(&found, i, m, row.distances, row.ids);
            i += m;
        }
    }
}

/// Writes the first `m` lanes of `found` as samples `i..i + m`.
#[inline(always)]
fn store<const K: usize>(
    found: &[(F32x16, U32x16); K],
    i: usize,
    m: usize,
    d: &mut [MaybeUninit<f32>],
    id: &mut [MaybeUninit<u32>],
) {
    for lane in 0..m {
        for (k, (dist, cell_id)) in found.iter().enumerate() {
            d[(i + lane) * K + k].write(dist.0[lane]);
            id[(i + lane) * K + k].write(cell_id.0[lane]);
        }
    }
}

/// The cells along axis 0 of the first and last of the row's `n` samples.
/// (Computed as the lanes compute them.)
fn row_cells(x0: (i32, f32), spacing: f32, n: usize) -> (u32, u32) {
    let cell = |i: usize| {
        let start = i / LANES * LANES;
        let q = F32x16::ramp(start as f32) * spacing + x0.1;
        (x0.0 as u32).wrapping_add(<f32 as Real>::to_i32(q.0[i - start].floor()).0)
    };
    (cell(0), cell(n - 1))
}

/// The feature points of every cell a row's chunks can draw on: along axis 0 from `r0` cells
/// before the row's first cell to `r0` after its last, for each offset of the other axes
/// in the base block; and, per candidate of the base block, where it is in the table.
struct Table<const D: usize, const N: usize> {
    /// The row's first axis-0 cell.
    first: u32,
    /// Entries per line (a multiple of 16).
    width: usize,
    /// Jittered offsets: line `m`, axis `a`, entry `e` at `(m * D + a) * width + e`.
    offsets: Vec<f32>,
    /// Cell ids: line `m`, entry `e` at `m * width + e`.
    ids: Vec<u32>,
    /// Per candidate, the index of its axis-0 offset for a chunk in the row's first cell.
    offset_at: [usize; N],
    /// Per candidate, the index of its id for a chunk in the row's first cell.
    id_at: [usize; N],
    /// Per candidate, its cell offset plus one half, per axis, as the per-point search adds it.
    half: [Tuple<F32x16, D>; N],
}

impl<const D: usize, const N: usize> Table<D, N> {
    /// The table of a row whose samples' axis-0 cells run from `cells.0` to `cells.1`, whose
    /// other axes are in `cell`, with the base block `offsets` of radius `r0`.
    #[inline(always)]
    fn new(
        plan: &Plan,
        lat: &Lattice<F32x16, D>,
        (first, last): (u32, u32),
        cell: [i32; 4],
        offsets: &[[i32; D]; N],
        r0: i32,
    ) -> Self {
        let base = first.wrapping_sub(r0 as u32);
        let entries = last.wrapping_sub(first) as usize + 1 + 2 * r0 as usize;
        let width = entries.div_ceil(LANES) * LANES;
        let w = (2 * r0 + 1) as usize;
        let lines = w.pow(D as u32 - 1);
        let mut jittered = vec![0.0; lines * D * width];
        let mut ids = vec![0; lines * width];
        let lane = U32x16(array(
            #[inline(always)]
            |i| i as u32,
        ));
        for m in 0..lines {
            // The other axes' offsets of line m: block offset m * w has axis 0 at -r0.
            let o = block_offset::<D>(m * w, r0);
            for e in (0..width).step_by(LANES) {
                let x = U32x16::splat(base.wrapping_add(e as u32)) + lane;
                let c: Tuple<U32x16, D> = Tuple::from_fn(
                    #[inline(always)]
                    |a| if a == 0 { x } else { U32x16::splat((cell[a] as u32).wrapping_add(o[a] as u32)) },
                );
                let (_, j, id) = cell_point(plan, lat, c);
                for a in 0..D {
                    let at = (m * D + a) * width + e;
                    jittered[at..at + LANES].copy_from_slice(&j.0[a].0);
                }
                ids[m * width + e..m * width + e + LANES].copy_from_slice(&id.0);
            }
        }
        let line = |o: &[i32; D]| (1..D).rev().fold(0, |acc, a| acc * w + (o[a] + r0) as usize);
        Table {
            first,
            width,
            offsets: jittered,
            ids,
            offset_at: array(|n| line(&offsets[n]) * D * width + (offsets[n][0] + r0) as usize),
            id_at: array(|n| line(&offsets[n]) * width + (offsets[n][0] + r0) as usize),
            half: array(|n| {
                Tuple::from_fn(
                    #[inline(always)]
                    |a| half_past(F32x16::splat(offsets[n][a] as f32)),
                )
            }),
        }
    }

    /// The `K` nearest of the chunk of samples at `local` in cells `cell`, all in one cell:
    /// the per-point search's result, with the table's points as the base block's candidates.
    #[inline(always)]
    fn nearest<const K: usize>(
        &self,
        plan: &Plan,
        lat: &Lattice<F32x16, D>,
        cell: Tuple<U32x16, D>,
        local: Tuple<F32x16, D>,
    ) -> [(F32x16, U32x16); K] {
        let at = cell.0[0].0[0].wrapping_sub(self.first) as usize;
        let deltas: [Tuple<F32x16, D>; N] = array(
            #[inline(always)]
            |n| {
                let e = at + self.offset_at[n];
                Tuple::from_fn(
                    #[inline(always)]
                    |a| {
                        let i = e + a * self.width;
                        delta_along(F32x16::splat(self.offsets[i]), self.half[n].0[a], local.0[a])
                    },
                )
            },
        );
        let keys = plan.metric.keys(&deltas);
        let cands: Tuple<Candidate<F32x16>, N> = Tuple::from_fn(
            #[inline(always)]
            |n| {
                let i = at + self.id_at[n];
                Candidate::new(keys[n], U32x16::splat(self.ids[i]))
            },
        );
        let best = select::<F32x16, D, N, K>(
            plan,
            lat.jitter,
            local,
            cands,
            #[inline(always)]
            |o| {
                let (key, f) = feature_at(plan, lat, cell, local, o);
                Candidate::new(key, f.id)
            },
        );
        array(
            #[inline(always)]
            |k| (plan.metric.distance(best[k].key), best[k].tag),
        )
    }
}
