//! Tuples of any length: `Tuple<T, N>`, with `Vec2`/`Vec3`/`Vec4` as aliases.
//!
//! As in Sh, long tuples expose the same operations as short ones, so a comparator network is
//! a list of swizzles over one long tuple: `lo = t.swizzle(A).min(t.swizzle(B))`. A swizzle is
//! an index array of any length (a permutation, a repeat, a subset); after inlining, or in a
//! recording where each component is its own scalar, it costs nothing at run time.

use std::mem::MaybeUninit;
use std::ops::{Add, Div, Index, Mul, Neg, Sub};

use crate::real::{Bundle, LeafZip, Mask, Real};

/// `[f(0), f(1), ..., f(N - 1)]`, always inlined, `f` called in that order (so a closure with
/// state may hand out values one after the other).
///
/// `std::array::from_fn` and `<[T; N]>::map` go through closures the compiler does not always
/// inline; in lane code that puts each element behind a call compiled for the baseline
/// instruction set (see [`crate::lanes`]). This stays in the caller.
///
/// In optimised builds, up to 4 elements (a tuple's axes) are written out with [`unrolled`].
/// As a loop, LLVM vectorised it across the axes with AVX-512's masks, each lane of a 16-lane
/// body a gather of 3 axes: that took half of an exact 3D render (F1 33 ms, 11.8 ms written
/// out). Longer arrays (a network's candidates) keep the loop, so that their bodies are
/// compiled once; so do builds with debug assertions (debug and test builds, which compile
/// the baseline copy of each kernel only and vectorise less), where the written-out copies
/// made an unoptimised material kernel's stack frame overflow a rayon thread's 2 MB stack.
#[inline(always)]
pub fn array<T: Copy, const N: usize>(f: impl FnMut(usize) -> T) -> [T; N] {
    filled::<WRITE_OUT, T, N>(f)
}

/// Whether [`array`] writes short arrays out: in optimised builds without debug assertions.
const WRITE_OUT: bool = !cfg!(debug_assertions);

/// [`array`], its elements made by [`unrolled`] if `WRITTEN` and `N` is at most 4, else by a
/// loop. The choice is a constant, so only one of the two is compiled, even unoptimised.
#[inline(always)]
fn filled<const WRITTEN: bool, T: Copy, const N: usize>(mut f: impl FnMut(usize) -> T) -> [T; N] {
    let mut out = [MaybeUninit::<T>::uninit(); N];
    if const { WRITTEN && N <= 4 } {
        unrolled::<N>(
            #[inline(always)]
            |i| out[i] = MaybeUninit::new(f(i)),
        );
    } else {
        for (i, slot) in out.iter_mut().enumerate() {
            *slot = MaybeUninit::new(f(i));
        }
    }
    // SAFETY: every element was written above, and `[MaybeUninit<T>; N]` has the layout of
    // `[T; N]`.
    unsafe { std::mem::transmute_copy(&out) }
}

/// Calls `f(0)`, `f(1)`, ..., `f(N - 1)` in order, written out for `N` up to 4 (a loop beyond).
///
/// Each call sees a constant index, so a body that builds tuples from it folds to straight-line
/// code. A rolled loop over a tuple's axes with a long lane body is one LLVM may vectorise
/// across the axes instead, into gathers and scatters that cost more than the body. The
/// branches are decided per `N` when the code is instantiated, so only `N` bodies are compiled.
#[inline(always)]
pub fn unrolled<const N: usize>(mut f: impl FnMut(usize)) {
    if const { N > 0 } {
        f(0);
    }
    if const { N > 1 } {
        f(1);
    }
    if const { N > 2 } {
        f(2);
    }
    if const { N > 3 } {
        f(3);
    }
    for i in 4..N {
        f(i);
    }
}

/// `N` values of type `T`; element-wise arithmetic when `T` is a [`Real`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tuple<T, const N: usize>(pub [T; N]);

/// Two components.
pub type Vec2<T> = Tuple<T, 2>;
/// Three components.
pub type Vec3<T> = Tuple<T, 3>;
/// Four components.
pub type Vec4<T> = Tuple<T, 4>;

impl<T: Copy, const N: usize> Tuple<T, N> {
    /// The tuple with `f(i)` at index `i`.
    #[inline(always)]
    #[must_use]
    pub fn from_fn(f: impl FnMut(usize) -> T) -> Self {
        Tuple(array(f))
    }
    /// Every component `v`.
    #[inline(always)]
    #[must_use]
    pub fn splat(v: T) -> Self {
        Tuple([v; N])
    }
    /// Applies `f` to every component.
    #[inline(always)]
    #[must_use]
    pub fn map<U: Copy>(self, mut f: impl FnMut(T) -> U) -> Tuple<U, N> {
        Tuple(array(
            #[inline(always)]
            |i| f(self.0[i]),
        ))
    }
    /// Applies `f` to matching components of `self` and `o`.
    #[inline(always)]
    #[must_use]
    pub fn zip_map<U: Copy, V: Copy>(self, o: Tuple<U, N>, mut f: impl FnMut(T, U) -> V) -> Tuple<V, N> {
        Tuple::from_fn(
            #[inline(always)]
            |i| f(self.0[i], o.0[i]),
        )
    }
    /// The components at `idx`, in that order: any length, repeats allowed.
    ///
    /// # Panics
    /// If an index is `N` or more.
    #[inline(always)]
    #[must_use]
    pub fn swizzle<const M: usize>(self, idx: [usize; M]) -> Tuple<T, M> {
        Tuple(array(
            #[inline(always)]
            |k| self.0[idx[k]],
        ))
    }
    /// `self` followed by `o`; `R` must be `N + M` (checked at compile time).
    #[inline(always)]
    #[must_use]
    pub fn join<const M: usize, const R: usize>(self, o: Tuple<T, M>) -> Tuple<T, R> {
        const { assert!(R == N + M, "join: the result length must be the sum of the lengths") };
        Tuple::from_fn(
            #[inline(always)]
            |i| if i < N { self.0[i] } else { o.0[i - N] },
        )
    }
    /// The first `A` and the last `B` components; `A + B` must be `N` (checked at compile time).
    #[inline(always)]
    #[must_use]
    pub fn split<const A: usize, const B: usize>(self) -> (Tuple<T, A>, Tuple<T, B>) {
        const { assert!(A + B == N, "split: the parts must add up to the length") };
        (
            Tuple::from_fn(
                #[inline(always)]
                |i| self.0[i],
            ),
            Tuple::from_fn(
                #[inline(always)]
                |i| self.0[A + i],
            ),
        )
    }
    /// The first component.
    #[inline(always)]
    #[must_use]
    pub fn x(self) -> T {
        self.0[0]
    }
    /// The second component.
    #[inline(always)]
    #[must_use]
    pub fn y(self) -> T {
        self.0[1]
    }
    /// The third component.
    #[inline(always)]
    #[must_use]
    pub fn z(self) -> T {
        self.0[2]
    }
    /// The fourth component.
    #[inline(always)]
    #[must_use]
    pub fn w(self) -> T {
        self.0[3]
    }
    /// The first two components.
    #[inline(always)]
    #[must_use]
    pub fn xy(self) -> Tuple<T, 2> {
        self.swizzle([0, 1])
    }
    /// The first three components.
    #[inline(always)]
    #[must_use]
    pub fn xyz(self) -> Tuple<T, 3> {
        self.swizzle([0, 1, 2])
    }
}

impl<T, const N: usize> Index<usize> for Tuple<T, N> {
    type Output = T;
    #[inline(always)]
    fn index(&self, i: usize) -> &T {
        &self.0[i]
    }
}

impl<R: Real, const N: usize> Tuple<R, N> {
    /// Every component `c`.
    #[inline(always)]
    #[must_use]
    pub fn constant(c: f32) -> Self {
        Tuple([R::splat(c); N])
    }
    /// Sum of the products of matching components.
    #[inline(always)]
    #[must_use]
    pub fn dot(self, o: Self) -> R {
        let mut acc = self.0[0] * o.0[0];
        for i in 1..N {
            acc = acc + self.0[i] * o.0[i];
        }
        acc
    }
    /// Euclidean length.
    #[inline(always)]
    #[must_use]
    pub fn length(self) -> R {
        self.dot(self).sqrt()
    }
    /// `self / length`.
    #[inline(always)]
    #[must_use]
    pub fn normalize(self) -> Self {
        self * self.dot(self).inverse_sqrt()
    }
    /// Sum of the components.
    #[inline(always)]
    #[must_use]
    pub fn sum(self) -> R {
        let mut acc = self.0[0];
        for i in 1..N {
            acc = acc + self.0[i];
        }
        acc
    }
    /// Component-wise minimum.
    #[inline(always)]
    #[must_use]
    pub fn min(self, o: Self) -> Self {
        self.zip_map(o, R::min)
    }
    /// Component-wise maximum.
    #[inline(always)]
    #[must_use]
    pub fn max(self, o: Self) -> Self {
        self.zip_map(o, R::max)
    }
    /// Component-wise absolute value.
    #[inline(always)]
    #[must_use]
    pub fn abs(self) -> Self {
        self.map(R::abs)
    }
    /// Component-wise floor.
    #[inline(always)]
    #[must_use]
    pub fn floor(self) -> Self {
        self.map(R::floor)
    }
    /// Component-wise `fract`.
    #[inline(always)]
    #[must_use]
    pub fn fract(self) -> Self {
        self.map(R::fract)
    }
    /// Component-wise `self < o`.
    #[inline(always)]
    #[must_use]
    pub fn lt(self, o: Self) -> Tuple<R::M, N> {
        self.zip_map(o, R::lt)
    }
    /// Component-wise `m ? a : b`.
    #[inline(always)]
    #[must_use]
    pub fn select(m: Tuple<R::M, N>, a: Self, b: Self) -> Self {
        Tuple::from_fn(
            #[inline(always)]
            |i| R::select(m.0[i], a.0[i], b.0[i]),
        )
    }
    /// `m ? a : b` with one mask for every component.
    #[inline(always)]
    #[must_use]
    pub fn select_all(m: R::M, a: Self, b: Self) -> Self {
        a.zip_map(
            b,
            #[inline(always)]
            |x, y| R::select(m, x, y),
        )
    }
    /// Component-wise `mix(self, b, t)`.
    #[inline(always)]
    #[must_use]
    pub fn mix(self, b: Self, t: R) -> Self {
        self.zip_map(
            b,
            #[inline(always)]
            |x, y| x.mix(y, t),
        )
    }
}

impl<M: Mask, const N: usize> Tuple<M, N> {
    /// Whether any component is set (a mask, for `select`).
    #[inline(always)]
    #[must_use]
    pub fn any(self) -> M {
        let mut acc = self.0[0];
        for i in 1..N {
            acc = acc | self.0[i];
        }
        acc
    }
    /// Whether every component is set.
    #[inline(always)]
    #[must_use]
    pub fn all(self) -> M {
        let mut acc = self.0[0];
        for i in 1..N {
            acc = acc & self.0[i];
        }
        acc
    }
}

macro_rules! elementwise {
    ($tr:ident, $f:ident) => {
        impl<R: Real, const N: usize> $tr for Tuple<R, N> {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                self.zip_map(o, R::$f)
            }
        }
        impl<R: Real, const N: usize> $tr<R> for Tuple<R, N> {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: R) -> Self {
                self.map(
                    #[inline(always)]
                    |x| R::$f(x, o),
                )
            }
        }
    };
}
elementwise!(Add, add);
elementwise!(Sub, sub);
elementwise!(Mul, mul);
elementwise!(Div, div);

impl<R: Real, const N: usize> Neg for Tuple<R, N> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        self.map(R::neg)
    }
}

impl<R: Real, B: Bundle<R> + Copy, const N: usize> Bundle<R> for Tuple<B, N> {
    #[inline(always)]
    fn zip(self, other: Self, z: &mut impl LeafZip<R>) -> Self {
        Tuple(array(
            #[inline(always)]
            |i| self.0[i].zip(other.0[i], z),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every index from 0 to `N - 1` once and in order, written out or looped.
    fn calls<const N: usize>() -> Vec<usize> {
        let mut seen = Vec::new();
        unrolled::<N>(|i| seen.push(i));
        seen
    }

    #[test]
    fn unrolled_calls_each_index_in_order() {
        assert!(calls::<0>().is_empty());
        assert_eq!(calls::<1>(), [0]);
        assert_eq!(calls::<3>(), [0, 1, 2]);
        assert_eq!(calls::<4>(), [0, 1, 2, 3]);
        assert_eq!(calls::<7>(), (0..7).collect::<Vec<_>>());
    }

    /// The elements `make` builds from `f`, with the order `f` was called in.
    fn built<const N: usize>(
        make: fn(&mut dyn FnMut(usize) -> usize) -> [usize; N],
    ) -> ([usize; N], Vec<usize>) {
        let mut seen = Vec::new();
        let out = make(&mut |i| {
            seen.push(i);
            10 * i + 1
        });
        (out, seen)
    }

    #[test]
    fn array_holds_f_of_each_index_written_out_or_looped() {
        fn check<const N: usize>() {
            let want = ((0..N).map(|i| 10 * i + 1).collect::<Vec<_>>(), (0..N).collect::<Vec<_>>());
            for (how, make) in [
                ("array", (|f| array(f)) as fn(&mut dyn FnMut(usize) -> usize) -> [usize; N]),
                ("written out", |f| filled::<true, _, N>(f)),
                ("looped", |f| filled::<false, _, N>(f)),
            ] {
                let (out, seen) = built::<N>(make);
                assert_eq!((out.to_vec(), seen), want, "{how}, {N}");
            }
        }
        check::<0>();
        check::<1>();
        check::<3>();
        check::<4>();
        check::<5>();
        check::<27>();
    }

    #[test]
    fn swizzle_join_split() {
        let t = Tuple([1.0f32, 2.0, 3.0, 4.0]);
        assert_eq!(t.swizzle([3, 0, 0]).0, [4.0, 1.0, 1.0]);
        let long: Tuple<f32, 8> = t.join(t.swizzle([3, 2, 1, 0]));
        assert_eq!(long.0, [1.0, 2.0, 3.0, 4.0, 4.0, 3.0, 2.0, 1.0]);
        let (a, b): (Tuple<f32, 3>, Tuple<f32, 5>) = long.split();
        assert_eq!(a.0, [1.0, 2.0, 3.0]);
        assert_eq!(b.0, [4.0, 4.0, 3.0, 2.0, 1.0]);
        assert_eq!(t.xy().0, [1.0, 2.0]);
        assert_eq!((t.x(), t.y(), t.z(), t.w()), (1.0, 2.0, 3.0, 4.0));
    }

    #[test]
    fn long_tuples_have_short_tuple_operations() {
        let a: Tuple<f32, 32> = Tuple::from_fn(|i| i as f32);
        let b = Tuple::<f32, 32>::constant(2.0);
        assert_eq!((a * b).sum(), 2.0 * (0..32).sum::<i32>() as f32);
        assert_eq!(a.dot(b), (a * 2.0f32).sum());
        assert_eq!(Vec3::<f32>::from_fn(|i| [3.0, 4.0, 12.0][i]).length(), 13.0);
        assert_eq!((-a).min(a).0[5], -5.0);
    }
}
