//! (d) Hammered metal: a dent around every feature point, shiny.

use worley_shade::Real;

use crate::cells::Cells;
use crate::dual::Dual;
use crate::material::{Shaded, Shader};
use crate::params::Params;
use crate::view::{Surface, Texel, View};

/// Hammered copper: the height is F1 squared (a round dent at every feature point, ridges where
/// dents meet), its normal from F1's analytic gradient, under a tight highlight.
#[derive(Debug, Default)]
pub struct Hammered {
    cells: Cells<2>,
}

impl Shader for Hammered {
    const NAME: &'static str = "hammered";
    const DOC: &'static str =
        "Hammered copper: a dent at every feature point, bump-mapped from F1's gradient, glossy (paper, d).";
    const CHANNELS: &'static [&'static str] = &["f1", "f2", "height"];

    #[inline(always)]
    fn shade<R: Real>(&self, p: &mut impl Params<R>, view: &View<R>, t: &Texel<R>) -> Shaded<R> {
        let c = self.cells.declare(p, t, 7.0, 1.0);
        let f = self.cells.nearest(&c, t.uv, 0);
        let metric = Cells::<2>::METRIC;
        let (f1, f2) = (Dual::feature(&f[0], metric), Dual::feature(&f[1], metric));
        let depth = p.float("depth", 0.35, 0.0..=2.0, "Depth of the dents, in cells.");
        let gloss = p.float("gloss", 0.9, 0.0..=2.0, "Strength of the highlight.");
        let shininess = p.float("shininess", 90.0, 1.0..=400.0, "Tightness of the highlight.");
        let metal = p.color("color_metal", [0.80, 0.33, 0.16], "Colour of the metal.");
        let tarnish = p.float("tarnish", 0.35, 0.0..=1.0, "How much the dents' floors darken.");
        let height = f1.square();
        let dent = (f2 - f1).smoothstep(R::zero(), R::splat(0.5));
        let surface = Surface {
            albedo: metal * (R::one() - tarnish * (R::one() - dent.value) * (R::one() - dent.value)),
            slope: height.grad * depth,
            gloss,
            shininess,
            channels: [f1.value, f2.value, height.value, R::zero()],
        };
        Shaded::lit(view, t, &surface, true)
    }
}
