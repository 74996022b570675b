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
//! let field = noise.render(&worley_cellular::Region::image([0.0, 0.0], [64, 64], 0.125))?;
//! assert_eq!(field.distances.len(), 64 * 64 * 2);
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
//! the bench's docs for what each line does). [`Noise::render`] takes the region's rows in
//! bands; rows in the same cells share a table of each cell's feature point, hashed once, and
//! chunks of 16 samples in a cell read their candidates from it (the crate's `region` module),
//! with the per-point path's bits; the per-point column is the same render at twice the
//! spacing, where every sample hashes its own cells as a shader does. Measured on a 2-core AMD
//! EPYC VM with AVX-512 (with glibc's mmap threshold fixed, as the bench's docs describe, so
//! that runs repeat), ns per sample (lower is better), every column from one run (session 20).
//! Machines differ between sessions: compare the columns, not these figures with older ones.
//!
//! | workload | ours, 1 thread | ours exact, 1 thread | ours per point, 1 thread | ours, 2 threads | simdnoise | noise-rs | fastnoise-lite |
//! |---|---|---|---|---|---|---|---|
//! | 2D F1, 1024^2 | 1.48 | 1.89 | 5.27 | 0.91 | 4.30 | 66.7 | 37.9 |
//! | 2D F2, 1024^2 | 4.40 | 4.25 | 8.19 | 2.99 | 5.53 | - | 44.0 |
//! | 3D F1, 128^3 | 4.03 | 5.49 | 18.7 | 2.43 | 14.2 | 151 | 119 |
//! | 3D F2, 128^3 | 7.46 | 11.2 | 24.1 | 4.54 | 18.0 | - | 134 |
//!
//! Since session 22 (after the table), the bench runs each line's whole measurement inside its
//! rayon pool: entering a pool from outside once per call (which wakes the pool's thread and
//! puts the caller to sleep) had cost 0.1 to 0.3 ms a call here. The table renderer
//! also picks the metric once per row, not per chunk of 16 samples. On a build restricted to
//! the benched shapes (their AVX-512 kernels, the same code), 2D F1 then rendered at 1.0 to
//! 1.14 ns per sample on one thread, against 1.43 to 1.73 on that build before both changes
//! (1.2 to 1.4 with the metric change alone); the 3D lines moved within the VM's noise. The
//! table is not re-measured: that takes a full release build (30 minutes here) and a quiet VM.
//!
//! As ratios, one thread against one thread: 2D F1 at 2.9x the speed of simdnoise, 45x that of
//! noise-rs and 26x that of fastnoise-lite; 3D F1 at 3.5x simdnoise, 37x noise-rs and 30x
//! fastnoise-lite; 2D F2 at 1.26x simdnoise; 3D F2 at 2.4x simdnoise and 18x fastnoise-lite.
//! (simdnoise keeps its points on circles, needs no exact search and returns squared distances
//! and no ids.) The tables make rendering 1.9x (2D F2) to 4.6x (3D F1) as fast as the per-point
//! path, whose cells share the affine part of their hashes (the `hash` module's `Near`); their
//! selection networks run streamed ([`network::Selection::streamed`]), which keeps the best
//! candidates in registers. The exact search costs 0.97x to 1.28x the `3^d` search in 2D (2D
//! F2's exact line beat its `3^d` line in this run: noise) and 1.36x (3D F1) to 1.50x (3D F2)
//! in 3D. Two threads give 1.47x to 1.66x one on this VM, where noise-rs's scalar code scaled
//! 1.96x in the same run. Without
//! the fixed threshold, a render that allocates its output afresh can spend much of its time in
//! page faults, depending on the allocator's state; [`Noise::render_into`] reuses a [`Field`]'s
//! buffers, as an animation would, and runs at the speeds above either way.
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
mod region;

pub use basis::{Feature, Lattice, Motion, feature_at, nearest, split};
pub use exact::{Plan, Search};
pub use metric::Metric;
pub use noise::{Cellular, CellularError, Field, Noise, Region, Sample};
pub use poisson::{DensityError, Poisson, PoissonFeature};
pub use program::Input;
