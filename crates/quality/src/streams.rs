//! The sequences of hash values the lattice actually draws, as streams of 32-bit words: cells
//! one after another along x, along y, along the diagonal, and one cell across seeds. A hash
//! that is random along each of these is what a texture needs; a counter-based generator is
//! tested the same way.

use crate::hashes::CellHash;

/// Which cells, in order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Stream {
    /// Cells `(i, 0)`, seed 0.
    AlongX,
    /// Cells `(0, i)`, seed 0.
    AlongY,
    /// Cells `(i, i)`, seed 0.
    Diagonal,
    /// Cell `(0, 0)` under seed `i`.
    Seeds,
}

impl Stream {
    /// Every stream.
    pub const ALL: [Stream; 4] = [Stream::AlongX, Stream::AlongY, Stream::Diagonal, Stream::Seeds];

    /// Its name in tables.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Stream::AlongX => "along x",
            Stream::AlongY => "along y",
            Stream::Diagonal => "diagonal",
            Stream::Seeds => "across seeds",
        }
    }

    /// The `i`-th word of the stream under `hash`. Coordinates run from -2^31 upwards, so a
    /// stream passes the origin half way through its 2^32 words.
    #[must_use]
    pub fn word(self, hash: CellHash, i: u32) -> u32 {
        let c = i.wrapping_add(1 << 31);
        match self {
            Stream::AlongX => hash.of(c, 0, 0),
            Stream::AlongY => hash.of(0, c, 0),
            Stream::Diagonal => hash.of(c, c, 0),
            Stream::Seeds => hash.of(0, 0, i),
        }
    }

    /// Writes words `from..from + n` to `out` as little-endian bytes, every bit of each or only
    /// its top 24 (three bytes a word).
    pub fn write(
        self,
        hash: CellHash,
        (from, n): (u32, u32),
        bits: Bits,
        out: &mut impl std::io::Write,
    ) -> std::io::Result<()> {
        let mut buf = Vec::with_capacity(1 << 16);
        for i in 0..n {
            let bytes = self.word(hash, from.wrapping_add(i)).to_le_bytes();
            buf.extend_from_slice(match bits {
                Bits::Whole => &bytes,
                Bits::Top24 => &bytes[1..],
            });
            if buf.len() >= 1 << 16 {
                out.write_all(&buf)?;
                buf.clear();
            }
        }
        out.write_all(&buf)
    }
}

/// Which bits of each word a stream carries.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Bits {
    /// All 32.
    Whole,
    /// The top 24: what the lattice makes a coordinate in `[0, 1)` of.
    Top24,
}

/// Pearson's chi-square statistic of the top `bits` bits of `n` stream words against the
/// uniform distribution (`2^bits` bins), and its degrees of freedom.
#[must_use]
pub fn chi_square(hash: CellHash, stream: Stream, n: u32, bits: u32) -> (f64, usize) {
    let bins = 1usize << bits;
    let mut counts = vec![0u64; bins];
    for i in 0..n {
        counts[(stream.word(hash, i) >> (32 - bits)) as usize] += 1;
    }
    let expected = f64::from(n) / bins as f64;
    let chi: f64 = counts.iter().map(|&c| (c as f64 - expected).powi(2) / expected).sum();
    (chi, bins - 1)
}

/// The chi-square value with `dof` degrees of freedom that is exceeded as often as a standard
/// normal exceeds `z` (the Wilson–Hilferty approximation), for bounds in tests.
#[must_use]
pub fn chi_square_quantile(dof: usize, z: f64) -> f64 {
    let k = dof as f64;
    let t = 1.0 - 2.0 / (9.0 * k) + z * (2.0 / (9.0 * k)).sqrt();
    k * t * t * t
}
