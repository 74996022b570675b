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

pub mod basis;
pub mod exact;
pub mod hash;
mod metric;
pub mod network;
mod noise;
pub mod oracle;
mod program;

pub use basis::{Feature, Lattice, feature_at, nearest, split};
pub use exact::{Plan, Search};
pub use metric::Metric;
pub use noise::{Cellular, CellularError, Field, Noise, Region, Sample};
pub use program::Input;
