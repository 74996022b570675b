//! The scalar executor: [`Real`] for `f32`, [`Uint`] for [`W32`], [`Mask`] for `bool`.
//!
//! This is the reference every other executor is held to: plain Rust, one value at a time.

use std::num::Wrapping;

use crate::real::{Bundle, Mask, Real, Uint, W32, leaf_bundles};
use crate::sem;

impl Real for f32 {
    type U = W32;
    type M = bool;

    #[inline(always)]
    fn splat(c: f32) -> Self {
        c
    }
    #[inline(always)]
    fn lt(self, o: Self) -> bool {
        self < o
    }
    #[inline(always)]
    fn le(self, o: Self) -> bool {
        self <= o
    }
    #[inline(always)]
    fn gt(self, o: Self) -> bool {
        self > o
    }
    #[inline(always)]
    fn ge(self, o: Self) -> bool {
        self >= o
    }
    #[inline(always)]
    fn eq(self, o: Self) -> bool {
        self == o
    }
    #[inline(always)]
    fn ne(self, o: Self) -> bool {
        self != o
    }
    #[inline(always)]
    fn select(m: bool, a: Self, b: Self) -> Self {
        if m { a } else { b }
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        sem::min(self, o)
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        sem::max(self, o)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        sem::abs(self)
    }
    #[inline(always)]
    fn floor(self) -> Self {
        f32::floor(self)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f32::sqrt(self)
    }
    #[inline(always)]
    fn from_u32(u: W32) -> Self {
        sem::f32_from_u32(u.0)
    }
    #[inline(always)]
    fn from_i32(u: W32) -> Self {
        sem::f32_from_i32(u.0)
    }
    #[inline(always)]
    fn to_u32(self) -> W32 {
        Wrapping(sem::u32_from_f32(self))
    }
    #[inline(always)]
    fn to_i32(self) -> W32 {
        Wrapping(sem::i32_from_f32(self))
    }
    #[inline(always)]
    fn to_bits(self) -> W32 {
        Wrapping(f32::to_bits(self))
    }
    #[inline(always)]
    fn from_bits(u: W32) -> Self {
        f32::from_bits(u.0)
    }
    #[inline(always)]
    fn lazy_select<B: Bundle<Self>>(m: bool, then: impl FnOnce() -> B, otherwise: B) -> B {
        if m { then() } else { otherwise }
    }
}

impl Uint for W32 {
    type M = bool;
    #[inline(always)]
    fn splat(c: u32) -> Self {
        Wrapping(c)
    }
    #[inline(always)]
    fn shl(self, n: u32) -> Self {
        Wrapping(self.0.wrapping_shl(n))
    }
    #[inline(always)]
    fn shr(self, n: u32) -> Self {
        Wrapping(self.0.wrapping_shr(n))
    }
    #[inline(always)]
    fn lt(self, o: Self) -> bool {
        self.0 < o.0
    }
    #[inline(always)]
    fn eq(self, o: Self) -> bool {
        self.0 == o.0
    }
    #[inline(always)]
    fn select(m: bool, a: Self, b: Self) -> Self {
        if m { a } else { b }
    }
}

impl Mask for bool {
    #[inline(always)]
    fn splat(b: bool) -> Self {
        b
    }
    #[inline(always)]
    fn select(m: Self, a: Self, b: Self) -> Self {
        if m { a } else { b }
    }
}

leaf_bundles!(f32, W32, bool);
