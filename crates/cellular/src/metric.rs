//! Distance metrics: what "nearest" means, and the derivative of distance.
//!
//! The search compares a *key* that grows with the distance and is cheaper to compute
//! (squared length for Euclidean, `sum |d|^p` for Minkowski); only the `k` winners are turned
//! into distances. Every metric is at least as large as the largest absolute component of the
//! offset, which is what the exact search's bound relies on.

use worley_shade::{Real, Tuple};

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

    /// The sort key of offset `d`: monotone in the distance. Axis 0's share is joined last,
    /// to the other axes' ([`Metric::rest_key`]), so that a renderer whose samples share those
    /// axes can compute their share once ([`Metric::key_with_rest`]) and get the same bits.
    #[inline(always)]
    #[must_use]
    pub fn key<R: Real, const D: usize>(self, d: Tuple<R, D>) -> R {
        self.joined_by::<R, D>(
            #[inline(always)]
            |a| self.share(d.0[a]),
        )
    }

    /// The key of an offset whose axes' shares ([`Metric::share`]) are `shares`: bit for bit
    /// [`Metric::key`] of that offset, for a caller that reuses shares between offsets.
    #[inline(always)]
    #[must_use]
    pub(crate) fn joined<R: Real, const D: usize>(self, shares: Tuple<R, D>) -> R {
        self.joined_by::<R, D>(
            #[inline(always)]
            |a| shares.0[a],
        )
    }

    /// The shares `share(a)` of all `D` axes joined: the other axes' first
    /// ([`Metric::rest_key`]'s order), then axis 0's, or axis 0's alone in 1D. The one shape
    /// of every key.
    #[inline(always)]
    fn joined_by<R: Real, const D: usize>(self, share: impl Fn(usize) -> R + Copy) -> R {
        if D == 1 {
            return share(0);
        }
        let rest = self.rest_joined::<R, D>(share);
        self.join(share(0), rest)
    }

    /// The joined shares of axes 1.. of offset `d` (`D` at least 2): the part of its key that
    /// does not depend on axis 0.
    #[inline(always)]
    #[must_use]
    pub fn rest_key<R: Real, const D: usize>(self, d: Tuple<R, D>) -> R {
        self.rest_joined::<R, D>(
            #[inline(always)]
            |a| self.share(d.0[a]),
        )
    }

    /// The shares `share(a)` of axes 1.. joined (`D` at least 2), each computed where it is
    /// joined.
    #[inline(always)]
    fn rest_joined<R: Real, const D: usize>(self, share: impl Fn(usize) -> R) -> R {
        // A plain loop, not `Iterator::fold`: LLVM may leave a fold out of line, compiled
        // without the dispatched kernel's wide vectors.
        let mut acc = share(1);
        for a in 2..D {
            acc = self.join(acc, share(a));
        }
        acc
    }

    /// The key of an offset whose axis 0 is `d0` and whose other axes make `rest`
    /// ([`Metric::rest_key`]): bit for bit [`Metric::key`].
    #[inline(always)]
    #[must_use]
    pub fn key_with_rest<R: Real>(self, d0: R, rest: R) -> R {
        self.join(self.share(d0), rest)
    }

    /// One axis' share of a key.
    #[inline(always)]
    pub(crate) fn share<R: Real>(self, d: R) -> R {
        match self {
            Metric::Euclidean | Metric::SquaredEuclidean => d * d,
            Metric::Manhattan | Metric::Chebyshev => d.abs(),
            Metric::Minkowski(p) => d.abs().pow(R::splat(p)),
        }
    }

    /// Two shares joined.
    #[inline(always)]
    fn join<R: Real>(self, a: R, b: R) -> R {
        match self {
            Metric::Chebyshev => a.max(b),
            _ => a + b,
        }
    }

    /// `f` of this metric, the match on it made here once: `f` inlined into each arm sees a
    /// constant metric, so loops in it do not branch on the metric per step.
    #[inline(always)]
    pub fn chosen<T>(self, f: impl FnOnce(Metric) -> T) -> T {
        match self {
            Metric::Euclidean => f(Metric::Euclidean),
            Metric::SquaredEuclidean => f(Metric::SquaredEuclidean),
            Metric::Manhattan => f(Metric::Manhattan),
            Metric::Chebyshev => f(Metric::Chebyshev),
            Metric::Minkowski(p) => f(Metric::Minkowski(p)),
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
                let mut m = a.0[0];
                for i in 1..D {
                    m = m.max(a.0[i]);
                }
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
