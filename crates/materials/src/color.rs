//! Colour ramps for shading code, and the sRGB encoding of rendered pixels.

use worley_shade::{Real, Vec3};

/// The colour at `t` of a ramp through `stops`, evenly spaced over `[0, 1]` (clamped).
#[inline(always)]
#[must_use]
pub fn ramp<R: Real, const N: usize>(t: R, stops: [Vec3<R>; N]) -> Vec3<R> {
    let x = t.clamp(R::zero(), R::one()) * (N - 1) as f32;
    let mut c = stops[0];
    for (i, &stop) in stops.iter().enumerate().skip(1) {
        let w = (x - (i - 1) as f32).clamp(R::zero(), R::one());
        c = c.mix(stop, w);
    }
    c
}

/// `palette[i]` for `i = floor(t * N)`, `t` in `[0, 1)`: a random pick when `t` is cellnoise.
#[inline(always)]
#[must_use]
pub fn pick<R: Real, const N: usize>(t: R, palette: [Vec3<R>; N]) -> Vec3<R> {
    let x = t * N as f32;
    let mut c = palette[0];
    for (i, &p) in palette.iter().enumerate().skip(1) {
        c = Vec3::select_all(x.ge(R::splat(i as f32)), p, c);
    }
    c
}

/// Linear light to the sRGB transfer curve, for display and 8/16-bit files.
#[must_use]
pub fn encode_srgb(linear: f32) -> f32 {
    let c = if linear.is_nan() { 0.0 } else { linear.clamp(0.0, 1.0) };
    if c <= 0.003_130_8 { c * 12.92 } else { 1.055 * c.powf(1.0 / 2.4) - 0.055 }
}

/// [`encode_srgb`] quantised to 8 bits.
#[must_use]
pub fn srgb8(linear: f32) -> u8 {
    (encode_srgb(linear) * 255.0 + 0.5) as u8
}

/// [`encode_srgb`] quantised to 16 bits.
#[must_use]
pub fn srgb16(linear: f32) -> u16 {
    (encode_srgb(linear) * 65535.0 + 0.5) as u16
}
