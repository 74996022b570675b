//! (c) The paper's stone tile: bump mapping from the analytic gradients of F1 and F2.

use worley_shade::{Real, Vec3};

use crate::cells::Cells;
use crate::dual::Dual;
use crate::material::{Shaded, Shader};
use crate::params::Params;
use crate::view::{Surface, Texel, View};

/// Rounded stones set in mortar. The height is a groove where F2 - F1 is small (the mortar)
/// times a dome falling with F1, plus a random height per stone from its cellnoise; its
/// gradient comes from the basis functions' analytic gradients.
#[derive(Debug, Default)]
pub struct Stone {
    cells: Cells<2>,
}

impl Shader for Stone {
    const NAME: &'static str = "stone";
    const DOC: &'static str =
        "Rounded stones in mortar, bump-mapped from the analytic gradients of F1 and F2 (paper, c).";
    const CHANNELS: &'static [&'static str] = &["f1", "f2", "height"];

    #[inline(always)]
    fn shade<R: Real>(&self, p: &mut impl Params<R>, view: &View<R>, t: &Texel<R>) -> Shaded<R> {
        let c = self.cells.declare(p, t, 4.0, 0.9);
        let f = self.cells.nearest(&c, t.uv, 0);
        let metric = Cells::<2>::METRIC;
        let (f1, f2) = (Dual::feature(&f[0], metric), Dual::feature(&f[1], metric));
        let mortar = p.float("mortar", 0.12, 0.0..=1.0, "Width of the mortar between stones, in cells.");
        let round = p.float("roundness", 0.6, 0.0..=2.0, "How much each stone domes up in its middle.");
        let vary = p.float("variation", 0.3, 0.0..=1.0, "How much stones differ in height and colour.");
        let depth = p.float("depth", 0.35, 0.0..=2.0, "Height of the relief, in cells.");
        let dark = p.color("color_stone", [0.20, 0.17, 0.13], "Colour of the darker stones.");
        let light = p.color("color_stone_light", [0.50, 0.45, 0.38], "Colour of the lighter stones.");
        let grout = p.color("color_mortar", [0.07, 0.065, 0.06], "Colour of the mortar.");
        let cn = f[0].cellnoise();
        let groove = (f2 - f1).smoothstep(R::zero(), mortar + 0.02);
        let dome = Dual::constant(R::one() + vary * (cn.0[2] - 0.5)) - f1.square().scale(round);
        let height = groove * dome;
        let stone: Vec3<R> = dark.mix(light, cn.0[0]) * (R::one() + vary * (cn.0[1] - 0.5));
        let surface = Surface {
            albedo: grout.mix(stone, groove.value),
            slope: height.grad * depth,
            gloss: R::splat(0.12),
            shininess: R::splat(12.0),
            channels: [f1.value, f2.value, height.value, R::zero()],
        };
        Shaded::lit(view, t, &surface, true)
    }
}
