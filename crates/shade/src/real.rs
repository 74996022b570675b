//! The numeric traits that generic shading code is written against.
//!
//! [`Real`] is a 32-bit float (one value, a bundle of SIMD lanes, or a recorded expression);
//! [`Uint`] is its wrapping 32-bit unsigned companion and [`Mask`] its boolean. Code written
//! against these traits runs unchanged on every executor:
//!
//! | executor | `Real` | `Uint` | `Mask` |
//! |---|---|---|---|
//! | scalar Rust | `f32` | [`W32`] | `bool` |
//! | SIMD lanes | [`F32x16`](crate::F32x16) | [`U32x16`](crate::U32x16) | [`M32x16`](crate::M32x16) |
//! | recording | [`RecF32`](crate::RecF32) | [`RecU32`](crate::RecU32) | [`RecBool`](crate::RecBool) |
//!
//! The required methods are the exact IEEE operations; everything else (`mix`, `smoothstep`,
//! `sin`, `exp`, `pow`, ...) has a default body written over them, once, in [`crate::math`], so
//! every CPU executor gives the same bits and the recorded program spells the same arithmetic.

use std::num::Wrapping;
use std::ops::{Add, BitAnd, BitOr, BitXor, Div, Mul, Neg, Not, Sub};

use crate::math;

/// Scalar wrapping `u32`: the [`Uint`] of the scalar `f32` executor.
pub type W32 = Wrapping<u32>;

/// A 32-bit float executor type: `f32`, SIMD lanes, or a recorded expression.
pub trait Real:
    Copy
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f32, Output = Self>
    + Sub<f32, Output = Self>
    + Mul<f32, Output = Self>
    + Div<f32, Output = Self>
    + Bundle<Self>
{
    /// The unsigned integer companion.
    type U: Uint<M = Self::M> + Bundle<Self>;
    /// The boolean companion, the result of comparisons.
    type M: Mask + Bundle<Self>;

    /// A constant.
    fn splat(c: f32) -> Self;
    /// `self < o`.
    fn lt(self, o: Self) -> Self::M;
    /// `self <= o`.
    fn le(self, o: Self) -> Self::M;
    /// `self > o`.
    fn gt(self, o: Self) -> Self::M;
    /// `self >= o`.
    fn ge(self, o: Self) -> Self::M;
    /// `self == o`.
    fn eq(self, o: Self) -> Self::M;
    /// `self != o`.
    fn ne(self, o: Self) -> Self::M;
    /// `m ? a : b`, lane by lane.
    fn select(m: Self::M, a: Self, b: Self) -> Self;
    /// `self < o ? self : o` (the second operand on ties and NaN, as x86 `minps`).
    fn min(self, o: Self) -> Self;
    /// `self > o ? self : o`.
    fn max(self, o: Self) -> Self;
    /// Absolute value (clears the sign bit).
    fn abs(self) -> Self;
    /// Largest integer not above `self`.
    fn floor(self) -> Self;
    /// Correctly rounded square root.
    fn sqrt(self) -> Self;
    /// Nearest float to the unsigned integer `u`.
    fn from_u32(u: Self::U) -> Self;
    /// Nearest float to the two's-complement signed integer held in `u`.
    fn from_i32(u: Self::U) -> Self;
    /// Truncation toward zero to an unsigned integer, saturating (NaN gives 0).
    fn to_u32(self) -> Self::U;
    /// Truncation toward zero to a signed integer, as two's-complement bits, saturating.
    fn to_i32(self) -> Self::U;
    /// The IEEE bit pattern.
    fn to_bits(self) -> Self::U;
    /// The float with bit pattern `u`.
    fn from_bits(u: Self::U) -> Self;
    /// `m ? then() : otherwise`, where `then` is evaluated only when some lane needs it.
    ///
    /// The result is exactly [`Real::select`]'s; the difference is cost. Scalar code branches,
    /// SIMD lanes skip `then` when no lane's mask is set, and a recording emits a lazy region
    /// (an `if` in WGSL). Values created inside `then` must not escape it except through its
    /// result.
    fn lazy_select<B: Bundle<Self>>(m: Self::M, then: impl FnOnce() -> B, otherwise: B) -> B;

    /// `then()` where `m` is set, for a `then` that gives `otherwise` in every lane where `m`
    /// is not: [`Real::lazy_select`] without its choice lane by lane, which SIMD lanes skip
    /// (they take all of `then()` when any lane's mask is set). An update that only some
    /// lanes need, such as inserting a candidate that cannot enter the other lanes' best.
    #[inline(always)]
    fn lazy_update<B: Bundle<Self>>(m: Self::M, then: impl FnOnce() -> B, otherwise: B) -> B {
        Self::lazy_select(m, then, otherwise)
    }

    /// Runs `routine`, a large piece of work over `Self` that several kernels call: inline for
    /// scalar and recorded values; for SIMD lanes as a call, the routine compiled once per
    /// instruction set in `H`'s codegen unit (see [`Dispatcher`](crate::Dispatcher); the
    /// baseline only, in builds with debug assertions) and run on
    /// [`Isa::active`](crate::Isa::active) whatever the caller's instruction set, where inlined
    /// it would be optimised again in every kernel that calls it. The same bits either way.
    #[inline(always)]
    fn out_of_line<H: crate::Home, F: crate::LaneKernel>(routine: F) -> F::Output {
        routine.run()
    }

    /// Zero.
    #[inline(always)]
    fn zero() -> Self {
        Self::splat(0.0)
    }
    /// One.
    #[inline(always)]
    fn one() -> Self {
        Self::splat(1.0)
    }
    /// `self - floor(self)`, in `[0, 1)` also for negative values (GLSL `fract`).
    #[inline(always)]
    fn fract(self) -> Self {
        self - self.floor()
    }
    /// `min(max(self, lo), hi)`.
    #[inline(always)]
    fn clamp(self, lo: Self, hi: Self) -> Self {
        self.max(lo).min(hi)
    }
    /// `self * (1 - t) + b * t` (GLSL `mix`, exact at both ends).
    #[inline(always)]
    fn mix(self, b: Self, t: Self) -> Self {
        self * (Self::one() - t) + b * t
    }
    /// `0` where `self < edge`, else `1` (GLSL `step(edge, x)` with `x = self`).
    #[inline(always)]
    fn step(self, edge: Self) -> Self {
        Self::select(self.lt(edge), Self::zero(), Self::one())
    }
    /// Hermite step from 0 at `e0` to 1 at `e1` (GLSL `smoothstep(e0, e1, x)` with `x = self`).
    #[inline(always)]
    fn smoothstep(self, e0: Self, e1: Self) -> Self {
        let t = ((self - e0) / (e1 - e0)).clamp(Self::zero(), Self::one());
        t * t * (Self::splat(3.0) - t * 2.0)
    }
    /// `1 / self`.
    #[inline(always)]
    fn recip(self) -> Self {
        Self::one() / self
    }
    /// `1 / sqrt(self)`, from the two correctly rounded operations (no approximate `rsqrt`).
    #[inline(always)]
    fn inverse_sqrt(self) -> Self {
        Self::one() / self.sqrt()
    }
    /// `-1`, `0` or `1` by the sign of `self` (`0` for both zeros).
    #[inline(always)]
    fn signum(self) -> Self {
        let z = Self::zero();
        Self::select(self.gt(z), Self::one(), Self::select(self.lt(z), -Self::one(), z))
    }
    /// `self * a + b`, as two rounded operations (never a fused multiply-add).
    #[inline(always)]
    fn mul_add(self, a: Self, b: Self) -> Self {
        self * a + b
    }
    /// Sine, in radians; see [`math::sin`] for accuracy.
    #[inline(always)]
    fn sin(self) -> Self {
        math::sin(self)
    }
    /// Cosine, in radians.
    #[inline(always)]
    fn cos(self) -> Self {
        math::cos(self)
    }
    /// `2^self`.
    #[inline(always)]
    fn exp2(self) -> Self {
        math::exp2(self)
    }
    /// `e^self`.
    #[inline(always)]
    fn exp(self) -> Self {
        math::exp(self)
    }
    /// Base-2 logarithm.
    #[inline(always)]
    fn log2(self) -> Self {
        math::log2(self)
    }
    /// Natural logarithm.
    #[inline(always)]
    fn ln(self) -> Self {
        math::ln(self)
    }
    /// `self^y` for `self > 0` (GLSL `pow`: undefined for negative bases and for `0^y`, `y <= 0`).
    #[inline(always)]
    fn pow(self, y: Self) -> Self {
        math::pow(self, y)
    }
}

/// A wrapping 32-bit unsigned integer executor type.
pub trait Uint:
    Copy
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + BitXor<Output = Self>
    + BitAnd<Output = Self>
    + BitOr<Output = Self>
    + Not<Output = Self>
{
    /// The boolean companion.
    type M: Mask;
    /// A constant.
    fn splat(c: u32) -> Self;
    /// Shift left by `n` (taken modulo 32).
    fn shl(self, n: u32) -> Self;
    /// Logical shift right by `n` (taken modulo 32).
    fn shr(self, n: u32) -> Self;
    /// `self < o`.
    fn lt(self, o: Self) -> Self::M;
    /// `self == o`.
    fn eq(self, o: Self) -> Self::M;
    /// `m ? a : b`, lane by lane.
    fn select(m: Self::M, a: Self, b: Self) -> Self;
}

/// A boolean executor type: the result of comparisons, combined with `&`, `|`, `!`.
pub trait Mask: Copy + 'static + BitAnd<Output = Self> + BitOr<Output = Self> + Not<Output = Self> {
    /// A constant.
    fn splat(b: bool) -> Self;
    /// `m ? a : b`, lane by lane.
    fn select(m: Self, a: Self, b: Self) -> Self;
}

/// Acts on matching leaves of two bundles, one per executor's leaf type.
pub trait LeafZip<R: Real> {
    /// Combines two floats.
    fn float(&mut self, a: R, b: R) -> R;
    /// Combines two unsigned integers.
    fn uint(&mut self, a: R::U, b: R::U) -> R::U;
    /// Combines two masks.
    fn mask(&mut self, a: R::M, b: R::M) -> R::M;
}

/// A value made of leaves of one executor (floats, integers, masks) that can flow through
/// [`Real::lazy_select`]: a leaf itself, a [`Tuple`](crate::Tuple), an array, a Rust tuple, or
/// a struct of the user's that zips its fields.
pub trait Bundle<R: Real>: Sized {
    /// Pairs up the leaves of `self` and `other` in a fixed order and rebuilds from `z`'s results.
    fn zip(self, other: Self, z: &mut impl LeafZip<R>) -> Self;
}

/// A [`LeafZip`] that selects each leaf by one mask.
pub(crate) struct SelectZip<M>(pub M);

impl<R: Real> LeafZip<R> for SelectZip<R::M> {
    #[inline(always)]
    fn float(&mut self, a: R, b: R) -> R {
        R::select(self.0, a, b)
    }
    #[inline(always)]
    fn uint(&mut self, a: R::U, b: R::U) -> R::U {
        R::U::select(self.0, a, b)
    }
    #[inline(always)]
    fn mask(&mut self, a: R::M, b: R::M) -> R::M {
        R::M::select(self.0, a, b)
    }
}

/// Implements [`Bundle`] for one executor's three leaf types.
macro_rules! leaf_bundles {
    ($r:ty, $u:ty, $m:ty) => {
        impl $crate::Bundle<$r> for $r {
            #[inline(always)]
            fn zip(self, other: Self, z: &mut impl $crate::LeafZip<$r>) -> Self {
                z.float(self, other)
            }
        }
        impl $crate::Bundle<$r> for $u {
            #[inline(always)]
            fn zip(self, other: Self, z: &mut impl $crate::LeafZip<$r>) -> Self {
                z.uint(self, other)
            }
        }
        impl $crate::Bundle<$r> for $m {
            #[inline(always)]
            fn zip(self, other: Self, z: &mut impl $crate::LeafZip<$r>) -> Self {
                z.mask(self, other)
            }
        }
    };
}
pub(crate) use leaf_bundles;

impl<R: Real, B: Bundle<R> + Copy, const N: usize> Bundle<R> for [B; N] {
    #[inline(always)]
    fn zip(self, other: Self, z: &mut impl LeafZip<R>) -> Self {
        crate::tuple::array(
            #[inline(always)]
            |i| self[i].zip(other[i], z),
        )
    }
}

macro_rules! tuple_bundles {
    ($(($($t:ident $i:tt),+))+) => {$(
        impl<R: Real, $($t: Bundle<R>),+> Bundle<R> for ($($t,)+) {
            #[inline(always)]
            fn zip(self, other: Self, z: &mut impl LeafZip<R>) -> Self {
                ($(self.$i.zip(other.$i, z),)+)
            }
        }
    )+};
}
tuple_bundles! {
    (A 0, B 1)
    (A 0, B 1, C 2)
    (A 0, B 1, C 2, D 3)
    (A 0, B 1, C 2, D 3, E 4)
    (A 0, B 1, C 2, D 3, E 4, F 5)
}
