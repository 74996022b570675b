//! Heights with their gradients: forward-mode derivatives for bump mapping.
//!
//! A [`Dual`] is a value and its gradient in the texture plane. Basis functions enter with the
//! analytic gradients the search computes ([`Dual::feature`]); arithmetic and the shaping
//! functions below carry the gradient along by the chain rule, so a material writes its height
//! once and gets the exact normal, never a finite difference.

use std::ops::{Add, Mul, Sub};

use worley_cellular::{Feature, Metric};
use worley_shade::{Real, Vec2};

/// A value and its gradient with respect to the texture coordinate.
#[derive(Clone, Copy, Debug)]
pub struct Dual<R: Real> {
    /// The value.
    pub value: R,
    /// Its gradient.
    pub grad: Vec2<R>,
}

impl<R: Real> Dual<R> {
    /// A constant (zero gradient).
    #[inline(always)]
    #[must_use]
    pub fn constant(value: R) -> Self {
        Dual { value, grad: Vec2::splat(R::zero()) }
    }

    /// A basis function F_k from its feature point, with its gradient in cell units.
    #[inline(always)]
    #[must_use]
    pub fn feature(f: &Feature<R, 2>, metric: Metric) -> Self {
        Dual { value: f.distance, grad: f.gradient(metric) }
    }

    /// `self` times a constant.
    #[inline(always)]
    #[must_use]
    pub fn scale(self, c: R) -> Self {
        Dual { value: self.value * c, grad: self.grad * c }
    }

    /// Hermite smoothstep from `e0` to `e1` (constants), as in WGSL.
    #[inline(always)]
    #[must_use]
    pub fn smoothstep(self, e0: R, e1: R) -> Self {
        let w = (e1 - e0).recip();
        let t = ((self.value - e0) * w).clamp(R::zero(), R::one());
        let slope = t * (R::one() - t) * 6.0 * w;
        Dual { value: t * t * (R::splat(3.0) - t * 2.0), grad: self.grad * slope }
    }

    /// `self` squared.
    #[inline(always)]
    #[must_use]
    pub fn square(self) -> Self {
        self * self
    }
}

impl<R: Real> Add for Dual<R> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Dual { value: self.value + o.value, grad: self.grad + o.grad }
    }
}

impl<R: Real> Sub for Dual<R> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Dual { value: self.value - o.value, grad: self.grad - o.grad }
    }
}

impl<R: Real> Mul for Dual<R> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        Dual { value: self.value * o.value, grad: self.grad * o.value + o.grad * self.value }
    }
}
