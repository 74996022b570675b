//! # worley-quality: the noise, measured
//!
//! The paper ends on the quality of its noise: its texture-based jitter was expensive and its
//! randomness only "acceptable", a procedural integer hash was wished for, and one point per
//! cell "reduces the isotropy of the result" against Worley's Poisson-distributed points. This
//! crate measures both, and `worley-quality` (the binary) writes every table and plot to
//! `docs/quality/`:
//!
//! - [`hashes`]: four candidate cell hashes (`pcg3d`, the default; xxHash32; MurmurHash3;
//!   the period-289 permutation polynomial of older GLSL noise), written once over
//!   `worley_shade::Real` so they run in scalar code, SIMD lanes and on the GPU ([`speed`]);
//!   fed to `dieharder` along the streams the lattice draws ([`streams`], [`dieharder`]), and
//!   through an avalanche test ([`avalanche`]);
//! - [`process`]: the jittered grid at several jitters against [`worley_cellular::Poisson`];
//!   [`isotropy`] (power spectra via [`fft`], border directions), [`distribution`] (F1, F2
//!   against theory and an independent simulation);
//! - [`exactness`]: how often the paper's 3^d search misses, against jitter;
//! - [`plot`]: the charts.

pub mod avalanche;
pub mod dieharder;
pub mod distribution;
pub mod exactness;
pub mod fft;
pub mod hashes;
pub mod isotropy;
pub mod plot;
pub mod process;
pub mod speed;
pub mod streams;
