//! (e) Tile colouring with random cellnoise.

use worley_shade::Real;

use crate::cells::Cells;
use crate::color::pick;
use crate::material::{Shaded, Shader};
use crate::params::Params;
use crate::view::{Surface, Texel, View};

/// Mosaic tiles: each cell a colour picked from a palette by its cellnoise, with a little
/// random brightness, and mortar where F2 - F1 is small.
#[derive(Debug, Default)]
pub struct Tiles {
    cells: Cells<2>,
}

impl Shader for Tiles {
    const NAME: &'static str = "tiles";
    const DOC: &'static str =
        "Mosaic tiles: each cell a random palette colour from its cellnoise, mortar from F2 - F1 (paper, e).";
    const CHANNELS: &'static [&'static str] = &["f1", "f2", "cellnoise"];

    #[inline(always)]
    fn shade<R: Real>(&self, p: &mut impl Params<R>, view: &View<R>, t: &Texel<R>) -> Shaded<R> {
        let c = self.cells.declare(p, t, 5.0, 0.8);
        let f = self.cells.nearest(&c, t.uv, 0);
        let (f1, f2) = (f[0].distance, f[1].distance);
        let width = p.float("mortar", 0.08, 0.0..=1.0, "Width of the mortar between tiles, in cells.");
        let vary = p.float("variation", 0.35, 0.0..=1.0, "Random brightness of each tile.");
        let grout = p.color("color_mortar", [0.55, 0.52, 0.46], "Colour of the mortar.");
        let names = ["color_1", "color_2", "color_3", "color_4"];
        let defaults = [[0.60, 0.05, 0.02], [0.02, 0.12, 0.45], [0.85, 0.55, 0.05], [0.04, 0.30, 0.12]];
        let palette = p.colors(names, defaults, ["One colour of the palette tiles are picked from."; 4]);
        let cn = f[0].cellnoise();
        let tile = pick(cn.0[0], palette) * (R::one() + vary * (cn.0[1] - 0.5));
        let mortar = (f2 - f1).smoothstep(width, width + 0.03);
        let albedo = grout.mix(tile, mortar);
        let channels = [f1, f2, cn.0[0], R::zero()];
        Shaded::lit(view, t, &Surface::matte(albedo, channels), false)
    }
}
