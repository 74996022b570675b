//! Integer hashes of lattice cells: `pcg3d` and `pcg4d` (Jarzynski & Olano, "Hash Functions
//! for GPU Rendering", JCGT 2020), with wrapping `u32` arithmetic only, so every executor —
//! scalar, lanes, WGSL — gets the same bits.

use worley_shade::{Real, Tuple, Uint, array};

const MUL: u32 = 1_664_525;
const ADD: u32 = 1_013_904_223;

/// `pcg3d`: three 32-bit words to three well-mixed words.
#[inline(always)]
#[must_use]
pub fn pcg3d<U: Uint>(v: [U; 3]) -> [U; 3] {
    let mut v: [U; _] = array(
        #[inline(always)]
        |i| v[i] * U::splat(MUL) + U::splat(ADD),
    );
    v[0] = v[0] + v[1] * v[2];
    v[1] = v[1] + v[2] * v[0];
    v[2] = v[2] + v[0] * v[1];
    v = array(
        #[inline(always)]
        |i| v[i] ^ v[i].shr(16),
    );
    v[0] = v[0] + v[1] * v[2];
    v[1] = v[1] + v[2] * v[0];
    v[2] = v[2] + v[0] * v[1];
    v
}

/// `pcg4d`: four 32-bit words to four well-mixed words.
#[inline(always)]
#[must_use]
pub fn pcg4d<U: Uint>(v: [U; 4]) -> [U; 4] {
    let mut v: [U; _] = array(
        #[inline(always)]
        |i| v[i] * U::splat(MUL) + U::splat(ADD),
    );
    v[0] = v[0] + v[1] * v[3];
    v[1] = v[1] + v[2] * v[0];
    v[2] = v[2] + v[0] * v[1];
    v[3] = v[3] + v[1] * v[2];
    v = array(
        #[inline(always)]
        |i| v[i] ^ v[i].shr(16),
    );
    v[0] = v[0] + v[1] * v[3];
    v[1] = v[1] + v[2] * v[0];
    v[2] = v[2] + v[0] * v[1];
    v[3] = v[3] + v[1] * v[2];
    v
}

/// The top 24 bits of `u` as a float in `[0, 1)`.
#[inline(always)]
#[must_use]
pub fn unit<R: Real>(u: R::U) -> R {
    R::from_i32(u.shr(8)) * (1.0 / 16_777_216.0)
}

/// `D` uniform values in `[0, 1)` for the jitter of the feature point of `cell`, and the cell's
/// 32-bit id. `cell` already includes the seed's offset.
#[inline(always)]
#[must_use]
pub fn cell_hash<R: Real, const D: usize>(cell: Tuple<R::U, D>) -> (Tuple<R, D>, R::U) {
    let k = |c: u32| R::U::splat(c);
    match D {
        1 => {
            let h = pcg3d([cell.0[0], k(0x632b_e59b), k(0x85eb_ca6b)]);
            (
                Tuple::from_fn(
                    #[inline(always)]
                    |i| unit::<R>(h[i]),
                ),
                h[1],
            )
        }
        2 => {
            let h = pcg3d([cell.0[0], cell.0[1], k(0x632b_e59b)]);
            (
                Tuple::from_fn(
                    #[inline(always)]
                    |i| unit::<R>(h[i]),
                ),
                h[2],
            )
        }
        3 => {
            let h = pcg4d([cell.0[0], cell.0[1], cell.0[2], k(0x632b_e59b)]);
            (
                Tuple::from_fn(
                    #[inline(always)]
                    |i| unit::<R>(h[i]),
                ),
                h[3],
            )
        }
        _ => {
            let h = pcg4d([cell.0[0], cell.0[1], cell.0[2], cell.0[3]]);
            let id = (h[0] ^ h[2].shr(15)) * k(0x9e37_79b9) + (h[1] ^ h[3].shl(7));
            (
                Tuple::from_fn(
                    #[inline(always)]
                    |i| unit::<R>(h[i]),
                ),
                id,
            )
        }
    }
}

/// The lattice offset a seed adds to every cell coordinate: seeds pick far-apart regions of one
/// infinite pattern.
#[inline(always)]
#[must_use]
pub fn seed_offset<U: Uint, const D: usize>(seed: U) -> Tuple<U, D> {
    let h = pcg4d([seed, U::splat(0x2545_f491), U::splat(0x9e37_79b9), U::splat(0x7f4a_7c15)]);
    // Keep offsets below 2^20 so cell coordinates stay exact in f32 (periodic wrapping).
    Tuple::from_fn(
        #[inline(always)]
        |i| h[i % 4].shr(12),
    )
}

/// Three random values in `[0, 1)` constant over the cell with id `id` (for tile colours).
#[inline(always)]
#[must_use]
pub fn cellnoise<R: Real>(id: R::U) -> Tuple<R, 3> {
    let h = pcg3d([id, id ^ R::U::splat(0x5bd1_e995), R::U::splat(0x27d4_eb2f)]);
    Tuple::from_fn(
        #[inline(always)]
        |i| unit::<R>(h[i]),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::num::Wrapping;

    #[test]
    fn generic_pcg3d_is_the_published_formula() {
        // The published GLSL, transcribed with plain wrapping integers, at (0, 0, 0).
        let v = pcg3d([Wrapping(0u32); 3]);
        let a = Wrapping(ADD);
        let mut r = [a, a, a];
        r[0] += r[1] * r[2];
        r[1] += r[2] * r[0];
        r[2] += r[0] * r[1];
        r = r.map(|x| x ^ (x >> 16));
        r[0] += r[1] * r[2];
        r[1] += r[2] * r[0];
        r[2] += r[0] * r[1];
        assert_eq!(v, r);
        assert_ne!(pcg3d([Wrapping(1u32), Wrapping(0), Wrapping(0)]), v);
    }

    #[test]
    fn unit_values_cover_zero_to_one() {
        assert_eq!(unit::<f32>(Wrapping(0)), 0.0);
        assert!(unit::<f32>(Wrapping(u32::MAX)) < 1.0);
        assert!(unit::<f32>(Wrapping(u32::MAX)) > 0.999_999);
    }
}
