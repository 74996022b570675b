//! The cellular lattice as materials use it: a 2D jittered lattice in the texture plane,
//! searched exactly for the `K` nearest points, with its parameters declared once.

use worley_cellular::hash::seed_offset;
use worley_cellular::{Feature, Lattice, Metric, Motion, Plan, Search, nearest, split};
use worley_shade::{Home, LaneKernel, Real, Tuple, Uint, Vec2};

use crate::params::Params;
use crate::view::Texel;

/// A lattice searched for the `K` nearest feature points (Euclidean, exact for any jitter).
#[derive(Clone, Debug)]
pub struct Cells<const K: usize> {
    plan: Plan,
}

impl<const K: usize> Default for Cells<K> {
    fn default() -> Self {
        Cells { plan: Plan::new(2, K, Metric::Euclidean, Search::Exact, false, 1.0) }
    }
}

/// The lattice's parameters as read at one texel.
#[derive(Clone, Copy)]
pub struct CellParams<R: Real> {
    /// Cells per unit of texture.
    pub scale: R,
    /// The lattice (jitter, seed, motion).
    pub lattice: Lattice<R, 2>,
}

impl<const K: usize> Cells<K> {
    /// The metric the search uses.
    pub const METRIC: Metric = Metric::Euclidean;

    /// Declares `scale`, `jitter`, `seed` and `motion` (defaults `scale` and `jitter`) and
    /// reads them; the points move with the texel's time.
    #[inline(always)]
    pub fn declare<R: Real>(
        &self,
        p: &mut impl Params<R>,
        t: &Texel<R>,
        scale: f32,
        jitter: f32,
    ) -> CellParams<R> {
        let scale = p.float("scale", scale, 0.25..=64.0, "Cells per unit of texture.");
        let jitter =
            p.float("jitter", jitter, 0.0..=1.0, "How far feature points stray from the cell centres.");
        let seed = p.int("seed", 0, 0..=u32::MAX, "Picks one of 2^32 patterns.");
        let amount = p.float(
            "motion",
            0.5,
            0.0..=1.0,
            "How much of the jitter the points spend circling as time goes by.",
        );
        let lattice = Lattice {
            jitter,
            seed: seed_offset::<R::U, 2>(seed),
            period: Tuple::splat(R::one()),
            motion: Some(Motion::at(t.time, amount)),
        };
        CellParams { scale, lattice }
    }

    /// The `K` nearest feature points to texture coordinate `uv` (times `scale`), on the
    /// lattice shifted by `octave` (so octaves of a fractal do not line up).
    ///
    /// On SIMD lanes the search runs out of line ([`Real::out_of_line`]), compiled once per `K`
    /// and instruction set rather than once in every material's kernel: inlined, the search was
    /// most of the crate's build time.
    #[inline(always)]
    #[must_use]
    pub fn nearest<R: Real>(&self, c: &CellParams<R>, uv: Vec2<R>, octave: u32) -> [Feature<R, 2>; K]
    where
        Searches<K>: Home,
    {
        let mut lattice = c.lattice;
        if octave > 0 {
            let shift = [0x0005_3a1b_u32.wrapping_mul(octave), 0x0003_c9e7_u32.wrapping_mul(octave)];
            lattice.seed =
                Tuple([lattice.seed.0[0] + R::U::splat(shift[0]), lattice.seed.0[1] + R::U::splat(shift[1])]);
        }
        let (cell, local) = split(uv * c.scale);
        R::out_of_line::<Searches<K>, _>(SearchCall { plan: &self.plan, lattice: &lattice, cell, local })
    }
}

/// The home of the search for `K` nearest points: where [`Cells::nearest`] compiles it for
/// SIMD lanes (public only as that method's bound).
pub struct Searches<const K: usize>;

worley_shade::homes! { k1 => Searches<1>, k2 => Searches<2>, k3 => Searches<3>, k4 => Searches<4> }

/// One search, as [`Cells::nearest`] hands it to [`Real::out_of_line`].
struct SearchCall<'a, R: Real, const K: usize> {
    plan: &'a Plan,
    lattice: &'a Lattice<R, 2>,
    cell: Tuple<R::U, 2>,
    local: Tuple<R, 2>,
}

impl<R: Real, const K: usize> LaneKernel for SearchCall<'_, R, K> {
    type Output = [Feature<R, 2>; K];
    #[inline(always)]
    fn run(self) -> Self::Output {
        nearest::<R, 2, 9, K>(self.plan, self.lattice, self.cell, self.local)
    }
}
