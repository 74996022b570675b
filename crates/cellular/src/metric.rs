//! Distance metrics: what "nearest" means, and the derivative of distance.
//!
//! The search compares a *key* that grows with the distance and is cheaper to compute
//! (squared length for Euclidean, `sum |d|^p` for Minkowski); only the `k` winners are turned
//! into distances. Every metric is at least as large as the largest absolute component of the
//! offset, which is what the exact search's bound relies on.

use worley_shade::{Real, Tuple, array};

/// A distance metric for the basis functions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Metric {
    /// `sqrt(sum d_i^2)`: round cells, the classic look.
    Euclidean,
    /// `sum d_i^2`: as the paper's code returns (cheaper; same cells, different profile).
    SquaredEuclidean,
    /// `sum |d_i|`: diamond-shaped cells.
    Manhattan,
    /// `max |d_i|`: square cells.
    Chebyshev,
    /// `(sum |d_i|^p)^(1/p)` for `p >= 1`.
    Minkowski(f32),
}

impl Metric {
    /// The lower-case name used in configs and the CLI.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Metric::Euclidean => "euclidean",
            Metric::SquaredEuclidean => "squared",
            Metric::Manhattan => "manhattan",
            Metric::Chebyshev => "chebyshev",
            Metric::Minkowski(_) => "minkowski",
        }
    }

    /// The sort key of offset `d`: monotone in the distance.
    #[inline(always)]
    #[must_use]
    pub fn key<R: Real, const D: usize>(self, d: Tuple<R, D>) -> R {
        match self {
            Metric::Euclidean | Metric::SquaredEuclidean => d.dot(d),
            Metric::Manhattan => d.abs().sum(),
            Metric::Chebyshev => {
                let a = d.abs();
                (1..D).fold(
                    a.0[0],
                    #[inline(always)]
                    |m, i| m.max(a.0[i]),
                )
            }
            Metric::Minkowski(p) => d
                .abs()
                .map(
                    #[inline(always)]
                    |x| x.pow(R::splat(p)),
                )
                .sum(),
        }
    }

    /// The keys of `N` offsets, the metric chosen once for all of them rather than per
    /// offset; each is exactly [`Metric::key`] of its offset.
    #[inline(always)]
    #[must_use]
    pub fn keys<R: Real, const D: usize, const N: usize>(self, d: &[Tuple<R, D>; N]) -> [R; N] {
        match self {
            Metric::Euclidean => array(
                #[inline(always)]
                |n| Metric::Euclidean.key(d[n]),
            ),
            Metric::SquaredEuclidean => array(
                #[inline(always)]
                |n| Metric::SquaredEuclidean.key(d[n]),
            ),
            Metric::Manhattan => array(
                #[inline(always)]
                |n| Metric::Manhattan.key(d[n]),
            ),
            Metric::Chebyshev => array(
                #[inline(always)]
                |n| Metric::Chebyshev.key(d[n]),
            ),
            Metric::Minkowski(p) => array(
                #[inline(always)]
                |n| Metric::Minkowski(p).key(d[n]),
            ),
        }
    }

    /// The distance whose key is `key`.
    #[inline(always)]
    #[must_use]
    pub fn distance<R: Real>(self, key: R) -> R {
        match self {
            Metric::Euclidean => key.sqrt(),
            Metric::SquaredEuclidean | Metric::Manhattan | Metric::Chebyshev => key,
            Metric::Minkowski(p) => key.pow(R::splat(1.0 / p)),
        }
    }

    /// The norm of offset `d` in `f64` (the Euclidean length for the squared metric), for the
    /// exactness analysis.
    #[must_use]
    pub fn norm_f64(self, d: &[f64]) -> f64 {
        match self {
            Metric::Euclidean | Metric::SquaredEuclidean => d
                .iter()
                .map(
                    #[inline(always)]
                    |x| x * x,
                )
                .sum::<f64>()
                .sqrt(),
            Metric::Manhattan => d
                .iter()
                .map(
                    #[inline(always)]
                    |x| x.abs(),
                )
                .sum(),
            Metric::Chebyshev => d.iter().fold(
                0.0,
                #[inline(always)]
                |m, x| m.max(x.abs()),
            ),
            Metric::Minkowski(p) => d
                .iter()
                .map(
                    #[inline(always)]
                    |x| x.abs().powf(p as f64),
                )
                .sum::<f64>()
                .powf(1.0 / p as f64),
        }
    }

    /// The gradient, with respect to the sample position, of the distance to a feature point
    /// at offset `d` (feature minus sample) and distance `dist`: for Euclidean the unit vector
    /// from the feature point to the sample. Where the metric has a kink (a tie in Chebyshev, a
    /// zero component in Manhattan) one of the one-sided derivatives is returned.
    #[inline(always)]
    #[must_use]
    pub fn gradient<R: Real, const D: usize>(self, d: Tuple<R, D>, dist: R) -> Tuple<R, D> {
        match self {
            Metric::Euclidean => -d / dist.max(R::splat(1e-30)),
            Metric::SquaredEuclidean => d * R::splat(-2.0),
            Metric::Manhattan => d.map(
                #[inline(always)]
                |x| -x.signum(),
            ),
            Metric::Chebyshev => {
                let a = d.abs();
                let m = (1..D).fold(
                    a.0[0],
                    #[inline(always)]
                    |m, i| m.max(a.0[i]),
                );
                // The first axis that attains the maximum.
                let mut taken = R::zero();
                Tuple::from_fn(
                    #[inline(always)]
                    |i| {
                        let hit = a.0[i].ge(m) & taken.eq(R::zero());
                        taken = R::select(hit, R::one(), taken);
                        R::select(hit, -d.0[i].signum(), R::zero())
                    },
                )
            }
            Metric::Minkowski(p) => {
                let inv = dist.max(R::splat(1e-30)).recip();
                d.map(
                    #[inline(always)]
                    |x| -(x.abs() * inv).pow(R::splat(p - 1.0)) * x.signum(),
                )
            }
        }
    }
}
