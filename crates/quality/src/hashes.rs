//! The candidate hashes of a lattice cell `(x, y)` and a seed, each written once over
//! [`Real`]'s integer type so the same code runs in scalar Rust, in SIMD lanes and, recorded, on
//! the GPU. Wrapping 32-bit integer arithmetic only, except the permutation polynomial, which is
//! what older GLSL noise computes in floats.

use std::num::Wrapping;
use worley_cellular::hash::pcg3d;

use worley_shade::{Real, Uint};

/// A hash of a 2D cell and a seed to 32 bits.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CellHash {
    /// `pcg3d` of `(x, y, seed)` (Jarzynski & Olano 2020), first word: the project's default.
    Pcg3d,
    /// xxHash32 of the 12 bytes of `(x, y, seed)` (Collet).
    XxHash32,
    /// MurmurHash3's 32-bit block mixing of `(x, y, seed)` and its `fmix32` finaliser (Appleby).
    Murmur3,
    /// The permutation polynomial `(34 v + 1) v mod 289` nested over `x`, `y` and the seed, as
    /// in the GLSL simplex and cellular noise of McEwan et al. (2012); its output has only
    /// 289 values, spread here over 32 bits by multiplication.
    Perm289,
}

impl CellHash {
    /// Every candidate, the default first.
    pub const ALL: [CellHash; 4] =
        [CellHash::Pcg3d, CellHash::XxHash32, CellHash::Murmur3, CellHash::Perm289];

    /// Its name in tables.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            CellHash::Pcg3d => "pcg3d",
            CellHash::XxHash32 => "xxhash32",
            CellHash::Murmur3 => "murmur3",
            CellHash::Perm289 => "perm289",
        }
    }

    /// The hash of cell `(x, y)` under `seed`, in any executor.
    #[inline(always)]
    pub fn hash<R: Real>(self, x: R::U, y: R::U, seed: R::U) -> R::U {
        match self {
            CellHash::Pcg3d => pcg3d([x, y, seed])[0],
            CellHash::XxHash32 => xxhash32::<R::U>([x, y, seed]),
            CellHash::Murmur3 => murmur3::<R::U>([x, y, seed]),
            CellHash::Perm289 => perm289::<R>(x, y, seed),
        }
    }

    /// The scalar hash.
    #[must_use]
    pub fn of(self, x: u32, y: u32, seed: u32) -> u32 {
        self.hash::<f32>(Wrapping(x), Wrapping(y), Wrapping(seed)).0
    }
}

#[inline(always)]
fn rotl<U: Uint>(v: U, n: u32) -> U {
    v.shl(n) | v.shr(32 - n)
}

/// xxHash32 of three little-endian words, seed 0 (inputs shorter than 16 bytes skip the
/// stripes).
#[inline(always)]
fn xxhash32<U: Uint>(words: [U; 3]) -> U {
    const P2: u32 = 2_246_822_519;
    const P3: u32 = 3_266_489_917;
    const P4: u32 = 668_265_263;
    const P5: u32 = 374_761_393;
    let mut h = U::splat(P5.wrapping_add(12));
    for w in words {
        h = rotl(h + w * U::splat(P3), 17) * U::splat(P4);
    }
    h = h ^ h.shr(15);
    h = h * U::splat(P2);
    h = h ^ h.shr(13);
    h = h * U::splat(P3);
    h ^ h.shr(16)
}

/// MurmurHash3 x86_32 of three words, seed 0.
#[inline(always)]
fn murmur3<U: Uint>(words: [U; 3]) -> U {
    const C1: u32 = 0xcc9e_2d51;
    const C2: u32 = 0x1b87_3593;
    let mut h = U::splat(0);
    for w in words {
        let k = rotl(w * U::splat(C1), 15) * U::splat(C2);
        h = rotl(h ^ k, 13) * U::splat(5) + U::splat(0xe654_6b64);
    }
    h = h ^ U::splat(12);
    h = h ^ h.shr(16);
    h = h * U::splat(0x85eb_ca6b);
    h = h ^ h.shr(13);
    h = h * U::splat(0xc2b2_ae35);
    h ^ h.shr(16)
}

/// `v mod 289` for `v` below 2^24, in floats as GLSL noise does it.
#[inline(always)]
fn mod289<R: Real>(v: R) -> R {
    v - (v * (1.0 / 289.0)).floor() * 289.0
}

#[inline(always)]
fn permute<R: Real>(v: R) -> R {
    mod289((v * 34.0 + 1.0) * v)
}

/// The nested permutation polynomial over the low bits of the inputs (older GLSL noise reduces
/// coordinates mod 289 first), scaled to 32 bits.
#[inline(always)]
fn perm289<R: Real>(x: R::U, y: R::U, seed: R::U) -> R::U {
    let low = |v: R::U| mod289(R::from_u32(v & R::U::splat(0xff_ffff)));
    let p = permute(permute(permute(low(x)) + low(y)) + low(seed));
    // 289 values spread over 32 bits: 2^32 / 289 = 14861506.5...
    p.to_u32() * R::U::splat(14_861_506)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn xxhash32_matches_the_reference() {
        // xxHash32 of the 12 bytes 00..0b (three words 0x03020100, 0x07060504, 0x0b0a0908),
        // seed 0, from the reference implementation.
        let h = CellHash::XxHash32.of(0x0302_0100, 0x0706_0504, 0x0b0a_0908);
        assert_eq!(h, reference_xxh32(&(0u8..12).collect::<Vec<_>>()));
    }

    #[test]
    fn murmur3_matches_the_reference() {
        let bytes: Vec<u8> = [1u32, 2, 3].iter().flat_map(|w| w.to_le_bytes()).collect();
        assert_eq!(CellHash::Murmur3.of(1, 2, 3), reference_murmur3(&bytes));
    }

    #[test]
    fn perm289_has_289_values() {
        let mut seen = std::collections::HashSet::new();
        for x in 0..2000 {
            seen.insert(CellHash::Perm289.of(x, 7, 0));
        }
        assert!(seen.len() <= 289, "{}", seen.len());
        assert!(seen.len() > 200, "{}", seen.len());
    }

    /// The byte-oriented xxHash32 for short inputs, written from the specification.
    fn reference_xxh32(input: &[u8]) -> u32 {
        let mut h = 374_761_393u32.wrapping_add(input.len() as u32);
        for c in input.chunks_exact(4) {
            let w = u32::from_le_bytes([c[0], c[1], c[2], c[3]]);
            h = h.wrapping_add(w.wrapping_mul(3_266_489_917)).rotate_left(17).wrapping_mul(668_265_263);
        }
        h ^= h >> 15;
        h = h.wrapping_mul(2_246_822_519);
        h ^= h >> 13;
        h = h.wrapping_mul(3_266_489_917);
        h ^ (h >> 16)
    }

    /// MurmurHash3 x86_32 for whole blocks, written from the reference.
    fn reference_murmur3(input: &[u8]) -> u32 {
        let mut h = 0u32;
        for c in input.chunks_exact(4) {
            let k = u32::from_le_bytes([c[0], c[1], c[2], c[3]])
                .wrapping_mul(0xcc9e_2d51)
                .rotate_left(15)
                .wrapping_mul(0x1b87_3593);
            h = (h ^ k).rotate_left(13).wrapping_mul(5).wrapping_add(0xe654_6b64);
        }
        h ^= input.len() as u32;
        h ^= h >> 16;
        h = h.wrapping_mul(0x85eb_ca6b);
        h ^= h >> 13;
        h = h.wrapping_mul(0xc2b2_ae35);
        h ^ (h >> 16)
    }
}
