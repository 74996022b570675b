//! # worley-shade: write numeric code once, run it on every executor
//!
//! The Sh analogue at the bottom of worley. Shading code is written once, generic over the
//! [`Real`] trait, and runs as:
//!
//! - plain scalar Rust, with `f32` (the reference);
//! - SIMD lanes, with [`F32x16`] inside [`dispatch`] (AVX-512 / AVX2 chosen at run time);
//! - a recorded [`Program`], with [`RecF32`] inside [`Program::record`]: typed, scalarised SSA
//!   with common subexpressions shared, constants folded and dead code dropped, which
//!   - prints as readable text (`Display`),
//!   - becomes a WGSL function or compute shader ([`wgsl`]), and GLSL, HLSL, MSL or SPIR-V
//!     through naga ([`export`]),
//!   - runs on the CPU in the interpreter ([`Evaluator`]), for programs composed at run time,
//!   - composes with other programs by the shader algebra ([`Program::connect`],
//!     [`Program::combine`], [`Program::bind_f32`], [`Program::freeze`], ...).
//!
//! The scalar, lane and interpreter results agree bit for bit: every primitive is an exact
//! IEEE or integer operation defined once, and the transcendental functions are written over
//! those primitives ([`math`]) instead of calling libm. The GPU agrees within a tolerance.
//!
//! ```
//! use worley_shade::{Program, Real, RecF32, Vec2, wgsl};
//!
//! // Generic code: distance from a ring, for any executor.
//! fn ring<R: Real>(p: Vec2<R>, radius: R) -> R {
//!     (p.length() - radius).abs()
//! }
//!
//! // Scalar Rust.
//! assert_eq!(ring(Vec2::<f32>::from_fn(|i| [3.0, 4.0][i]), 2.0), 3.0);
//!
//! // Recorded, then emitted as WGSL.
//! let program = Program::record("ring", |r| {
//!     let p: Vec2<RecF32> = r.input("p");
//!     let radius = r.float("radius", 0.5, 0.0..=1.0, "Radius of the ring.");
//!     r.output("d", ring(p, radius));
//! })
//! .unwrap();
//! let source = wgsl::function(&program);
//! println!("{source}");
//! assert!(source.contains("fn ring(p: vec2<f32>, radius: f32) -> RingOutput"));
//! wgsl::validate(&source).unwrap();
//! ```
//!
//! ## Why these choices
//!
//! - **Lane type.** [`F32x16`] is a plain 16-element array, dispatched at run time to
//!   AVX-512 or AVX2 by [`dispatch`] (in builds without debug assertions; the dev and test
//!   profiles compile the baseline copy only); see [`lanes`] for why neither `wide`
//!   (instruction set fixed at compile time) nor `pulp` (a second operation vocabulary) was
//!   used. A crate with many large kernels gives each family a [`Home`] ([`homes!`]): its own
//!   [`Dispatcher`] in its own codegen unit, so that LLVM compiles the families in parallel.
//! - **Lazy select.** [`Real::lazy_select`] is the one structured construct: a region
//!   evaluated only where some lane needs it, with exactly `select`'s result. The exact
//!   cellular search uses it so that only rare samples pay for a wider search.
//!
//! ## Speed of the interpreter
//!
//! `cargo bench -p worley-shade --bench eval` runs [`Evaluator`] and the native lanes on one
//! recorded program of 251 ops (a PCG hash of 3x3 cells and a minimum search) over 512x512
//! points. Measured on the 2-core AVX-512 development machine (a noisy VM: runs vary by 20%):
//! native lanes, one thread, 1.03 ms (3.9 ns per sample); `eval`, one thread, 2.65 ms: the
//! interpreter takes **2.6x** the native code's time (the goal was 3x). What got it there:
//! batches of 256 lanes, slots reused as soon as a value is dead, and constants read as
//! immediates instead of from slots (which had pushed the working set out of L1: 5.4x before).
//! On both cores `eval` took 2.37 ms, a poor 1.1x over one core on this benchmark (a 2,160-op
//! program over 2^20 points scales 2.2x); why is not yet understood.

pub mod algebra;
mod error;
pub mod eval;
pub mod export;
pub mod ir;
pub mod lanes;
pub mod math;
mod real;
mod record;
mod scalar;
mod sem;
mod tuple;
mod values;
pub mod wgsl;

pub use error::{NameKind, PortDesc, ShadeError};
pub use eval::Evaluator;
pub use export::{Lang, ShaderCode};
pub use ir::{Op, Program, ScalarType, Uniform, UniformKind};
pub use lanes::{
    Dispatcher, F32x16, Home, Isa, LaneKernel, M32x16, U32x16, dispatch, dispatch_on, dispatch_wide,
};
pub use real::{Bundle, LeafZip, Mask, Real, Uint, W32};
pub use record::{PortValue, RecBool, RecF32, RecLeaf, RecU32, Recorder};
pub use tuple::{Tuple, Vec2, Vec3, Vec4, array, unrolled};
pub use values::{Column, Grid, UniformValues};
