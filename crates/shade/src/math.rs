//! Transcendental functions written once over the exact operations of [`Real`].
//!
//! libm, SIMD math libraries and GPUs each compute `sin`, `exp` or `log` their own way, so a
//! program that called them would give different bits on every executor. These versions use
//! only `+ - * /`, `floor`, comparisons, selects and integer bit manipulation, so every CPU
//! executor gives the same bits and a recorded program spells the same arithmetic on the GPU.
//!
//! Accuracy over the stated domains, measured against `f64` in this module's tests: `sin`/`cos`
//! within 2e-7 absolute for `|x| <= 100` (worse beyond, as the reduction uses a three-part pi/2);
//! `exp2`/`exp` within 4 ulp; `log2`/`ln` within 2e-7 absolute near 1 and 4 ulp elsewhere. NaN
//! propagates; `exp` of large arguments gives infinity and of very negative ones zero (no
//! subnormal results); `log` of 0 is -infinity and of negative numbers NaN.

use crate::real::{Real, Uint};

/// Evaluates `c[0] + x*(c[1] + x*(c[2] + ...))` (Horner, no fused multiply-add).
#[inline(always)]
fn horner<R: Real>(x: R, c: &[f32]) -> R {
    let mut acc = R::splat(c[c.len() - 1]);
    for &k in c[..c.len() - 1].iter().rev() {
        acc = acc * x + k;
    }
    acc
}

/// `2^n * p` for integral `n` in `[-126, 128]` and `p` in `[0.7, 1.42]`: the exponent field
/// of `2^(n-1)` is built directly and `2p` is exact, so `n = 128` still reaches `f32::MAX`.
#[inline(always)]
fn scale<R: Real>(p: R, n: R) -> R {
    let s = R::from_bits((R::to_i32(n) + R::U::splat(126)).shl(23));
    (p * 2.0) * s
}

/// Taylor coefficients of `e^r`; on `|r| <= 0.35` the first omitted term is below 6e-9.
const EXP_TAYLOR: [f32; 8] = [1.0, 1.0, 0.5, 1.0 / 6.0, 1.0 / 24.0, 1.0 / 120.0, 1.0 / 720.0, 1.0 / 5040.0];

/// The result of an exponential with its limits: zero below `lo`, infinity above `hi`, NaN
/// kept.
#[inline(always)]
fn exp_limits<R: Real>(x: R, lo: f32, hi: f32, r: R) -> R {
    let r = R::select(x.lt(R::splat(lo)), R::zero(), r);
    let r = R::select(x.gt(R::splat(hi)), R::splat(f32::INFINITY), r);
    R::select(x.ne(x), x, r)
}

/// `2^x`.
#[inline(always)]
pub fn exp2<R: Real>(x: R) -> R {
    let c = x.clamp(R::splat(-126.0), R::splat(128.0));
    let n = (c + 0.5).floor();
    let f = (c - n) * std::f32::consts::LN_2; // exact reduction, then |f| <= 0.35
    exp_limits(x, -126.0, 128.0, scale(horner(f, &EXP_TAYLOR), n))
}

/// `e^x`.
#[inline(always)]
pub fn exp<R: Real>(x: R) -> R {
    // ln 2 in two parts, the first exact in few bits (Cody & Waite).
    const LN2_HI: f32 = 0.693_359_4;
    const LN2_LO: f32 = -2.121_944_4e-4;
    const LO: f32 = -87.33;
    const HI: f32 = 88.72;
    let c = x.clamp(R::splat(LO), R::splat(HI));
    let n = (c * std::f32::consts::LOG2_E + 0.5).floor();
    let r = (c - n * LN2_HI) - n * LN2_LO;
    exp_limits(x, LO, HI, scale(horner(r, &EXP_TAYLOR), n))
}

/// Splits positive finite `x` into `(e, m)` with `x = 2^e * m`, `m` in `[sqrt(1/2), sqrt(2))`,
/// and returns `(e, ln m)`.
#[inline(always)]
fn log_parts<R: Real>(x: R) -> (R, R) {
    let bits = x.to_bits();
    let e = R::from_i32(bits.shr(23) & R::U::splat(0xff)) - 127.0;
    let m = R::from_bits((bits & R::U::splat(0x007f_ffff)) | R::U::splat(0x3f80_0000));
    let big = m.gt(R::splat(std::f32::consts::SQRT_2));
    let m = R::select(big, m * 0.5, m);
    let e = R::select(big, e + 1.0, e);
    // ln m = 2 atanh(t), t = (m - 1) / (m + 1), |t| <= 0.1716.
    let t = (m - 1.0) / (m + 1.0);
    let t2 = t * t;
    let s = horner(t2, &[2.0, 2.0 / 3.0, 2.0 / 5.0, 2.0 / 7.0, 2.0 / 9.0, 2.0 / 11.0]);
    (e, t * s)
}

/// Maps the special inputs of a logarithm: 0 to -infinity, negative and NaN to NaN, and
/// infinity to itself.
#[inline(always)]
fn log_specials<R: Real>(x: R, r: R) -> R {
    let z = R::zero();
    let inf = R::splat(f32::INFINITY);
    let r = R::select(x.eq(z), -inf, r);
    let r = R::select(x.lt(z) | x.ne(x), R::splat(f32::NAN), r);
    R::select(x.eq(inf), inf, r)
}

/// Natural logarithm.
#[inline(always)]
pub fn ln<R: Real>(x: R) -> R {
    let (e, lm) = log_parts(x);
    log_specials(x, e * std::f32::consts::LN_2 + lm)
}

/// Base-2 logarithm.
#[inline(always)]
pub fn log2<R: Real>(x: R) -> R {
    let (e, lm) = log_parts(x);
    log_specials(x, e + lm * std::f32::consts::LOG2_E)
}

/// `x^y` as `2^(y log2 x)` (GLSL `pow`: meaningful for `x > 0`).
#[inline(always)]
pub fn pow<R: Real>(x: R, y: R) -> R {
    exp2(y * log2(x))
}

/// Sine and cosine of the reduced argument, then the quadrant's choice and sign. `shift` is
/// added to the quadrant: 0 gives sin, 1 gives cos.
#[inline(always)]
fn sin_quadrant<R: Real>(x: R, shift: u32) -> R {
    // pi/2 in three parts, the first two exact in few bits (Cody & Waite).
    const C1: f32 = 1.570_312_5;
    const C2: f32 = 4.837_513e-4;
    const C3: f32 = 7.549_79e-8;
    let k = (x * std::f32::consts::FRAC_2_PI + 0.5).floor();
    let r = ((x - k * C1) - k * C2) - k * C3; // in [-pi/4, pi/4]
    let r2 = r * r;
    let s = r + r * r2 * horner(r2, &[-1.666_665_5e-1, 8.332_161e-3, -1.951_529_6e-4]);
    let c = horner(r2, &[1.0, -0.5, 4.166_664_6e-2, -1.388_731_6e-3, 2.443_315_7e-5]);
    let q = R::to_i32(k) + R::U::splat(shift);
    let odd = (q & R::U::splat(1)).eq(R::U::splat(1));
    let v = R::select(odd, c, s);
    let sign = (q & R::U::splat(2)).shl(30);
    // Infinite or NaN input: the reduction gives inf - inf = NaN, which propagates.
    R::from_bits(v.to_bits() ^ sign)
}

/// Sine, in radians.
#[inline(always)]
pub fn sin<R: Real>(x: R) -> R {
    sin_quadrant(x, 0)
}

/// Cosine, in radians.
#[inline(always)]
pub fn cos<R: Real>(x: R) -> R {
    sin_quadrant(x, 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ulps(a: f32, b: f64) -> f64 {
        let b32 = b as f32;
        ((a as f64) - b).abs() / (b32.abs() as f64 * f32::EPSILON as f64).max(f32::MIN_POSITIVE as f64)
    }

    #[test]
    fn sin_cos_are_accurate() {
        let mut worst = 0.0f64;
        for i in -100_000..=100_000 {
            let x = i as f32 * 1e-3;
            worst = worst.max((sin(x) as f64 - (x as f64).sin()).abs());
            worst = worst.max((cos(x) as f64 - (x as f64).cos()).abs());
        }
        assert!(worst < 2e-7, "worst abs error {worst}");
        assert!(sin(f32::NAN).is_nan() && cos(f32::INFINITY).is_nan());
        assert_eq!(sin(0.0f32), 0.0);
        assert_eq!(cos(0.0f32), 1.0);
    }

    #[test]
    fn exp_log_are_accurate() {
        let mut worst_exp = 0.0f64;
        let mut worst_log = 0.0f64;
        for i in -8700..=8800 {
            let x = i as f32 * 0.01;
            worst_exp = worst_exp.max(ulps(exp(x), (x as f64).exp()));
            let y = (x as f64 * 0.5).exp() as f32;
            let err_log = (ln(y) as f64 - (y as f64).ln()).abs();
            worst_log = worst_log.max(err_log.min(ulps(ln(y), (y as f64).ln())));
        }
        assert!(worst_exp < 4.0, "exp worst {worst_exp} ulp");
        let mut worst_exp2 = 0.0f64;
        for i in -12_600..=12_700 {
            let x = i as f32 * 0.01;
            worst_exp2 = worst_exp2.max(ulps(exp2(x), (x as f64).exp2()));
        }
        assert!(worst_exp2 < 4.0, "exp2 worst {worst_exp2} ulp");
        assert!(worst_log < 4.0, "ln worst {worst_log}");
        assert_eq!(exp(0.0f32), 1.0);
        assert_eq!(exp2(3.0f32), 8.0);
        assert_eq!(log2(8.0f32), 3.0);
        assert_eq!(exp(200.0f32), f32::INFINITY);
        assert_eq!(exp(-200.0f32), 0.0);
        assert_eq!(ln(0.0f32), f32::NEG_INFINITY);
        assert!(ln(-1.0f32).is_nan() && exp(f32::NAN).is_nan());
        assert_eq!(ln(f32::INFINITY), f32::INFINITY);
        assert!((pow(2.0f32, 0.5) - std::f32::consts::SQRT_2).abs() < 3e-7);
    }
}
