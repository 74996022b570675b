//! The friendly API: a validated configuration, per-point samples, and region rendering on
//! all cores with SIMD lanes.

#[cfg(feature = "render")]
use std::mem::MaybeUninit;
use std::num::Wrapping;

#[cfg(feature = "render")]
use rayon::prelude::*;
use worley_shade::{Real, Tuple, W32};

use crate::basis::{Lattice, nearest};
use crate::exact::{Plan, Search};
use crate::hash::seed_offset;
use crate::metric::Metric;
#[cfg(feature = "render")]
use crate::region::{Band, Place, from_tables, row_chunks, run_band};

/// Rows per task of [`Noise::render_into`]: enough for rows in one cell to share their
/// feature points, few enough to keep both cores busy on small regions.
#[cfg(feature = "render")]
const BAND_ROWS: usize = 16;

/// Samples per task of [`Noise::render_into`] along a row longer than this that renders point by
/// point: a 1D region's one row, say, which would otherwise be one task, on one core. A multiple
/// of the lanes, so that every segment but a row's last fills all of its chunks.
#[cfg(feature = "render")]
const SEGMENT: usize = 2048;

/// An invalid configuration or input.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CellularError {
    /// Dimensions other than 1 to 4.
    #[error("dimensions must be 1, 2, 3 or 4, not {0}")]
    Dims(usize),
    /// `k` outside 1 to 4.
    #[error("k (how many nearest points) must be 1 to 4, not {0}")]
    K(usize),
    /// Jitter not in `[0, 1]`.
    #[error("jitter must be a number from 0 to 1, not {0}")]
    Jitter(f32),
    /// A Minkowski exponent that is not a finite number of at least 1.
    #[error("the Minkowski exponent must be a finite number of at least 1, not {0}")]
    Exponent(f32),
    /// A period of the wrong length or size.
    #[error(
        "the period needs one value per dimension ({dims}), each from 1 to 1048576 cells; got {period:?}"
    )]
    Period {
        /// Number of dimensions.
        dims: usize,
        /// What was given.
        period: Vec<u32>,
    },
    /// A point or region with the wrong number of coordinates.
    #[error("expected {expected} coordinates, got {got}")]
    Arity {
        /// Number of dimensions.
        expected: usize,
        /// What was given.
        got: usize,
    },
    /// A coordinate that is NaN, infinite or beyond the lattice (|x| >= 2^31 cells).
    #[error("coordinate {0} is not a finite number within 2^31 cells of the origin")]
    Coordinate(f64),
    /// A spacing that is not a positive finite number.
    #[error("the spacing between samples must be a positive finite number, not {0}")]
    Spacing(f64),
    /// A region with no samples or too many.
    #[error("a region must have 1 to 2^31 samples; {size:?} has {count}")]
    Size {
        /// Samples per axis.
        size: Vec<u32>,
        /// Their product.
        count: u128,
    },
}

/// A cellular texture's settings, with defaults; [`Cellular::build`] checks them.
#[derive(Clone, Debug, PartialEq)]
pub struct Cellular {
    /// Number of dimensions, 1 to 4.
    pub dims: usize,
    /// How many nearest points (F1..Fk), 1 to 4.
    pub k: usize,
    /// How far points stray from the cell centres, 0 to 1.
    pub jitter: f32,
    /// Picks one of 2^32 patterns.
    pub seed: u32,
    /// What "nearest" means.
    pub metric: Metric,
    /// The paper's 3^d search or the exact one.
    pub search: Search,
    /// Period in cells per axis, for a tileable texture.
    pub period: Option<Vec<u32>>,
}

impl Default for Cellular {
    fn default() -> Self {
        Cellular {
            dims: 2,
            k: 2,
            jitter: 1.0,
            seed: 0,
            metric: Metric::Euclidean,
            search: Search::Exact,
            period: None,
        }
    }
}

impl Cellular {
    /// Sets the number of dimensions.
    #[must_use]
    pub fn dims(mut self, dims: usize) -> Self {
        self.dims = dims;
        self
    }
    /// Sets how many nearest points are found.
    #[must_use]
    pub fn k(mut self, k: usize) -> Self {
        self.k = k;
        self
    }
    /// Sets the jitter.
    #[must_use]
    pub fn jitter(mut self, jitter: f32) -> Self {
        self.jitter = jitter;
        self
    }
    /// Sets the seed.
    #[must_use]
    pub fn seed(mut self, seed: u32) -> Self {
        self.seed = seed;
        self
    }
    /// Sets the metric.
    #[must_use]
    pub fn metric(mut self, metric: Metric) -> Self {
        self.metric = metric;
        self
    }
    /// Sets the search.
    #[must_use]
    pub fn search(mut self, search: Search) -> Self {
        self.search = search;
        self
    }
    /// Makes the lattice periodic with `period` cells per axis.
    #[must_use]
    pub fn period(mut self, period: &[u32]) -> Self {
        self.period = Some(period.to_vec());
        self
    }

    /// Checks the settings and prepares the search.
    pub fn build(&self) -> Result<Noise, CellularError> {
        if !(1..=4).contains(&self.dims) {
            return Err(CellularError::Dims(self.dims));
        }
        if !(1..=4).contains(&self.k) {
            return Err(CellularError::K(self.k));
        }
        if !(0.0..=1.0).contains(&self.jitter) {
            return Err(CellularError::Jitter(self.jitter));
        }
        if let Metric::Minkowski(p) = self.metric {
            if !(p.is_finite() && p >= 1.0) {
                return Err(CellularError::Exponent(p));
            }
        }
        if let Some(p) = &self.period {
            if p.len() != self.dims || p.iter().any(|&c| c == 0 || c > 1 << 20) {
                return Err(CellularError::Period { dims: self.dims, period: p.clone() });
            }
        }
        let plan = Plan::new(self.dims, self.k, self.metric, self.search, self.period.is_some(), self.jitter);
        let seed = seed_offset::<W32, 4>(Wrapping(self.seed)).0.map(
            #[inline(always)]
            |w| w.0,
        );
        Ok(Noise { config: self.clone(), plan, seed })
    }
}

/// A checked configuration, ready to sample (and, with the `render` feature, to render).
#[derive(Clone, Debug)]
pub struct Noise {
    config: Cellular,
    plan: Plan,
    seed: [u32; 4],
}

/// The nearest feature points to one sample, nearest first.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    /// F1..Fk.
    pub distances: Vec<f32>,
    /// Feature point minus sample, per point.
    pub deltas: Vec<Vec<f32>>,
    /// Gradient of each F_i with respect to the sample position.
    pub gradients: Vec<Vec<f32>>,
    /// Cell coordinates of each point.
    pub cells: Vec<Vec<i32>>,
    /// 32-bit id of each point's cell.
    pub ids: Vec<u32>,
    /// Cellnoise (three values in `[0, 1)`) of each point's cell.
    pub cellnoise: Vec<[f32; 3]>,
}

/// A box of samples: `size[a]` samples along axis `a`, `spacing` apart, the first at `origin`.
#[cfg(feature = "render")]
#[derive(Clone, Debug, PartialEq)]
pub struct Region {
    /// The first sample, in cells.
    pub origin: Vec<f64>,
    /// Samples per axis.
    pub size: Vec<u32>,
    /// Distance between neighbouring samples, in cells.
    pub spacing: f64,
}

#[cfg(feature = "render")]
impl Region {
    /// A 2D image of `size[0]` x `size[1]` samples.
    #[must_use]
    pub fn image(origin: [f64; 2], size: [u32; 2], spacing: f64) -> Self {
        Region { origin: origin.to_vec(), size: size.to_vec(), spacing }
    }
}

/// What [`Noise::render`] returns: per sample (first axis fastest), the `k` distances and ids.
#[cfg(feature = "render")]
#[derive(Clone, Debug, PartialEq)]
pub struct Field {
    /// Samples per axis.
    pub size: Vec<u32>,
    /// Points per sample.
    pub k: usize,
    /// F1..Fk of every sample.
    pub distances: Vec<f32>,
    /// Cell ids of the k points of every sample.
    pub ids: Vec<u32>,
}

/// Calls `$f::<D, N, K>($args)` for the run-time dimension and k (N: the base block's cells).
macro_rules! by_shape_impl {
    ($dims:expr, $k:expr, $f:ident($($a:expr),*)) => {
        match ($dims, $k) {
            (1, 1) => $f::<1, 3, 1>($($a),*),
            (1, 2) => $f::<1, 3, 2>($($a),*),
            (1, 3) => $f::<1, 3, 3>($($a),*),
            (1, _) => $f::<1, 5, 4>($($a),*),
            (2, 1) => $f::<2, 9, 1>($($a),*),
            (2, 2) => $f::<2, 9, 2>($($a),*),
            (2, 3) => $f::<2, 9, 3>($($a),*),
            (2, _) => $f::<2, 9, 4>($($a),*),
            (3, 1) => $f::<3, 27, 1>($($a),*),
            (3, 2) => $f::<3, 27, 2>($($a),*),
            (3, 3) => $f::<3, 27, 3>($($a),*),
            (3, _) => $f::<3, 27, 4>($($a),*),
            (_, 1) => $f::<4, 81, 1>($($a),*),
            (_, 2) => $f::<4, 81, 2>($($a),*),
            (_, 3) => $f::<4, 81, 3>($($a),*),
            (_, _) => $f::<4, 81, 4>($($a),*),
        }
    };
}
pub(crate) use by_shape_impl as by_shape;

fn sample_one<const D: usize, const N: usize, const K: usize>(
    noise: &Noise,
    cell: &[i32],
    local: &[f32],
) -> Sample {
    let lat = noise.lattice::<f32, D>(Wrapping);
    let c: Tuple<W32, D> = Tuple::from_fn(
        #[inline(always)]
        |i| Wrapping(cell[i] as u32),
    );
    let l: Tuple<f32, D> = Tuple::from_fn(
        #[inline(always)]
        |i| local[i],
    );
    let f = nearest::<f32, D, N, K>(&noise.plan, &lat, c, l);
    Sample {
        distances: f
            .iter()
            .map(
                #[inline(always)]
                |x| x.distance,
            )
            .collect(),
        deltas: f
            .iter()
            .map(
                #[inline(always)]
                |x| x.delta.0.to_vec(),
            )
            .collect(),
        gradients: f
            .iter()
            .map(
                #[inline(always)]
                |x| x.gradient(noise.config.metric).0.to_vec(),
            )
            .collect(),
        cells: f
            .iter()
            .map(
                #[inline(always)]
                |x| {
                    x.cell
                        .0
                        .iter()
                        .map(
                            #[inline(always)]
                            |w| w.0 as i32,
                        )
                        .collect()
                },
            )
            .collect(),
        ids: f
            .iter()
            .map(
                #[inline(always)]
                |x| x.id.0,
            )
            .collect(),
        cellnoise: f
            .iter()
            .map(
                #[inline(always)]
                |x| x.cellnoise().0,
            )
            .collect(),
    }
}

impl Noise {
    /// The settings.
    #[must_use]
    pub fn config(&self) -> &Cellular {
        &self.config
    }
    /// The search plan (metric, base and exact radii, the ring's cells).
    #[must_use]
    pub fn plan(&self) -> &Plan {
        &self.plan
    }

    /// The lattice parameters for executor `R`, with `u` making its integer constants.
    pub(crate) fn lattice<R: Real, const D: usize>(&self, u: impl Fn(u32) -> R::U) -> Lattice<R, D> {
        let period = self.config.period.clone().unwrap_or_else(|| vec![1; D]);
        Lattice {
            jitter: R::splat(self.config.jitter),
            seed: Tuple::from_fn(
                #[inline(always)]
                |i| u(self.seed[i]),
            ),
            period: Tuple::from_fn(
                #[inline(always)]
                |i| R::splat(period[i] as f32),
            ),
            motion: None,
        }
    }

    /// The seed's per-axis cell offsets (for recorded programs that take them as uniforms).
    #[must_use]
    pub fn seed_offsets(&self) -> [u32; 4] {
        self.seed
    }

    /// The sample at position `p` (in cells, one coordinate per dimension).
    pub fn sample(&self, p: &[f64]) -> Result<Sample, CellularError> {
        self.check_arity(p.len())?;
        let mut cell = Vec::with_capacity(p.len());
        let mut local = Vec::with_capacity(p.len());
        for &x in p {
            let (c, l) = split_coordinate(x)?;
            cell.push(c);
            local.push(l.min(1.0 - f32::EPSILON / 2.0));
        }
        Ok(self.sample_split(&cell, &local))
    }

    /// The sample at local offset `local` (each in `[0, 1)`) in the cell `cell`: the exact
    /// per-point path every renderer agrees with.
    ///
    /// # Panics
    /// If either slice does not have one value per dimension.
    #[must_use]
    pub fn sample_split(&self, cell: &[i32], local: &[f32]) -> Sample {
        assert!(cell.len() == self.config.dims && local.len() == self.config.dims, "one value per dimension");
        by_shape!(self.config.dims, self.config.k, sample_one(self, cell, local))
    }

    fn check_arity(&self, n: usize) -> Result<(), CellularError> {
        if n == self.config.dims {
            Ok(())
        } else {
            Err(CellularError::Arity { expected: self.config.dims, got: n })
        }
    }
}

/// Region rendering, with the crate's `render` feature (on by default).
#[cfg(feature = "render")]
impl Noise {
    /// `region` checked, and its origin split per axis into cell and local offset, from which
    /// [`axis_point`] places each sample.
    fn region_axes(&self, region: &Region) -> Result<Vec<(i32, f32)>, CellularError> {
        self.check_arity(region.origin.len())?;
        self.check_arity(region.size.len())?;
        if !(region.spacing.is_finite() && region.spacing > 0.0) {
            return Err(CellularError::Spacing(region.spacing));
        }
        let count: u128 = region
            .size
            .iter()
            .map(
                #[inline(always)]
                |&s| s as u128,
            )
            .product();
        if count == 0 || count > 1 << 31 {
            return Err(CellularError::Size { size: region.size.clone(), count });
        }
        region.origin.iter().map(|&x| split_coordinate(x)).collect()
    }

    /// The cell and local offset of region sample `index` (see [`Noise::render`]).
    pub fn region_point(
        &self,
        region: &Region,
        index: &[u32],
    ) -> Result<(Vec<i32>, Vec<f32>), CellularError> {
        let axes = self.region_axes(region)?;
        let sp = region.spacing as f32;
        Ok(axes.iter().zip(index).map(|(&axis, &i)| axis_point(axis, i, sp)).unzip())
    }

    /// F1..Fk and cell ids at every sample of `region`, on all cores with SIMD lanes: in 2D and
    /// 3D, at enough samples a cell, each cell's feature point made once for the rows that
    /// share it, and point by point otherwise (see the crate's `region` module). Sample
    /// `i` is exactly [`Noise::sample_split`] at [`Noise::region_point`]`(region, i)`, whatever
    /// the thread count.
    pub fn render(&self, region: &Region) -> Result<Field, CellularError> {
        let mut field = Field { size: Vec::new(), k: self.config.k, distances: Vec::new(), ids: Vec::new() };
        self.render_into(region, &mut field)?;
        Ok(field)
    }

    /// [`Noise::render`] into `field`, reusing its buffers: for frame after frame of an
    /// animation, with no allocation (and no page faults on fresh memory) once they are big
    /// enough. On an error `field` is left as it was.
    pub fn render_into(&self, region: &Region, field: &mut Field) -> Result<(), CellularError> {
        let axes = self.region_axes(region)?;
        let k = self.config.k;
        let row = region.size[0] as usize;
        let rows = region.size[1..].iter().map(|&s| s as usize).product::<usize>();
        let total = row * rows * k;
        let (distances, ids) = (&mut field.distances, &mut field.ids);
        distances.clear();
        ids.clear();
        distances.reserve(total);
        ids.reserve(total);
        let sp = region.spacing as f32;
        let places: Vec<Place> = (0..rows)
            .map(|r| {
                let mut rest = r;
                let mut place = Place { cell: [0; 4], local: [0.0; 4] };
                for (a, (&axis, &n)) in
                    axes.iter().zip(&region.size).enumerate().take(self.config.dims).skip(1)
                {
                    let i = (rest % n as usize) as u32;
                    rest /= n as usize;
                    (place.cell[a], place.local[a]) = axis_point(axis, i, sp);
                }
                place
            })
            .collect();
        // Rows that render from tables are all cut into the same chunks along axis 0. Bands of
        // rows write the buffers in parallel (no serial zeroing first); rows of a band that share
        // their cells share their feature points. Each band is a task of its own: left to split
        // adaptively, rayon ran up to a quarter of the bands as one task, which the other core
        // could not share, and a core idled for about a tenth of a two-thread render. Rows
        // rendered point by point share nothing, and long ones are cut into segments, a task
        // each.
        let dims = self.config.dims;
        let tables = from_tables(dims, k, sp);
        let chunks = if tables { row_chunks(axes[0], sp, row) } else { Vec::new() };
        let render = |first: usize,
                      rows: &[Place],
                      distances: &mut [MaybeUninit<f32>],
                      ids: &mut [MaybeUninit<u32>]| {
            let band =
                Band { noise: self, x0: axes[0], first, spacing: sp, rows, chunks: &chunks, distances, ids };
            by_shape!(dims, k, run_band(band))
        };
        let (out_d, out_id) =
            (&mut distances.spare_capacity_mut()[..total], &mut ids.spare_capacity_mut()[..total]);
        if !tables && row > SEGMENT {
            let (line, segment) = (row * k, SEGMENT * k);
            out_d.par_chunks_mut(line).zip(out_id.par_chunks_mut(line)).zip(&places).for_each(
                |((d, id), place)| {
                    d.par_chunks_mut(segment)
                        .zip(id.par_chunks_mut(segment))
                        .enumerate()
                        .with_max_len(1)
                        .for_each(|(s, (d, id))| render(s * SEGMENT, std::slice::from_ref(place), d, id))
                },
            );
        } else {
            let band = row * k * BAND_ROWS;
            out_d
                .par_chunks_mut(band)
                .zip(out_id.par_chunks_mut(band))
                .zip(places.par_chunks(BAND_ROWS))
                .with_max_len(1)
                .for_each(|((d, id), rows)| render(0, rows, d, id));
        }
        // SAFETY: the chunks cover the first `total` elements of both buffers, and the row
        // renderer writes every element of its chunk (a panic there never reaches this line).
        unsafe {
            distances.set_len(total);
            ids.set_len(total);
        }
        field.size.clone_from(&region.size);
        field.k = k;
        Ok(())
    }
}

/// Splits a coordinate into its cell and the local offset in it, checking it is finite and
/// within the lattice.
fn split_coordinate(x: f64) -> Result<(i32, f32), CellularError> {
    let f = x.floor();
    if !f.is_finite() || f.abs() >= 2_147_483_648.0 {
        return Err(CellularError::Coordinate(x));
    }
    Ok((f as i32, (x - f) as f32))
}

/// Sample `i` along an axis whose origin is `(cell, local)`: `q = local + i * spacing` in f32,
/// then split by floor, exactly as the lanes of [`Noise::render`] compute it.
#[cfg(feature = "render")]
fn axis_point((c0, f0): (i32, f32), i: u32, spacing: f32) -> (i32, f32) {
    let q = f0 + i as f32 * spacing;
    let fl = q.floor();
    ((c0 as u32).wrapping_add(<f32 as Real>::to_i32(fl).0) as i32, q - fl)
}
