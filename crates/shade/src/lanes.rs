//! The SIMD executor: 16 lanes of `f32` / `u32` / mask, and run-time instruction-set dispatch.
//!
//! The lane types are plain arrays with element-wise loops, every method `#[inline(always)]`.
//! They carry no intrinsics: the instruction set is chosen by the function they are inlined
//! into. [`dispatch`] runs a [`LaneKernel`] inside a function compiled for AVX-512 or AVX2 when
//! the CPU has it (checked once, at run time), or for the baseline target otherwise, so a binary
//! built without `-C target-cpu` still uses the widest vectors the machine offers. (Builds with
//! debug assertions, the dev and test profiles, compile and run the baseline copy only.)
//!
//! Why not `wide` or `pulp`? `wide` picks its intrinsics with `cfg(target_feature)` at compile
//! time, so a portable build would run SSE2 only. `pulp` dispatches at run time but spells every
//! operation through its own `Simd` trait, a second vocabulary beside [`Real`]. Plain arrays
//! inside a `#[target_feature]` function give LLVM everything it needs to emit 512-bit code
//! (measured here: within a few percent of intrinsics for this workload), keep one vocabulary,
//! and make every lane operation the same function of the private `sem` module (one definition
//! per operation) that the scalar path uses, so the lanes agree with scalar `f32` bit for bit on
//! every instruction set.

use std::ops::{Add, BitAnd, BitOr, BitXor, Div, Mul, Neg, Not, Sub};
use std::sync::OnceLock;

use crate::real::{Bundle, Mask, Real, SelectZip, Uint, leaf_bundles};
use crate::sem;

/// Number of lanes in [`F32x16`], [`U32x16`] and [`M32x16`].
pub const LANES: usize = 16;

/// 16 lanes of `f32`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(64))]
pub struct F32x16(pub [f32; LANES]);

/// 16 lanes of wrapping `u32`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(C, align(64))]
pub struct U32x16(pub [u32; LANES]);

/// 16 lanes of mask: all bits set for true, clear for false.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(C, align(64))]
pub struct M32x16(pub [u32; LANES]);

/// `out[i] = f(a[i], ...)` over the lanes.
macro_rules! lanewise {
    ($out:ident, |$i:ident| $e:expr) => {{
        let mut r = [Default::default(); LANES];
        for $i in 0..LANES {
            r[$i] = $e;
        }
        $out(r)
    }};
}

macro_rules! binop {
    ($ty:ident, $tr:ident, $f:ident, |$a:ident, $b:ident| $e:expr) => {
        impl $tr for $ty {
            type Output = $ty;
            #[inline(always)]
            fn $f(self, o: $ty) -> $ty {
                lanewise!($ty, |i| {
                    let ($a, $b) = (self.0[i], o.0[i]);
                    $e
                })
            }
        }
    };
}

binop!(F32x16, Add, add, |a, b| a + b);
binop!(F32x16, Sub, sub, |a, b| a - b);
binop!(F32x16, Mul, mul, |a, b| a * b);
binop!(F32x16, Div, div, |a, b| a / b);
binop!(U32x16, Add, add, |a, b| a.wrapping_add(b));
binop!(U32x16, Sub, sub, |a, b| a.wrapping_sub(b));
binop!(U32x16, Mul, mul, |a, b| a.wrapping_mul(b));
binop!(U32x16, BitXor, bitxor, |a, b| a ^ b);
binop!(U32x16, BitAnd, bitand, |a, b| a & b);
binop!(U32x16, BitOr, bitor, |a, b| a | b);
binop!(M32x16, BitAnd, bitand, |a, b| a & b);
binop!(M32x16, BitOr, bitor, |a, b| a | b);

macro_rules! scalar_rhs {
    ($tr:ident, $f:ident, $op:tt) => {
        impl $tr<f32> for F32x16 {
            type Output = F32x16;
            #[inline(always)]
            fn $f(self, o: f32) -> F32x16 {
                lanewise!(F32x16, |i| self.0[i] $op o)
            }
        }
    };
}
scalar_rhs!(Add, add, +);
scalar_rhs!(Sub, sub, -);
scalar_rhs!(Mul, mul, *);
scalar_rhs!(Div, div, /);

impl Neg for F32x16 {
    type Output = F32x16;
    #[inline(always)]
    fn neg(self) -> F32x16 {
        lanewise!(F32x16, |i| -self.0[i])
    }
}
impl Not for U32x16 {
    type Output = U32x16;
    #[inline(always)]
    fn not(self) -> U32x16 {
        lanewise!(U32x16, |i| !self.0[i])
    }
}
impl Not for M32x16 {
    type Output = M32x16;
    #[inline(always)]
    fn not(self) -> M32x16 {
        lanewise!(M32x16, |i| !self.0[i])
    }
}

impl F32x16 {
    /// The lanes `[start, start + 1, ..., start + 15]`.
    #[inline(always)]
    #[must_use]
    pub fn ramp(start: f32) -> Self {
        lanewise!(F32x16, |i| start + i as f32)
    }
}

impl M32x16 {
    /// Whether any lane is set.
    #[inline(always)]
    #[must_use]
    pub fn any(self) -> bool {
        let mut acc = 0;
        for m in self.0 {
            acc |= m;
        }
        acc != 0
    }
    /// The lanes as bits, lane `i` at bit `i`: for scalar code that visits the set lanes.
    #[inline(always)]
    #[must_use]
    pub fn bits(self) -> u32 {
        let mut bits = 0;
        for i in 0..LANES {
            bits |= (self.0[i] & 1) << i;
        }
        bits
    }
    /// Whether lane `i` is set.
    #[inline(always)]
    #[must_use]
    pub fn lane(self, i: usize) -> bool {
        self.0[i] != 0
    }
}

macro_rules! compare {
    ($f:ident, $op:tt) => {
        #[inline(always)]
        fn $f(self, o: Self) -> M32x16 {
            lanewise!(M32x16, |i| sem::mask(self.0[i] $op o.0[i]))
        }
    };
}

/// Bitwise blend: `m ? a : b` on raw bits.
#[inline(always)]
fn blend(m: M32x16, a: [u32; LANES], b: [u32; LANES]) -> [u32; LANES] {
    let mut r = [0; LANES];
    for i in 0..LANES {
        r[i] = (m.0[i] & a[i]) | (!m.0[i] & b[i]);
    }
    r
}

impl Real for F32x16 {
    type U = U32x16;
    type M = M32x16;

    #[inline(always)]
    fn splat(c: f32) -> Self {
        F32x16([c; LANES])
    }
    compare!(lt, <);
    compare!(le, <=);
    compare!(gt, >);
    compare!(ge, >=);
    compare!(eq, ==);
    compare!(ne, !=);
    #[inline(always)]
    fn select(m: M32x16, a: Self, b: Self) -> Self {
        Self::from_bits(U32x16(blend(m, a.to_bits().0, b.to_bits().0)))
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        lanewise!(F32x16, |i| sem::min(self.0[i], o.0[i]))
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        lanewise!(F32x16, |i| sem::max(self.0[i], o.0[i]))
    }
    #[inline(always)]
    fn abs(self) -> Self {
        lanewise!(F32x16, |i| sem::abs(self.0[i]))
    }
    #[inline(always)]
    fn floor(self) -> Self {
        lanewise!(F32x16, |i| self.0[i].floor())
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        lanewise!(F32x16, |i| self.0[i].sqrt())
    }
    #[inline(always)]
    fn from_u32(u: U32x16) -> Self {
        lanewise!(F32x16, |i| sem::f32_from_u32(u.0[i]))
    }
    #[inline(always)]
    fn from_i32(u: U32x16) -> Self {
        lanewise!(F32x16, |i| sem::f32_from_i32(u.0[i]))
    }
    #[inline(always)]
    fn to_u32(self) -> U32x16 {
        lanewise!(U32x16, |i| sem::u32_from_f32(self.0[i]))
    }
    #[inline(always)]
    fn to_i32(self) -> U32x16 {
        lanewise!(U32x16, |i| sem::i32_from_f32(self.0[i]))
    }
    #[inline(always)]
    fn to_bits(self) -> U32x16 {
        lanewise!(U32x16, |i| self.0[i].to_bits())
    }
    #[inline(always)]
    fn from_bits(u: U32x16) -> Self {
        lanewise!(F32x16, |i| f32::from_bits(u.0[i]))
    }
    #[inline(always)]
    fn lazy_select<B: Bundle<Self>>(m: M32x16, then: impl FnOnce() -> B, otherwise: B) -> B {
        if m.any() { then().zip(otherwise, &mut SelectZip(m)) } else { otherwise }
    }
    #[inline(always)]
    fn lazy_update<B: Bundle<Self>>(m: M32x16, then: impl FnOnce() -> B, otherwise: B) -> B {
        if m.any() { then() } else { otherwise }
    }
    #[inline(always)]
    fn out_of_line<H: Home, F: LaneKernel>(routine: F) -> F::Output {
        H::Unit::dispatch(routine)
    }
}

impl Uint for U32x16 {
    type M = M32x16;
    #[inline(always)]
    fn splat(c: u32) -> Self {
        U32x16([c; LANES])
    }
    #[inline(always)]
    fn shl(self, n: u32) -> Self {
        lanewise!(U32x16, |i| self.0[i].wrapping_shl(n))
    }
    #[inline(always)]
    fn shr(self, n: u32) -> Self {
        lanewise!(U32x16, |i| self.0[i].wrapping_shr(n))
    }
    compare!(lt, <);
    compare!(eq, ==);
    #[inline(always)]
    fn select(m: M32x16, a: Self, b: Self) -> Self {
        U32x16(blend(m, a.0, b.0))
    }
}

impl Mask for M32x16 {
    #[inline(always)]
    fn splat(b: bool) -> Self {
        M32x16([sem::mask(b); LANES])
    }
    #[inline(always)]
    fn select(m: Self, a: Self, b: Self) -> Self {
        M32x16(blend(m, a.0, b.0))
    }
}

leaf_bundles!(F32x16, U32x16, M32x16);

/// A piece of work to run under the widest instruction set available; see [`dispatch`].
///
/// `run` must be `#[inline(always)]`, and so must everything it calls that should be
/// vectorised: generic code is compiled once per type, not per instruction set, so only code
/// inlined into the dispatched function gets the wider instructions.
pub trait LaneKernel {
    /// What the kernel returns.
    type Output;
    /// Does the work.
    fn run(self) -> Self::Output;
}

/// An instruction set [`dispatch`] can run kernels under.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Isa {
    /// The target's baseline (SSE2 on x86-64).
    Baseline,
    /// AVX2 with FMA (FMA is never used for arithmetic: results stay exact).
    Avx2,
    /// AVX-512 F/BW/DQ/VL.
    Avx512,
}

impl Isa {
    /// Lower-case name, as accepted by `WORLEY_ISA`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Isa::Baseline => "baseline",
            Isa::Avx2 => "avx2",
            Isa::Avx512 => "avx512",
        }
    }

    /// The widest instruction set this CPU supports.
    #[must_use]
    pub fn detect() -> Isa {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f")
                && std::arch::is_x86_feature_detected!("avx512bw")
                && std::arch::is_x86_feature_detected!("avx512dq")
                && std::arch::is_x86_feature_detected!("avx512vl")
                && std::arch::is_x86_feature_detected!("avx2")
                && std::arch::is_x86_feature_detected!("fma")
            {
                return Isa::Avx512;
            }
            if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
                return Isa::Avx2;
            }
        }
        Isa::Baseline
    }

    /// The instruction set [`dispatch`] uses: [`Isa::detect`], lowered by the environment
    /// variable `WORLEY_ISA` (`baseline`, `avx2`, `avx512`) if set; never above what the CPU has.
    /// Always the baseline in builds with debug assertions (see [`dispatch`]).
    #[must_use]
    pub fn active() -> Isa {
        if !WIDE_COPIES {
            return Isa::Baseline;
        }
        static ACTIVE: OnceLock<Isa> = OnceLock::new();
        *ACTIVE.get_or_init(|| {
            let best = Isa::detect();
            let wanted = match std::env::var("WORLEY_ISA").as_deref() {
                Ok("baseline") => Isa::Baseline,
                Ok("avx2") => Isa::Avx2,
                _ => Isa::Avx512,
            };
            best.min(wanted)
        })
    }
}

/// Whether [`dispatch`] and [`dispatch_wide`] compile kernels for AVX2 and AVX-512 beside the
/// baseline: in builds without debug assertions (the release and bench profiles). The dev and
/// test profiles build the large kernels at opt-levels where LLVM does not vectorize (below 2),
/// so each wide copy was another scalar copy: about 60% of the compile time of the test build's
/// two largest crates (see the workspace's `Cargo.toml`), for no speed. Those builds run every
/// kernel on the baseline. (Unoptimized, the wide copy also doubled the stack a kernel needs:
/// it was called from the function holding the baseline copy, whose frame is as large, and the
/// materials' kernels overflowed a 2 MB thread stack.)
/// [`dispatch_on`] compiles every copy in every build.
const WIDE_COPIES: bool = !cfg!(debug_assertions);

/// Where kernels are compiled, once per instruction set, and which copy runs.
///
/// rustc compiles every instance of a generic function in the codegen unit of the module that
/// defines it (or, for a method, of its self type's module). With one set of entry functions,
/// every kernel a crate dispatches would land in one unit, and LLVM, which optimises a unit on
/// one thread, would compile all of them one after another. A crate with many large kernels
/// gives each family a [`Home`] of its own ([`homes!`](crate::homes)), and LLVM then compiles
/// the families on every core. Which dispatcher runs a kernel changes nothing else: the same
/// copies, the same choice of instruction set, the same bits.
///
/// Implemented by [`homes!`](crate::homes). The free functions [`dispatch`], [`dispatch_wide`]
/// and [`dispatch_on`] use shade's own.
pub trait Dispatcher {
    /// Runs `kernel` compiled for the target's baseline.
    fn baseline<K: LaneKernel>(kernel: K) -> K::Output;

    /// Runs `kernel` compiled for AVX2 and FMA.
    ///
    /// # Safety
    /// The CPU must support AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    unsafe fn avx2<K: LaneKernel>(kernel: K) -> K::Output;

    /// Runs `kernel` compiled for AVX-512 F/BW/DQ/VL.
    ///
    /// # Safety
    /// The CPU must support AVX-512 F, BW, DQ and VL, AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    unsafe fn avx512<K: LaneKernel>(kernel: K) -> K::Output;

    /// Runs `kernel` compiled for [`Isa::active`].
    #[inline]
    fn dispatch<K: LaneKernel>(kernel: K) -> K::Output {
        Self::dispatch_wide(kernel).unwrap_or_else(Self::baseline)
    }

    /// Runs `kernel` compiled for [`Isa::active`] if that is AVX2 or AVX-512, or gives it back
    /// unrun: for kernels worth their code only with wide vectors. No baseline copy of the
    /// kernel is compiled, except in builds with debug assertions, which compile that copy only
    /// and run it here (so that their tests run these kernels too).
    #[inline]
    fn dispatch_wide<K: LaneKernel>(kernel: K) -> Result<K::Output, K> {
        #[cfg(debug_assertions)]
        return Ok(Self::baseline(kernel));
        #[cfg(not(debug_assertions))]
        // SAFETY: `Isa::active` is never above what the CPU has.
        return unsafe { run_wide_on::<Self, K>(Isa::active(), kernel) };
    }

    /// Runs `kernel` compiled for `isa`, or for the best instruction set below it that the CPU
    /// has.
    #[inline]
    fn dispatch_on<K: LaneKernel>(isa: Isa, kernel: K) -> K::Output {
        // SAFETY: lowered to what the CPU has.
        unsafe { run_wide_on::<Self, K>(isa.min(Isa::detect()), kernel) }.unwrap_or_else(Self::baseline)
    }
}

/// A type with a [`Dispatcher`] of its own, in a module of its own (see
/// [`homes!`](crate::homes)): kernels run through `<T as Home>::Unit` are compiled in that
/// module's codegen unit.
pub trait Home {
    /// The type's dispatcher.
    type Unit: Dispatcher;
}

/// Implements [`Home`] for each type listed, with a [`Dispatcher`] defined in the module named
/// beside it, so that each type's kernels are compiled in a codegen unit of their own (see
/// [`Dispatcher`] for why).
///
/// ```
/// use worley_shade::{Dispatcher, Home, LaneKernel};
///
/// struct Small;
/// struct Large;
/// worley_shade::homes! { small => Small, large => Large }
///
/// struct Sum(u32);
/// impl LaneKernel for Sum {
///     type Output = u32;
///     #[inline(always)]
///     fn run(self) -> u32 {
///         (1..=self.0).sum()
///     }
/// }
/// assert_eq!(<Small as Home>::Unit::dispatch(Sum(16)), 136);
/// assert_eq!(<Large as Home>::Unit::dispatch(Sum(1000)), 500_500);
/// ```
#[macro_export]
macro_rules! homes {
    ($($module:ident => $home:ty),* $(,)?) => {$(
        mod $module {
            /// The dispatcher whose kernels live in this module's codegen unit.
            pub struct Unit;

            impl $crate::Dispatcher for Unit {
                fn baseline<K: $crate::LaneKernel>(kernel: K) -> K::Output {
                    kernel.run()
                }

                #[cfg(target_arch = "x86_64")]
                #[target_feature(enable = "avx2,fma,bmi1,bmi2,lzcnt,popcnt")]
                unsafe fn avx2<K: $crate::LaneKernel>(kernel: K) -> K::Output {
                    kernel.run()
                }

                #[cfg(target_arch = "x86_64")]
                #[target_feature(
                    enable = "avx512f,avx512bw,avx512dq,avx512vl,avx2,fma,bmi1,bmi2,lzcnt,popcnt"
                )]
                unsafe fn avx512<K: $crate::LaneKernel>(kernel: K) -> K::Output {
                    kernel.run()
                }
            }
        }

        impl $crate::Home for $home {
            type Unit = $module::Unit;
        }
    )*};
}

/// The home of the kernels run by the free functions [`dispatch`], [`dispatch_wide`] and
/// [`dispatch_on`].
struct Shared;
homes! { shared => Shared }

/// Runs `kernel` compiled for [`Isa::active`], through shade's own [`Dispatcher`].
#[inline]
pub fn dispatch<K: LaneKernel>(kernel: K) -> K::Output {
    <Shared as Home>::Unit::dispatch(kernel)
}

/// [`Dispatcher::dispatch_wide`] through shade's own [`Dispatcher`].
#[inline]
pub fn dispatch_wide<K: LaneKernel>(kernel: K) -> Result<K::Output, K> {
    <Shared as Home>::Unit::dispatch_wide(kernel)
}

/// [`Dispatcher::dispatch_on`] through shade's own [`Dispatcher`].
#[inline]
pub fn dispatch_on<K: LaneKernel>(isa: Isa, kernel: K) -> K::Output {
    <Shared as Home>::Unit::dispatch_on(isa, kernel)
}

/// Runs `kernel` compiled by `D` for `isa` if that is AVX-512 or AVX2, or gives it back unrun.
///
/// # Safety
/// The CPU must support `isa` ([`Isa::detect`] at or above it).
#[inline(always)]
unsafe fn run_wide_on<D: Dispatcher + ?Sized, K: LaneKernel>(isa: Isa, kernel: K) -> Result<K::Output, K> {
    #[cfg(target_arch = "x86_64")]
    {
        if isa == Isa::Avx512 {
            // SAFETY: the CPU supports AVX-512 (the caller's promise), every feature
            // `avx512` enables.
            return Ok(unsafe { D::avx512(kernel) });
        }
        if isa == Isa::Avx2 {
            // SAFETY: as above, for AVX2 and FMA.
            return Ok(unsafe { D::avx2(kernel) });
        }
    }
    let _ = isa;
    Err(kernel)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn select_picks_per_lane() {
        let a = F32x16::ramp(0.0);
        let b = F32x16::splat(100.0);
        let m = a.lt(F32x16::splat(8.0));
        let r = F32x16::select(m, a, b);
        for i in 0..LANES {
            assert_eq!(r.0[i], if i < 8 { i as f32 } else { 100.0 });
        }
    }

    #[test]
    fn bits_read_every_lane() {
        let ramp = F32x16::ramp(0.0);
        for cut in 0..=LANES as u32 {
            let below = ramp.lt(F32x16::splat(cut as f32));
            assert_eq!(below.bits(), (1u64 << cut) as u32 - 1, "{cut}");
            assert_eq!((!below).bits(), !((1u64 << cut) as u32 - 1) & 0xffff, "{cut}");
        }
        let thirds = F32x16(std::array::from_fn(|i| (i % 3) as f32)).lt(F32x16::splat(1.0));
        assert_eq!(thirds.bits(), 0b1001_0010_0100_1001, "lanes 0, 3, ..., 15");
    }

    #[test]
    fn lazy_select_and_update_skip_when_no_lane_needs_them() {
        type Lazy = fn(M32x16, &mut dyn FnMut() -> F32x16, F32x16) -> F32x16;
        let select: Lazy = |m, then, otherwise| F32x16::lazy_select(m, then, otherwise);
        let update: Lazy = |m, then, otherwise| F32x16::lazy_update(m, then, otherwise);
        for lazy in [select, update] {
            let mut ran = false;
            let mut then = || {
                ran = true;
                F32x16::splat(1.0)
            };
            assert_eq!(lazy(M32x16::splat(false), &mut then, F32x16::splat(2.0)), F32x16::splat(2.0));
            assert!(!ran);
        }
        let some = F32x16::ramp(0.0).lt(F32x16::splat(1.0));
        let r = F32x16::lazy_select(
            some,
            || (F32x16::splat(1.0), U32x16::splat(7)),
            (F32x16::splat(2.0), U32x16::splat(9)),
        );
        assert_eq!(r.0.0[0], 1.0);
        assert_eq!(r.0.0[1], 2.0);
        assert_eq!(r.1.0[0], 7);
        assert_eq!(r.1.0[5], 9);
        // An update with one lane set takes all of `then` (the other lanes' by its contract).
        let r = F32x16::lazy_update(some, || F32x16::ramp(10.0), F32x16::splat(2.0));
        assert_eq!(r, F32x16::ramp(10.0));
    }

    struct Sum;
    impl LaneKernel for Sum {
        type Output = f32;
        #[inline(always)]
        fn run(self) -> f32 {
            let x = F32x16::ramp(1.0).sqrt().sin();
            x.0.iter().sum()
        }
    }

    #[test]
    fn dispatch_wide_runs_only_with_wide_vectors() {
        struct Twice(f32);
        impl LaneKernel for Twice {
            type Output = f32;
            #[inline(always)]
            fn run(self) -> f32 {
                (F32x16::splat(self.0) * 2.0).0[3]
            }
        }
        match dispatch_wide(Twice(1.5)) {
            Ok(v) => assert!((Isa::active() != Isa::Baseline || !WIDE_COPIES) && v == 3.0),
            Err(Twice(x)) => assert!(Isa::active() == Isa::Baseline && WIDE_COPIES && x == 1.5),
        }
    }

    #[test]
    fn out_of_line_gives_the_inline_bits() {
        struct Routines;
        homes! { routines => Routines }
        struct Routine(F32x16);
        impl LaneKernel for Routine {
            type Output = F32x16;
            #[inline(always)]
            fn run(self) -> F32x16 {
                (self.0 * 3.0).sqrt().sin()
            }
        }
        struct Caller;
        impl LaneKernel for Caller {
            type Output = (F32x16, F32x16);
            #[inline(always)]
            fn run(self) -> (F32x16, F32x16) {
                let x = F32x16::ramp(0.5);
                (Routine(x).run(), F32x16::out_of_line::<Routines, _>(Routine(x)))
            }
        }
        for isa in [Isa::Baseline, Isa::Avx2, Isa::Avx512] {
            let (inline, called) = dispatch_on(isa, Caller);
            assert_eq!(inline.to_bits(), called.to_bits(), "{isa:?}");
            assert_ne!(called, F32x16::splat(0.0));
        }
    }

    #[test]
    fn every_isa_gives_the_same_bits() {
        let base = dispatch_on(Isa::Baseline, Sum);
        for isa in [Isa::Avx2, Isa::Avx512] {
            assert_eq!(dispatch_on(isa, Sum).to_bits(), base.to_bits(), "{isa:?}");
        }
    }
}
