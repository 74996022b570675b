//! Helpers shared by the integration tests.

use worley_shade::ScalarType;

/// Whether two words are the same value: identical bits, except that any NaN matches any NaN
/// (IEEE 754 and Rust leave NaN payloads open).
pub fn same(ty: ScalarType, a: u32, b: u32) -> bool {
    a == b || ty == ScalarType::F32 && f32::from_bits(a).is_nan() && f32::from_bits(b).is_nan()
}

/// A deterministic stream of test inputs: specials first, then values spread over [-4, 4].
pub fn inputs(n: usize, salt: u32) -> Vec<f32> {
    let specials = [0.0, -0.0, 1.0, -1.0, 0.5, 1e-6, -3.75, 2.0, 1e4, -1e4, 0.999_999_9, 3.0];
    let mut state = 0x9e37_79b9u32 ^ salt.wrapping_mul(0x85eb_ca6b);
    (0..n)
        .map(|i| {
            if i < specials.len() {
                return specials[(i + salt as usize) % specials.len()];
            }
            state ^= state << 13;
            state ^= state >> 17;
            state ^= state << 5;
            (state >> 8) as f32 / (1u32 << 24) as f32 * 8.0 - 4.0
        })
        .collect()
}
