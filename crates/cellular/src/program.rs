//! The basis functions recorded as a [`Program`], for the GPU and the `eval` interpreter.

use worley_shade::{Program, RecF32, RecU32, Recorder, ShadeError, Tuple};

use crate::basis::{Lattice, nearest, split};
use crate::noise::Noise;

/// Where a recorded program gets its sample points.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Input {
    /// One float position `p` (simple; precision falls with the distance from the origin).
    Position,
    /// An integer cell `cell` and a local offset `local` in `[0, 1)` (sharp everywhere).
    Split,
}

fn uniforms<const D: usize>(r: &mut Recorder, noise: &Noise) -> Lattice<RecF32, D> {
    let c = noise.config();
    // The search was planned for jitter up to the configured value: the range stops there.
    let jitter =
        r.float("jitter", c.jitter, 0.0..=c.jitter, "How far feature points stray from the cell centres.");
    let seed = noise.seed_offsets();
    let names = ["seed_x", "seed_y", "seed_z", "seed_w"];
    let period = c.period.clone().unwrap_or_else(|| vec![1; D]);
    let pnames = ["period_x", "period_y", "period_z", "period_w"];
    Lattice {
        jitter,
        seed: Tuple::from_fn(|i| r.int(names[i], seed[i], 0..=u32::MAX, "Cell offset chosen by the seed.")),
        period: Tuple::from_fn(|i| {
            if c.period.is_some() {
                r.float(pnames[i], period[i] as f32, 1.0..=1024.0, "Period of the lattice, in cells.")
            } else {
                <RecF32 as worley_shade::Real>::splat(1.0)
            }
        }),
        motion: None,
    }
}

fn record<const D: usize, const N: usize, const K: usize>(
    noise: &Noise,
    name: &str,
    input: Input,
) -> Result<Program, ShadeError> {
    Program::record(name, |r| {
        let (cell, local): (Tuple<RecU32, D>, Tuple<RecF32, D>) = match input {
            Input::Position => split(r.input::<Tuple<RecF32, D>>("p")),
            Input::Split => (r.input("cell"), r.input("local")),
        };
        let lat = uniforms::<D>(r, noise);
        let f = nearest::<RecF32, D, N, K>(noise.plan(), &lat, cell, local);
        let metric = noise.config().metric;
        r.output("distance", Tuple::<RecF32, K>::from_fn(|k| f[k].distance));
        r.output("id", Tuple::<RecU32, K>::from_fn(|k| f[k].id));
        for (k, feat) in f.iter().enumerate() {
            r.output(&format!("delta{}", k + 1), feat.delta);
            r.output(&format!("gradient{}", k + 1), feat.gradient(metric));
            r.output(&format!("cell{}", k + 1), feat.cell);
        }
        r.output("cellnoise", f[0].cellnoise());
    })
}

impl Noise {
    /// The basis functions as a recorded program named `name`: outputs `distance` (F1..Fk),
    /// `id`, then per point `delta{i}`, `gradient{i}`, `cell{i}`, and the nearest cell's
    /// `cellnoise`; uniforms `jitter`, `seed_*` and, when periodic, `period_*`.
    pub fn program(&self, name: &str, input: Input) -> Result<Program, ShadeError> {
        crate::noise::by_shape!(self.config().dims, self.config().k, record(self, name, input))
    }
}
