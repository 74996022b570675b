//! A fractal cellular material: octaves of F1, coloured and bump-mapped.

use worley_shade::Real;

use crate::cells::Cells;
use crate::color::ramp;
use crate::dual::Dual;
use crate::material::{Shaded, Shader};
use crate::params::Params;
use crate::view::{Surface, Texel, View};

/// Number of octaves.
const OCTAVES: u32 = 4;

/// Lumpy plaster: F1 summed over four octaves (each `lacunarity` times finer and `gain` times
/// weaker, on its own shifted lattice), as a colour ramp and as a height.
#[derive(Debug, Default)]
pub struct Fractal {
    cells: Cells<1>,
}

impl Shader for Fractal {
    const NAME: &'static str = "fractal";
    const DOC: &'static str =
        "Four octaves of F1, each finer and fainter: lumpy plaster, coloured and bump-mapped.";
    const CHANNELS: &'static [&'static str] = &["sum"];

    #[inline(always)]
    fn shade<R: Real>(&self, p: &mut impl Params<R>, view: &View<R>, t: &Texel<R>) -> Shaded<R> {
        let c = self.cells.declare(p, t, 2.0, 1.0);
        let gain = p.float("gain", 0.5, 0.0..=1.0, "Weight of each octave relative to the one before.");
        let lacunarity =
            p.float("lacunarity", 2.0, 1.25..=4.0, "Frequency of each octave relative to the one before.");
        let depth = p.float("depth", 0.25, 0.0..=2.0, "Height of the relief, in cells of the first octave.");
        let low = p.color("color_low", [0.08, 0.05, 0.03], "Colour of the hollows.");
        let mid = p.color("color_middle", [0.45, 0.30, 0.18], "Colour halfway up.");
        let high = p.color("color_high", [0.90, 0.85, 0.75], "Colour of the tops.");
        let mut sum = Dual::constant(R::zero());
        let (mut weight, mut freq, mut total) = (R::one(), R::one(), R::zero());
        for octave in 0..OCTAVES {
            let f1 = self.cells.nearest(&c, t.uv * freq, octave)[0];
            // d/duv of F1(freq * uv) in first-octave cells: gradient times freq.
            let d = Dual { value: f1.distance, grad: f1.gradient(Cells::<1>::METRIC) * freq };
            sum = sum + d.scale(weight);
            total = total + weight;
            weight = weight * gain;
            freq = freq * lacunarity;
        }
        let height = sum.scale(total.recip());
        let surface = Surface {
            albedo: ramp(height.value * 1.6, [low, mid, high]),
            slope: height.grad * depth,
            gloss: R::splat(0.05),
            shininess: R::splat(8.0),
            channels: [height.value, R::zero(), R::zero(), R::zero()],
        };
        Shaded::lit(view, t, &surface, true)
    }
}
