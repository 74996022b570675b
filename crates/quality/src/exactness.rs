//! How often the paper's 3^d search misses the true F1..F4, as jitter grows, in 2D and 3D,
//! against the brute-force oracle of `worley-cellular`.

use rayon::prelude::*;
use worley_cellular::oracle::mismatches;
use worley_cellular::{Cellular, Search};

/// Mismatch rates of F1..F4 per jitter.
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    /// Dimensions, 2 or 3.
    pub dims: usize,
    /// (jitter, rates of F1..F4).
    pub points: Vec<(f32, [f64; 4])>,
    /// Samples per jitter.
    pub samples: usize,
}

/// The mismatch curve of the 3^d search in `dims` (2 or 3) dimensions over `jitters`, with
/// `samples` random samples each.
pub fn curve(dims: usize, jitters: &[f32], samples: usize) -> anyhow::Result<Curve> {
    let points = jitters
        .par_iter()
        .map(|&j| {
            let noise =
                Cellular::default().dims(dims).k(4).jitter(j).search(Search::Paper).seed(7).build()?;
            let wrong = match dims {
                2 => mismatches::<2>(&noise, samples, 1),
                3 => mismatches::<3>(&noise, samples, 1),
                d => anyhow::bail!("the exactness curve is for 2 or 3 dimensions, not {d}"),
            };
            Ok((j, std::array::from_fn(|k| wrong[k] as f64 / samples as f64)))
        })
        .collect::<anyhow::Result<_>>()?;
    Ok(Curve { dims, points, samples })
}
