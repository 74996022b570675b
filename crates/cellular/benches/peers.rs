//! Our cellular noise against three peer crates — `simdnoise` 3.1.6, `noise` 0.9 (noise-rs) and
//! `fastnoise-lite` 1.1.1 — on the same sample grids, every sample `1/16` cell from the next:
//!
//! - `2d_f1_1024`, `2d_f2_1024`: 1024 x 1024 samples over 64 x 64 cells;
//! - `3d_f1_128`, `3d_f2_128`: 128^3 samples over 8^3 cells;
//! - `2d_f1_256`: 256 x 256 samples, for our scalar per-point path ([`Noise::sample_split`],
//!   which allocates a [`worley_cellular::Sample`] per point) beside our renderer and one peer.
//!
//! Lines in a group (criterion's function ids):
//!
//! - `worley_1_thread`, `worley_all_cores`: [`Noise::render`] with the paper's `3^d` search,
//!   on a one-thread rayon pool, or on a pool of every core, the whole measurement inside the
//!   pool (as a render loop on a pool's thread runs; see `on`);
//! - `worley_exact_1_thread`, `worley_exact_all_cores`: the same with [`Search::Exact`];
//! - `worley_into_1_thread`, `worley_into_all_cores`: the `3^d` render through
//!   [`Noise::render_into`], into the same buffers every time (how an animation renders);
//! - `worley_per_point_1_thread`: the `3^d` render of as many samples at eight times the
//!   spacing (two a cell), where the renderer's per-cell tables do not apply and every sample
//!   hashes its own cells (the per-point path, what a shader does);
//! - `simdnoise`: one `generate()` call for the whole block (it has no threads of its own);
//! - `noise_rs`, `fastnoise_lite`: one call per sample, on one thread;
//! - `noise_rs_all_cores`, `fastnoise_lite_all_cores`: the same, rows split with rayon, on the
//!   pool of every core as ours.
//!
//! The group `build` times [`Cellular::build`] in 2D, 3D and 4D for F4 with each search: what
//! a program that changes a setting (the jitter, say) pays before its next render.
//!
//! Every line reports time per call and, through [`Throughput::Elements`], samples per second.
//! Read ratios within a group: `peer time / worley time` (equally `worley thrpt / peer thrpt`) is
//! our speed-up on that workload, `worley_1_thread / worley_all_cores` is how we scale with
//! cores, and `worley_exact_* / worley_*` is what the exact search costs. Compare 1-thread lines
//! with 1-thread lines: `simdnoise`, `noise_rs` and `fastnoise_lite` are single-threaded.
//!
//! The libraries do comparable work, not identical work, so ratios are throughputs, not a check
//! of values:
//!
//! - F1 groups ask each for its nearest-point distance, Euclidean metric; F2 groups ask for
//!   F2 (simdnoise `cellular2` `Distance2`, fastnoise-lite `Distance2`). noise-rs has no F2 and
//!   sits those groups out. Our `k = 2` render returns F1 *and* F2 and both cell ids per sample;
//!   the peers return one float.
//! - simdnoise returns squared distances (no square root); noise-rs returns `2 d - 1` and
//!   fastnoise-lite `d - 1`; we return `d` and cell ids.
//! - Feature points: ours are uniform in their cells (jitter 1). simdnoise and fastnoise-lite
//!   put each on a circle or sphere about their cell's centre (radius 0.45 for simdnoise,
//!   0.437 in 2D and 0.396 in 3D for fastnoise-lite at jitter 1), and always search `3^d` cells,
//!   so their speed does not depend on jitter. noise-rs has fixed points (within 0.5 of the
//!   centre) and prunes its search to the cells that can be closer; it works in `f64`.
//! - Our render and simdnoise allocate their output on every call; the per-point peers (and our
//!   scalar line) fill one buffer allocated before timing. With glibc's default (dynamic) mmap
//!   threshold, whether a call's megabytes come from the heap or from fresh pages that fault in
//!   depends on the allocator's history, and the allocating lines vary by 2-3x from run to run
//!   (one run measured 2D F2 at 4 ns a sample, the next at 13). For figures that repeat, fix
//!   the threshold: `GLIBC_TUNABLES=glibc.malloc.mmap_threshold=268435456:glibc.malloc.trim_threshold=1073741824`
//!   (every call's output then comes from the heap, as `render_into`'s buffers do).
//!
//! Each line takes about 1 s of warm-up and 3 s of measurement (10 samples, flat sampling), so
//! the whole bench takes a few minutes even on two cores. Run it with
//! `cargo bench -p worley-cellular --bench peers`, or one group with `... -- 3d_f2_128`.

#![allow(missing_docs)] // criterion_group! makes an undocumented function.

use std::hint::black_box;
use std::time::Duration;

use criterion::measurement::WallTime;
use criterion::{
    Bencher, BenchmarkGroup, Criterion, SamplingMode, Throughput, criterion_group, criterion_main,
};
use fastnoise_lite::{CellularDistanceFunction, CellularReturnType, FastNoiseLite, NoiseType};
use noise::core::worley::ReturnType;
use noise::{NoiseFn, Worley};
use rayon::ThreadPool;
use rayon::prelude::*;
use simdnoise::{Cell2ReturnType, CellDistanceFunction, CellReturnType, NoiseBuilder};
use worley_cellular::{Cellular, Noise, Region, Search};

/// The seed given to every library.
const SEED: u32 = 1;
/// Samples per cell along each axis.
const PER_CELL: usize = 16;
/// Distance between neighbouring samples, in cells (our region spacing, noise-rs' frequency).
const SPACING: f64 = 1.0 / PER_CELL as f64;
/// The same, for the peers that take an `f32` frequency.
const FREQ: f32 = 1.0 / PER_CELL as f32;
/// Our jitter: feature points anywhere in their cells.
const JITTER: f32 = 1.0;
/// simdnoise's jitter: each point's distance from its cell's centre.
const SIMDNOISE_JITTER: f32 = 0.45;
/// fastnoise-lite's jitter modifier (its default and largest artifact-free value).
const FASTNOISE_JITTER: f32 = 1.0;

/// `n^dims` samples, `1/PER_CELL` cells apart from the origin, asking for F1..Fk.
#[derive(Clone, Copy)]
struct Workload {
    dims: usize,
    n: usize,
    k: usize,
}

impl Workload {
    fn samples(self) -> usize {
        self.n.pow(self.dims as u32)
    }

    fn name(self) -> String {
        format!("{}d_f{}_{}", self.dims, self.k, self.n)
    }

    fn region(self) -> Region {
        Region { origin: vec![0.0; self.dims], size: vec![self.n as u32; self.dims], spacing: SPACING }
    }
}

/// A criterion group for `w`, sized to keep the whole bench to a few minutes.
fn group(c: &mut Criterion, w: Workload) -> BenchmarkGroup<'_, WallTime> {
    let mut g = c.benchmark_group(w.name());
    g.sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3))
        .sampling_mode(SamplingMode::Flat)
        .throughput(Throughput::Elements(w.samples() as u64));
    g
}

fn ours(w: Workload, search: Search) -> Noise {
    Cellular::default()
        .dims(w.dims)
        .k(w.k)
        .jitter(JITTER)
        .seed(SEED)
        .search(search)
        .build()
        .expect("valid settings")
}

fn fastnoise(w: Workload) -> FastNoiseLite {
    let mut f = FastNoiseLite::with_seed(SEED as i32);
    f.set_noise_type(Some(NoiseType::Cellular));
    f.set_frequency(Some(FREQ));
    f.set_cellular_distance_function(Some(CellularDistanceFunction::Euclidean));
    let ret = if w.k == 1 { CellularReturnType::Distance } else { CellularReturnType::Distance2 };
    f.set_cellular_return_type(Some(ret));
    f.set_cellular_jitter(Some(FASTNOISE_JITTER));
    f
}

fn noise_rs() -> Worley {
    Worley::new(SEED).set_return_type(ReturnType::Distance).set_frequency(SPACING)
}

/// Row `r` of a `dims`-dimensional grid (x fastest, then y, then z) through fastnoise-lite, which
/// scales the sample indices by its frequency.
fn fastnoise_row(f: &FastNoiseLite, dims: usize, r: usize, row: &mut [f32]) {
    let n = row.len();
    if dims == 2 {
        let y = r as f32;
        for (x, o) in row.iter_mut().enumerate() {
            *o = f.get_noise_2d(x as f32, y);
        }
    } else {
        let (y, z) = ((r % n) as f32, (r / n) as f32);
        for (x, o) in row.iter_mut().enumerate() {
            *o = f.get_noise_3d(x as f32, y, z);
        }
    }
}

/// Row `r` as in [`fastnoise_row`], through noise-rs.
fn noise_rs_row(f: &Worley, dims: usize, r: usize, row: &mut [f32]) {
    let n = row.len();
    if dims == 2 {
        let y = r as f64;
        for (x, o) in row.iter_mut().enumerate() {
            *o = f.get([x as f64, y]) as f32;
        }
    } else {
        let (y, z) = ((r % n) as f64, (r / n) as f64);
        for (x, o) in row.iter_mut().enumerate() {
            *o = f.get([x as f64, y, z]) as f32;
        }
    }
}

/// Fills `out`, `n` samples a row, one row after another on this thread.
fn serial(out: &mut [f32], n: usize, row: impl Fn(usize, &mut [f32])) {
    for (r, chunk) in out.chunks_mut(n).enumerate() {
        row(r, chunk);
    }
}

/// Fills `out`, `n` samples a row, rows spread over the current rayon pool.
fn parallel(out: &mut [f32], n: usize, row: impl Fn(usize, &mut [f32]) + Sync) {
    out.par_chunks_mut(n).enumerate().for_each(|(r, chunk)| row(r, chunk));
}

/// Sample index `i` along one axis as (cell, offset in the cell), as [`Noise::render`] splits it.
fn split(i: usize) -> (i32, f32) {
    ((i / PER_CELL) as i32, (i % PER_CELL) as f32 * FREQ)
}

/// The thread pools lines run on: one thread, and every core.
#[derive(Clone, Copy)]
struct Pools<'a> {
    one: &'a ThreadPool,
    all: &'a ThreadPool,
}

/// Times `f` run on `pool`: the whole measurement inside the pool, as a render loop there
/// would run. Entering a pool from outside wakes its sleeping threads and puts the caller to
/// sleep, once per call: 0.1 to 0.3 ms on the 2-core VM, up to a fifth of a 2D F1 render, which
/// would be timed with every call otherwise.
fn on<R>(pool: &ThreadPool, b: &mut Bencher<'_>, f: impl FnMut() -> R + Send) {
    pool.install(|| b.iter(f));
}

fn bench_ours(g: &mut BenchmarkGroup<'_, WallTime>, pools: Pools<'_>, w: Workload) {
    let region = w.region();
    for (name, search) in [("worley", Search::Paper), ("worley_exact", Search::Exact)] {
        let cell = ours(w, search);
        g.bench_function(format!("{name}_1_thread"), |b| {
            on(pools.one, b, || black_box(cell.render(black_box(&region)).expect("render")))
        });
        g.bench_function(format!("{name}_all_cores"), |b| {
            on(pools.all, b, || black_box(cell.render(black_box(&region)).expect("render")))
        });
    }
    // Into buffers kept from call to call (no allocation, no page faults on fresh memory).
    let cell = ours(w, Search::Paper);
    let mut field = cell.render(&region).expect("render");
    g.bench_function("worley_into_1_thread", |b| {
        on(pools.one, b, || cell.render_into(black_box(&region), &mut field).expect("render"))
    });
    g.bench_function("worley_into_all_cores", |b| {
        on(pools.all, b, || cell.render_into(black_box(&region), &mut field).expect("render"))
    });
    // The same number of samples eight times as far apart, two a cell: too few for the
    // renderer's tables, so it takes the per-point path (every sample hashes its own cells, as
    // a shader does).
    let sparse = Region { spacing: 8.0 * SPACING, ..region };
    let cell = ours(w, Search::Paper);
    g.bench_function("worley_per_point_1_thread", |b| {
        on(pools.one, b, || black_box(cell.render(black_box(&sparse)).expect("render")))
    });
}

fn bench_peers(g: &mut BenchmarkGroup<'_, WallTime>, pools: Pools<'_>, w: Workload) {
    let (n, dims) = (w.n, w.dims);
    if w.k == 1 {
        let mut s =
            if dims == 2 { NoiseBuilder::cellular_2d(n, n) } else { NoiseBuilder::cellular_3d(n, n, n) };
        s.with_seed(SEED as i32)
            .with_freq(FREQ)
            .with_jitter(SIMDNOISE_JITTER)
            .with_distance_function(CellDistanceFunction::Euclidean)
            .with_return_type(CellReturnType::Distance);
        g.bench_function("simdnoise", |b| b.iter(|| black_box(black_box(s).generate())));
    } else {
        let mut s =
            if dims == 2 { NoiseBuilder::cellular2_2d(n, n) } else { NoiseBuilder::cellular2_3d(n, n, n) };
        s.with_seed(SEED as i32)
            .with_freq(FREQ)
            .with_jitter(SIMDNOISE_JITTER)
            .with_distance_function(CellDistanceFunction::Euclidean)
            .with_return_type(Cell2ReturnType::Distance2);
        g.bench_function("simdnoise", |b| b.iter(|| black_box(black_box(s).generate())));
    }

    let mut out = vec![0.0f32; w.samples()];
    if w.k == 1 {
        let rs = noise_rs();
        g.bench_function("noise_rs", |b| {
            b.iter(|| serial(black_box(out.as_mut_slice()), n, |r, row| noise_rs_row(&rs, dims, r, row)))
        });
        // A Worley holds an `Rc`, so each rayon job makes its own.
        g.bench_function("noise_rs_all_cores", |b| {
            on(pools.all, b, || {
                black_box(out.as_mut_slice())
                    .par_chunks_mut(n)
                    .enumerate()
                    .for_each_init(noise_rs, |rs, (r, row)| noise_rs_row(rs, dims, r, row))
            })
        });
    }
    let fnl = fastnoise(w);
    g.bench_function("fastnoise_lite", |b| {
        b.iter(|| serial(black_box(out.as_mut_slice()), n, |r, row| fastnoise_row(&fnl, dims, r, row)))
    });
    g.bench_function("fastnoise_lite_all_cores", |b| {
        on(pools.all, b, || {
            parallel(black_box(out.as_mut_slice()), n, |r, row| fastnoise_row(&fnl, dims, r, row))
        })
    });
}

/// Our scalar per-point path at a smaller size, beside our renderer and fastnoise-lite there.
fn bench_scalar(c: &mut Criterion, pools: Pools<'_>) {
    let w = Workload { dims: 2, n: 256, k: 1 };
    let mut g = group(c, w);
    let cell = ours(w, Search::Paper);
    let mut out = vec![0.0f32; w.samples()];
    g.bench_function("worley_scalar_per_point", |b| {
        b.iter(|| {
            serial(black_box(out.as_mut_slice()), w.n, |r, row| {
                let (cy, ly) = split(r);
                for (x, o) in row.iter_mut().enumerate() {
                    let (cx, lx) = split(x);
                    *o = cell.sample_split(&[cx, cy], &[lx, ly]).distances[0];
                }
            })
        })
    });
    let region = w.region();
    g.bench_function("worley_1_thread", |b| {
        on(pools.one, b, || black_box(cell.render(black_box(&region)).expect("render")))
    });
    let fnl = fastnoise(w);
    g.bench_function("fastnoise_lite", |b| {
        b.iter(|| serial(black_box(out.as_mut_slice()), w.n, |r, row| fastnoise_row(&fnl, w.dims, r, row)))
    });
    g.finish();
}

/// [`Cellular::build`], whose exact plan proves its search radius on a grid of samples.
fn bench_build(c: &mut Criterion) {
    let mut g = c.benchmark_group("build");
    for dims in 2..=4 {
        for (search, name) in [(Search::Paper, "paper"), (Search::Exact, "exact")] {
            let config = Cellular::default().dims(dims).k(4).search(search);
            g.bench_function(format!("{dims}d_f4_{name}"), |b| {
                b.iter(|| black_box(&config).build().expect("valid"))
            });
        }
    }
    g.finish();
}

fn bench(c: &mut Criterion) {
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().expect("a one-thread pool");
    let all = rayon::ThreadPoolBuilder::new().build().expect("a pool of every core");
    let pools = Pools { one: &one, all: &all };
    for (dims, n) in [(2, 1024), (3, 128)] {
        for k in [1, 2] {
            let w = Workload { dims, n, k };
            let mut g = group(c, w);
            bench_ours(&mut g, pools, w);
            bench_peers(&mut g, pools, w);
            g.finish();
        }
    }
    bench_scalar(c, pools);
    bench_build(c);
}

criterion_group!(benches, bench);
criterion_main!(benches);
