//! The avalanche test: flip one input bit and see which output bits flip. For a good hash each
//! of the 32 output bits flips with probability 1/2 whatever input bit changed; the bias matrix
//! holds `P(output bit j flips | input bit i flipped) - 1/2` for the 96 input bits of `(x, y,
//! seed)`.
//!
//! The lattice uses the top 24 bits of a word for a coordinate in `[0, 1)`, and cell
//! coordinates (seed offsets included) stay below 2^20 in magnitude, so [`LATTICE_INPUTS`] to
//! [`LATTICE_OUTPUTS`] is the part of the matrix a texture depends on.

use worley_cellular::oracle::Rng;

use crate::hashes::CellHash;

/// Input bits: 32 each of x, y and the seed.
pub const INPUT_BITS: usize = 96;
/// The input bits of each word that vary between nearby cells.
pub const LATTICE_INPUTS: std::ops::Range<usize> = 0..20;
/// The output bits the lattice's coordinates are made of.
pub const LATTICE_OUTPUTS: std::ops::Range<usize> = 8..32;

/// The bias of every (input bit, output bit) pair over `trials` random inputs.
#[derive(Clone, Debug, PartialEq)]
pub struct Avalanche {
    /// `bias[i][j]`: how far from 1/2 the flip rate of output bit `j` is when input bit `i`
    /// flips (from -1/2 to 1/2).
    pub bias: Vec<[f64; 32]>,
    /// Random inputs tried.
    pub trials: u32,
}

impl Avalanche {
    /// Measures `hash` over `trials` random inputs.
    #[must_use]
    pub fn measure(hash: CellHash, trials: u32, seed: u64) -> Avalanche {
        let mut rng = Rng(seed);
        let mut flips = vec![[0u32; 32]; INPUT_BITS];
        for _ in 0..trials {
            let input = [rng.bits() as u32, rng.bits() as u32, rng.bits() as u32];
            let h = hash.of(input[0], input[1], input[2]);
            for (i, row) in flips.iter_mut().enumerate() {
                let mut flipped = input;
                flipped[i / 32] ^= 1 << (i % 32);
                let d = h ^ hash.of(flipped[0], flipped[1], flipped[2]);
                for (j, f) in row.iter_mut().enumerate() {
                    *f += (d >> j) & 1;
                }
            }
        }
        let bias = flips.iter().map(|row| row.map(|f| f64::from(f) / f64::from(trials) - 0.5)).collect();
        Avalanche { bias, trials }
    }

    /// The largest absolute bias.
    #[must_use]
    pub fn worst(&self) -> f64 {
        self.worst_where(0..32, 0..32)
    }

    /// The largest absolute bias from the input bits `inputs` of each of x, y and the seed to
    /// the output bits `outputs`.
    #[must_use]
    pub fn worst_where(&self, inputs: std::ops::Range<usize>, outputs: std::ops::Range<usize>) -> f64 {
        self.bias
            .iter()
            .enumerate()
            .filter(|(i, _)| inputs.contains(&(i % 32)))
            .flat_map(|(_, row)| row[outputs.clone()].iter())
            .fold(0.0, |m, b| m.max(b.abs()))
    }

    /// The mean absolute bias.
    #[must_use]
    pub fn mean(&self) -> f64 {
        self.bias.iter().flatten().map(|b| b.abs()).sum::<f64>() / (INPUT_BITS * 32) as f64
    }

    /// The largest absolute bias a perfect hash would show by chance about once in a thousand
    /// matrices of `trials` trials (a normal bound over the 3072 cells: 5.1 standard errors).
    #[must_use]
    pub fn chance(trials: u32) -> f64 {
        5.1 * 0.5 / f64::from(trials).sqrt()
    }
}
