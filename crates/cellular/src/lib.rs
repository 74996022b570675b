//! # worley-cellular: Worley's cellular basis functions, written once
//!
//! F1..Fk — the distances from a point to its k nearest feature points — in 1 to 4
//! dimensions, with one jittered feature point per lattice cell made on the fly by an integer
//! hash ([`hash`]), the k nearest found by a comparator network over a long tuple
//! ([`network`]), several metrics ([`Metric`]), analytic gradients, cell ids and cellnoise,
//! periodic lattices, and an exact search with a proof ([`exact`]).
//!
//! The algorithm ([`basis::nearest`]) is generic over [`worley_shade::Real`]: the same source
//! runs as scalar `f32`, as 16 SIMD lanes, and recorded as a GPU program.
//!
//! Worley's original point process, a Poisson number of points per cell, is [`Poisson`]: an
//! exact search in scalar code on the CPU, the isotropic reference the jittered grid is
//! measured against (`worley-quality` has the measurements).
//!
//! ```
//! use worley_cellular::Cellular;
//!
//! let noise = Cellular::default().k(2).jitter(0.9).build()?;
//! let s = noise.sample(&[3.25, 7.5])?;
//! assert!(s.distances[0] <= s.distances[1]);
//! # #[cfg(feature = "render")] {
//! let field = noise.render(&worley_cellular::Region::image([0.0, 0.0], [64, 64], 0.125))?;
//! assert_eq!(field.distances.len(), 64 * 64 * 2);
//! # }
//! # Ok::<(), worley_cellular::CellularError>(())
//! ```
//!
//! ## Exactness
//!
//! With full jitter the paper's `3^d` search misses the true k-th nearest point for a few
//! samples; [`Search::Exact`] (the default) proves each result final or looks further — the
//! derivation is in [`exact`]. Mismatch rates against the brute-force [`oracle`], 10^6 random
//! samples per case (`cargo run --release -p worley-cellular --example exactness`):
//!
//! | case | search | F1 | F2 | F3 | F4 |
//! |---|---|---|---|---|---|
//! | 2D, j = 1 | 3^d | 1.00e-6 | 1.16e-4 | 4.07e-3 | 2.97e-2 |
//! | 2D, j = 1 | exact | 0 | 0 | 0 | 0 |
//! | 2D, j = 2/3 | 3^d | 0 | 0 | 7.20e-5 | 1.49e-3 |
//! | 2D, j = 2/3 | exact | 0 | 0 | 0 | 0 |
//! | 2D, j = 1/2 | 3^d | 0 | 0 | 0 | 2.20e-5 |
//! | 2D, j = 1/2 | exact | 0 | 0 | 0 | 0 |
//! | 3D, j = 1 | 3^d | 1.00e-6 | 2.80e-5 | 4.00e-4 | 2.38e-3 |
//! | 3D, j = 1 | exact | 0 | 0 | 0 | 0 |
//! | 3D, j = 2/3 | 3^d | 0 | 0 | 0 | 3.00e-6 |
//! | 3D, j = 2/3 | exact | 0 | 0 | 0 | 0 |
//! | 3D, j = 1/2 | 3^d | 0 | 0 | 0 | 0 |
//! | 3D, j = 1/2 | exact | 0 | 0 | 0 | 0 |
//!
//! ## Speed
//!
//! `cargo bench -p worley-cellular --bench peers` runs ours and the peers side by side (see
//! the bench's docs for what each line does). `Noise::render` takes the region's rows in
//! bands, and long rows that render point by point (a 1D region's one row among them) in
//! segments of 2048 samples, so that every core gets a share. Rows in the same cells share a
//! table of each cell's feature point, hashed once, and chunks of 16 samples in a cell read
//! their candidates from it (the crate's `region` module), with the per-point path's bits; the
//! per-point column is the same render at eight times the spacing (two samples a cell), where
//! every sample hashes its own cells as a shader does. "Ours" is the paper's `3^d` search
//! unless the column says exact. Measured on a 2-core AMD EPYC (Zen 3) VM with AVX2 and no
//! AVX-512 (with glibc's mmap threshold fixed, as the bench's docs describe, so that runs
//! repeat), ns per sample (lower is better), one thread unless the column says two cores, every
//! figure from one run of the whole bench (session 42). Machines differ between sessions:
//! compare the columns, not these figures with older ones.
//!
//! | workload | ours | ours exact | ours per point | ours, 2 cores | simdnoise | noise-rs | fastnoise-lite |
//! |---|---|---|---|---|---|---|---|
//! | 2D F1, 1024^2 | 1.01 | 1.37 | 6.24 | 0.58 | 4.46 | 77.2 | 48.8 |
//! | 2D F2, 1024^2 | 3.42 | 3.63 | 7.98 | 1.66 | 5.77 | - | 46.7 |
//! | 3D F1, 128^3 | 4.02 | 4.81 | 26.4 | 2.99 | 16.6 | 136 | 128 |
//! | 3D F2, 128^3 | 7.93 | 8.98 | 32.9 | 3.91 | 18.8 | - | 128 |
//!
//! Each line's whole measurement runs inside its rayon pool, as a render loop on a pool's
//! thread would (entering a pool from outside wakes its thread once per call: 0.1 to 0.3 ms
//! when measured in session 21). As ratios, one thread against one thread: 2D F1 at 4.4x the
//! speed of simdnoise, 77x that of noise-rs and 49x that of fastnoise-lite; 3D F1 at 4.1x
//! simdnoise, 34x noise-rs and 32x fastnoise-lite; 2D F2 at 1.69x simdnoise and 14x
//! fastnoise-lite; 3D F2 at 2.4x simdnoise and 16x fastnoise-lite. (simdnoise keeps its points
//! on circles, needs no exact search and returns squared distances and no ids.) The tables
//! make rendering 2.3x (2D F2) to 6.6x (3D F1) as fast as the per-point path, whose cells
//! share the affine part of their hashes (the `hash` module's `Near`); their selection
//! networks run streamed ([`network::Selection::streamed`]), which keeps the best candidates
//! in registers, and they pick the metric once per row. The per-point path runs at 0.57x (3D
//! F2) to 0.72x (2D F1 and F2) simdnoise's speed here, where each 16-lane value takes two
//! 8-lane registers. The speed goals this crate was built to are stated for an AVX-512
//! machine; there (session 22, older code, another VM) the per-point path ran at 0.68x to
//! 0.82x simdnoise's speed, 5.35 ns a 2D F1 sample and 19.9 ns a 3D F1 sample, and the 2D F1
//! render at 1.29 ns.
//!
//! The exact search costs 1.06x (2D F2), 1.13x (3D F2), 1.20x (3D F1) and 1.36x (2D F1) the
//! `3^d` search. For F3 and F4 at full jitter nearly every chunk is unsure of some lane and
//! searches the ring around the base block (98 cells in 3D); such a chunk skips the ring cells
//! whose least key over its lanes exceeds the largest `k`-th key of its unsure lanes, and the
//! exact F4 render took 1.45x the instructions of the `3^d` one in 3D (4.05x before the
//! skipping) and 2.0x in 2D (4.12x before; callgrind, AVX2, 128^3 and 1024^2 at 1/16 cell,
//! session 29). Two threads gave 1.75x one on 2D F1 (its `render_into` lines 1.82x), 2.06x on
//! 2D F2, 2.03x on 3D F2 and, in a slow phase of the host, 1.35x on 3D F1 (its `render_into`
//! lines 1.75x; the same render timed outside criterion in quiet runs gave 1.91x in session
//! 41). On this VM such figures move by 10-60% from run to run: a second run of the bench, in
//! a slower phase, gave 1.31 ns for 2D F1 and 5.50 for simdnoise. Without the fixed threshold,
//! a render that allocates its output afresh can spend much of its time in page faults,
//! depending on the allocator's state; `Noise::render_into` reuses a `Field`'s buffers, as an
//! animation would, and runs at about the speeds above (within this VM's noise of them) with
//! or without the fixed threshold.
//!
//! [`network::insert`] runs comparator after comparator for `k` of 1 and 2, and for `k` of 3
//! and 4 chooses each slot from comparisons with the new candidate, all independent: LLVM
//! compiled the comparators' in-place selects there to AVX2 masked stores, microcoded on AMD's
//! Zen. With the same bits, exact renders of 2D F3 from tables at 16 samples a cell went from
//! 31.1 to 10.0 ns a sample, and of 3D F4 at 8 from 124 to 48.5 ns (one thread, session 35;
//! `docs/performance.md` has the table); shifting for F2 too had made an exact 2D F2 render
//! from tables take 5.1 ns a sample against 4.1 (session 36).
//!
//! ## Features
//!
//! `render` (on by default): `Noise::render` and `Noise::render_into`, with `Region` and
//! `Field`. Their SIMD kernels (16 shapes of dimension and k, point by point on every
//! instruction set, and the 2D and 3D ones from tables on AVX2 and AVX-512) are nearly all of
//! this crate's release build: 2692 s on one core here with them (measured before
//! session 35 took out the 1D tables), 29 s without. A crate that only runs the search
//! inside its own generic code, as `worley-materials` does, can depend on this one with
//! `default-features = false`.
//!
//! ## Pictures
//!
//! `cargo run --release -p worley-cellular --example basis -- out/basis` renders F1, F2 - F1,
//! F3 and cellnoise tile colours at 512x512 (they are in `docs/images/` of the repository).

pub mod basis;
pub mod exact;
pub mod hash;
mod metric;
pub mod network;
mod noise;
pub mod oracle;
pub mod poisson;
mod program;
#[cfg(feature = "render")]
mod region;

pub use basis::{Feature, Lattice, Motion, feature_at, nearest, split};
pub use exact::{Plan, Search};
pub use metric::Metric;
pub use noise::{Cellular, CellularError, Noise, Sample};
#[cfg(feature = "render")]
pub use noise::{Field, Region};
pub use poisson::{DensityError, Poisson, PoissonFeature};
pub use program::Input;
