//! Integer hashes of lattice cells: `pcg3d` and `pcg4d` (Jarzynski & Olano, "Hash Functions
//! for GPU Rendering", JCGT 2020), with wrapping `u32` arithmetic only, so every executor —
//! scalar, lanes, WGSL — gets the same bits.

use worley_shade::{Real, Tuple, Uint, array};

const MUL: u32 = 1_664_525;
const ADD: u32 = 1_013_904_223;

/// A round of a pcg hash, step by step: `(i, j, k)` is `v[i] += v[j] * v[k]`. pcg3d's (the
/// round's last entry unused) and pcg4d's.
type Round = [(usize, usize, usize); 4];
const PCG3D: Round = [(0, 1, 2), (1, 2, 0), (2, 0, 1), (0, 0, 0)];
const PCG4D: Round = [(0, 1, 3), (1, 2, 0), (2, 0, 1), (3, 1, 2)];

/// The LCG step every pcg hash starts with.
#[inline(always)]
fn lcg<U: Uint, const W: usize>(v: [U; W]) -> [U; W] {
    array(
        #[inline(always)]
        |i| v[i] * U::splat(MUL) + U::splat(ADD),
    )
}

/// Steps `from..to` of `round` applied to `v`.
#[inline(always)]
fn steps<U: Uint, const W: usize>(v: [U; W], round: &Round, (from, to): (usize, usize)) -> [U; W] {
    let mut v = v;
    for &(i, j, k) in &round[from..to] {
        v[i] = v[i] + v[j] * v[k];
    }
    v
}

/// The rest of a pcg hash of `words` words from state `v`, in which the LCG step and the first
/// `done` steps of the first round are applied (words of `v` past `words` are left as
/// constants).
#[inline(always)]
fn finish<U: Uint, const W: usize>(v: [U; W], round: &Round, (done, words): (usize, usize)) -> [U; W] {
    let v = steps(v, round, (done, words));
    let v = array(
        #[inline(always)]
        |i| if i < words { v[i] ^ v[i].shr(16) } else { v[i] },
    );
    steps(v, round, (0, words))
}

/// `pcg3d`: three 32-bit words to three well-mixed words.
#[inline(always)]
#[must_use]
pub fn pcg3d<U: Uint>(v: [U; 3]) -> [U; 3] {
    finish(lcg(v), &PCG3D, (0, 3))
}

/// `pcg4d`: four 32-bit words to four well-mixed words.
#[inline(always)]
#[must_use]
pub fn pcg4d<U: Uint>(v: [U; 4]) -> [U; 4] {
    finish(lcg(v), &PCG4D, (0, 4))
}

/// The constant words a cell's hash takes beside its `D` coordinates.
const CELL_WORDS: [u32; 2] = [0x632b_e59b, 0x85eb_ca6b];

/// The hash a `D`-dimensional cell takes (pcg3d up to 2D, pcg4d above), with how many of its
/// words there are and how many steps of its first round are affine in the cell's
/// coordinates (one factor of their product is a constant word): those, with the LCG step,
/// [`Near`] computes once for many cells.
const fn cell_round(d: usize) -> (&'static Round, usize, usize) {
    match d {
        1 | 2 => (&PCG3D, 3, 2),
        3 => (&PCG4D, 4, 1),
        _ => (&PCG4D, 4, 0),
    }
}

/// The words hashed for `cell`: its coordinates, then constants (the fourth unused up to 2D).
#[inline(always)]
fn cell_words<U: Uint, const D: usize>(cell: Tuple<U, D>) -> [U; 4] {
    array(
        #[inline(always)]
        |i| if i < D { cell.0[i] } else { U::splat(CELL_WORDS[(i - D) % 2]) },
    )
}

/// A cell's hash state after the steps that are affine in its coordinates (which [`hashed`]
/// finishes).
#[inline(always)]
pub(crate) fn affine_state<U: Uint, const D: usize>(cell: Tuple<U, D>) -> [U; 4] {
    let (round, _, affine) = cell_round(D);
    steps(lcg(cell_words(cell)), round, (0, affine))
}

/// The centred uniforms ([`centred`]) and id of a cell from its finished hash words.
#[inline(always)]
fn cell_values<R: Real, const D: usize>(h: [R::U; 4]) -> (Tuple<R, D>, R::U) {
    let u = Tuple::from_fn(
        #[inline(always)]
        |i| centred::<R>(h[i]),
    );
    let id = match D {
        1 => h[1],
        2 => h[2],
        3 => h[3],
        _ => (h[0] ^ h[2].shr(15)) * R::U::splat(0x9e37_79b9) + (h[1] ^ h[3].shl(7)),
    };
    (u, id)
}

/// The finished hash of state `v` (see [`affine_state`]).
#[inline(always)]
fn finish_cell<U: Uint, const D: usize>(v: [U; 4]) -> [U; 4] {
    let (round, words, affine) = cell_round(D);
    finish(v, round, (affine, words))
}

/// `D` uniform values in `[0, 1)` for the jitter of the feature point of `cell`, and the cell's
/// 32-bit id. `cell` already includes the seed's offset.
#[inline(always)]
#[must_use]
pub fn cell_hash<R: Real, const D: usize>(cell: Tuple<R::U, D>) -> (Tuple<R, D>, R::U) {
    let (c, id) = hashed::<R, D>(affine_state(cell));
    (uniforms(c), id)
}

/// The uniforms in `[0, 1)` of centred steps ([`centred`]): [`unit`]'s values, bit for bit.
#[inline(always)]
fn uniforms<R: Real, const D: usize>(steps: Tuple<R, D>) -> Tuple<R, D> {
    steps.map(
        #[inline(always)]
        |s| s * STEP + 0.5,
    )
}

/// The size of [`centred`]'s steps: `2^-24` of a cell.
pub(crate) const STEP: f32 = 1.0 / 16_777_216.0;

/// Hash word `u`'s uniform ([`unit`]) less one half, in steps of [`STEP`]: a whole number in
/// `[-2^23, 2^23)`, exact in f32. A jitter's offset is then one multiplication by
/// `jitter * STEP`, with the bits of `jitter * (unit(u) - 1/2)`: scaling by a power of two is
/// exact (for a jitter of at least `2^-100`).
#[inline(always)]
pub(crate) fn centred<R: Real>(u: R::U) -> R {
    R::from_i32(u.shr(8) - R::U::splat(1 << 23))
}

/// The centred uniforms ([`centred`]) and id of the cell whose [`affine_state`] is `state`:
/// [`cell_hash`] before its uniforms are shifted into `[0, 1)`.
#[inline(always)]
pub(crate) fn hashed<R: Real, const D: usize>(state: [R::U; 4]) -> (Tuple<R, D>, R::U) {
    cell_values::<R, D>(finish_cell::<R::U, D>(state))
}

/// The cells around one, hashed: [`cell_hash`] of `base + o` for one `base` and small constant
/// offsets `o`, bit for bit, with the hash's affine part (the LCG step, and up to 3D the first
/// steps of the first round) computed once for `base`. Per cell that leaves one addition per
/// word of what was a multiplication and an addition or more: the hash is the search's main
/// cost, and a `3^d` search hashes `3^d` cells per sample.
///
/// It rests on wrapping arithmetic being a ring: an affine map `A` of the words has
/// `A(base + o) = A(base) + (A(o) - A(0))`, and the second part is a constant per offset
/// ([`offset_deltas`]).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Near<U, const D: usize>([U; 4]);

impl<U: Uint, const D: usize> Near<U, D> {
    /// The cells around `base` (which includes the seed's offset).
    #[inline(always)]
    pub(crate) fn new(base: Tuple<U, D>) -> Self {
        Near(affine_state(base))
    }

    /// The [`affine_state`] of `base + o`, given `o`'s entry of [`offset_deltas`].
    #[inline(always)]
    pub(crate) fn at(&self, delta: [u32; 4]) -> [U; 4] {
        array(
            #[inline(always)]
            |i| self.0[i] + U::splat(delta[i]),
        )
    }
}

/// Per offset `o`, `A(o) - A(0)` for the affine part `A` of a cell's hash (see [`Near`]), on
/// plain words: a constant table, so kernels spend nothing on it. [`affine_state`] on `u32`.
pub(crate) const fn offset_deltas<const D: usize, const N: usize>(offsets: &[[i32; D]; N]) -> [[u32; 4]; N] {
    const fn state(cell: &[u32; 4], d: usize) -> [u32; 4] {
        let (round, _, affine) = cell_round(d);
        let mut v = [0; 4];
        let mut i = 0;
        while i < 4 {
            let w = if i < d { cell[i] } else { CELL_WORDS[(i - d) % 2] };
            v[i] = w.wrapping_mul(MUL).wrapping_add(ADD);
            i += 1;
        }
        let mut s = 0;
        while s < affine {
            let (i, j, k) = round[s];
            v[i] = v[i].wrapping_add(v[j].wrapping_mul(v[k]));
            s += 1;
        }
        v
    }
    let zero = state(&[0; 4], D);
    let mut out = [[0; 4]; N];
    let mut n = 0;
    while n < N {
        let mut cell = [0; 4];
        let mut a = 0;
        while a < D {
            cell[a] = offsets[n][a] as u32;
            a += 1;
        }
        let at = state(&cell, D);
        let mut i = 0;
        while i < 4 {
            out[n][i] = at[i].wrapping_sub(zero[i]);
            i += 1;
        }
        n += 1;
    }
    out
}

/// The top 24 bits of `u` as a float in `[0, 1)`.
#[inline(always)]
#[must_use]
pub fn unit<R: Real>(u: R::U) -> R {
    R::from_i32(u.shr(8)) * STEP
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
    fn generic_pcg4d_is_the_published_formula() {
        let x = [0x1234_5678u32, 0x9abc_def0, 7, 0xffff_ffff].map(Wrapping);
        let mut r = x.map(|v| v * Wrapping(MUL) + Wrapping(ADD));
        r[0] += r[1] * r[3];
        r[1] += r[2] * r[0];
        r[2] += r[0] * r[1];
        r[3] += r[1] * r[2];
        r = r.map(|v| v ^ (v >> 16));
        r[0] += r[1] * r[3];
        r[1] += r[2] * r[0];
        r[2] += r[0] * r[1];
        r[3] += r[1] * r[2];
        assert_eq!(pcg4d(x), r);
    }

    /// The cell hash as first defined, word for word: what every image so far was made with.
    fn first_cell_hash<const D: usize>(c: [u32; D]) -> ([f32; D], u32) {
        let w = |v: u32| Wrapping(v);
        let (h, id): ([Wrapping<u32>; 4], Wrapping<u32>) = match D {
            1 => {
                let h = pcg3d([w(c[0]), w(0x632b_e59b), w(0x85eb_ca6b)]);
                ([h[0], h[1], h[2], w(0)], h[1])
            }
            2 => {
                let h = pcg3d([w(c[0]), w(c[1]), w(0x632b_e59b)]);
                ([h[0], h[1], h[2], w(0)], h[2])
            }
            3 => {
                let h = pcg4d([w(c[0]), w(c[1]), w(c[2]), w(0x632b_e59b)]);
                (h, h[3])
            }
            _ => {
                let h = pcg4d([w(c[0]), w(c[1]), w(c[2]), w(c[3])]);
                (h, (h[0] ^ (h[2] >> 15)) * w(0x9e37_79b9) + (h[1] ^ (h[3] << 7)))
            }
        };
        (std::array::from_fn(|i| unit::<f32>(h[i])), id.0)
    }

    fn check_dims<const D: usize, const N: usize>() {
        let offsets = crate::basis::block_offsets::<D, N>();
        let deltas = offset_deltas::<D, N>(&offsets);
        let mut rng = 0x2545_f491_u32;
        let mut next = || {
            rng = rng.wrapping_mul(747_796_405).wrapping_add(2_891_336_453);
            rng ^ (rng >> 13)
        };
        let edges = [0, 1, u32::MAX, u32::MAX - 1, 1 << 31];
        for t in 0..400 {
            let base: [u32; D] =
                std::array::from_fn(|a| if t < 25 { edges[(t / 5 + a * (t % 5)) % 5] } else { next() });
            let near = Near::<Wrapping<u32>, D>::new(Tuple(base.map(Wrapping)));
            for (o, delta) in offsets.iter().zip(&deltas) {
                let cell: [u32; D] = std::array::from_fn(|a| base[a].wrapping_add(o[a] as u32));
                let (c, id) = hashed::<f32, D>(near.at(*delta));
                let want = first_cell_hash(cell);
                let u = uniforms(c);
                assert_eq!((u.0, id.0), want, "{D}D base {base:?} offset {o:?}");
                let (u, id) = cell_hash::<f32, D>(Tuple(cell.map(Wrapping)));
                assert_eq!((u.0, id.0), want, "{D}D cell {cell:?}");
            }
        }
    }

    #[test]
    fn cells_around_one_hash_as_each_alone_and_as_first_defined() {
        check_dims::<1, 3>();
        check_dims::<1, 5>();
        check_dims::<2, 9>();
        check_dims::<2, 25>();
        check_dims::<3, 27>();
        check_dims::<3, 125>();
        check_dims::<4, 81>();
    }

    #[test]
    fn unit_values_cover_zero_to_one() {
        assert_eq!(unit::<f32>(Wrapping(0)), 0.0);
        assert!(unit::<f32>(Wrapping(u32::MAX)) < 1.0);
        assert!(unit::<f32>(Wrapping(u32::MAX)) > 0.999_999);
    }

    #[test]
    fn jitter_scaled_centred_steps_have_the_bits_of_jitter_times_unit_less_a_half() {
        let jitters = [1.0f32, 0.9, 2.0 / 3.0, 0.5, 0.123_456_7, 1e-20, 7.9e-31, 0.0];
        // Every 7th value of the top 24 bits (which are all that `unit` and `centred` read), and
        // the ends and middle.
        for top in (0..1u32 << 24).step_by(7).chain([(1 << 24) - 1, 1 << 23]) {
            let h = Wrapping(top << 8 | (top & 0xff));
            let c = centred::<f32>(h);
            assert_eq!(c, c.trunc(), "{top:#x}");
            assert!((-8_388_608.0..8_388_608.0).contains(&c), "{top:#x}");
            for jitter in jitters {
                let want = jitter * (unit::<f32>(h) - 0.5);
                assert_eq!((c * (jitter * STEP)).to_bits(), want.to_bits(), "{top:#x} jitter {jitter}");
            }
        }
    }
}
