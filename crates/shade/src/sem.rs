//! The one definition of every primitive operation on a single lane.
//!
//! The scalar `f32` executor, the SIMD lanes, constant folding and the `eval` interpreter all
//! call these functions, so they agree bit for bit. Each is exact in IEEE 754 arithmetic (or an
//! integer operation), which is why the same bits come out whatever instruction set runs them.

/// `a < b ? a : b`: the `minps` rule, so SIMD code compiles to one instruction.
#[inline(always)]
pub(crate) fn min(a: f32, b: f32) -> f32 {
    if a < b { a } else { b }
}

/// `a > b ? a : b`: the `maxps` rule.
#[inline(always)]
pub(crate) fn max(a: f32, b: f32) -> f32 {
    if a > b { a } else { b }
}

/// Clears the sign bit.
#[inline(always)]
pub(crate) fn abs(a: f32) -> f32 {
    f32::from_bits(a.to_bits() & 0x7fff_ffff)
}

/// Largest f32 below 2^32.
const U32_MAX_F: f32 = 4_294_967_040.0;
/// Largest f32 below 2^31.
const I32_MAX_F: f32 = 2_147_483_520.0;

/// Truncates toward zero, saturating to `[0, 4294967040]`; NaN gives 0.
#[inline(always)]
pub(crate) fn u32_from_f32(a: f32) -> u32 {
    let c = min(max(a, 0.0), U32_MAX_F);
    // SAFETY: `c` is finite and within the range of u32 after the clamp (NaN became 0).
    unsafe { c.to_int_unchecked::<u32>() }
}

/// Truncates toward zero as a signed integer, saturating to `[-2^31, 2147483520]`, and returns
/// its two's-complement bits; NaN gives the lower bound, -2^31.
#[inline(always)]
pub(crate) fn i32_from_f32(a: f32) -> u32 {
    let c = min(max(a, -2_147_483_648.0), I32_MAX_F);
    // SAFETY: `c` is finite and within the range of i32 after the clamp (NaN became the lower
    // bound, because `max` returns its second operand when the compare fails).
    (unsafe { c.to_int_unchecked::<i32>() }) as u32
}

/// Reads `a` as a two's-complement signed integer and converts it to the nearest f32.
#[inline(always)]
pub(crate) fn f32_from_i32(a: u32) -> f32 {
    a as i32 as f32
}

/// Converts an unsigned integer to the nearest f32.
#[inline(always)]
pub(crate) fn f32_from_u32(a: u32) -> f32 {
    a as f32
}

/// A mask lane: all ones for true.
#[inline(always)]
pub(crate) fn mask(b: bool) -> u32 {
    (b as u32).wrapping_neg()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn min_max_follow_the_compare_select_rule() {
        assert_eq!(min(1.0, 2.0), 1.0);
        assert_eq!(max(1.0, 2.0), 2.0);
        // Ties and NaN pick the second operand, as x86 minps/maxps do.
        assert_eq!(min(-0.0, 0.0).to_bits(), 0.0f32.to_bits());
        assert_eq!(max(0.0, -0.0).to_bits(), (-0.0f32).to_bits());
        assert_eq!(min(f32::NAN, 3.0), 3.0);
        assert!(min(3.0, f32::NAN).is_nan());
    }

    #[test]
    fn conversions_truncate_and_saturate() {
        assert_eq!(u32_from_f32(3.9), 3);
        assert_eq!(u32_from_f32(-3.9), 0);
        assert_eq!(u32_from_f32(f32::NAN), 0);
        assert_eq!(u32_from_f32(1e20), 4_294_967_040);
        assert_eq!(i32_from_f32(-3.9) as i32, -3);
        assert_eq!(i32_from_f32(-1e20) as i32, i32::MIN);
        assert_eq!(i32_from_f32(1e20) as i32, 2_147_483_520);
        assert_eq!(i32_from_f32(f32::NAN) as i32, i32::MIN);
        assert_eq!(f32_from_i32((-5i32) as u32), -5.0);
        assert_eq!(f32_from_u32(u32::MAX), 4_294_967_296.0);
        assert_eq!(abs(-0.0).to_bits(), 0);
    }
}
