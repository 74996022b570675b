//! Colour mappings of the basis functions: the paper's examples (a) and (b), and Worley's
//! weighted sum of F1..F4.

use worley_shade::Real;

use crate::cells::Cells;
use crate::color::ramp;
use crate::material::{Shaded, Shader};
use crate::params::Params;
use crate::view::{Surface, Texel, View};

/// What each of a ramp's three colour parameters is.
const RAMP_DOCS: [&str; 3] = [
    "Colour at the low end of the ramp.",
    "Colour in the middle of the ramp.",
    "Colour at the high end of the ramp.",
];

/// (a) F1 through a colour ramp: round cells, dark at their feature points, bright where
/// they meet.
#[derive(Debug, Default)]
pub struct CellRamp {
    cells: Cells<1>,
}

impl Shader for CellRamp {
    const NAME: &'static str = "cells";
    const DOC: &'static str =
        "F1 through a colour ramp: round cells, dark at their centres, bright where they meet (paper, a).";
    const CHANNELS: &'static [&'static str] = &["f1"];

    #[inline(always)]
    fn shade<R: Real>(&self, p: &mut impl Params<R>, view: &View<R>, t: &Texel<R>) -> Shaded<R> {
        let c = self.cells.declare(p, t, 4.0, 1.0);
        let f1 = self.cells.nearest(&c, t.uv, 0)[0].distance;
        let contrast =
            p.float("contrast", 1.25, 0.1..=4.0, "How fast the colour climbs the ramp away from a point.");
        let stops = p.colors(
            ["color_center", "color_middle", "color_edge"],
            [[0.005, 0.012, 0.06], [0.02, 0.30, 0.40], [1.0, 0.80, 0.35]],
            RAMP_DOCS,
        );
        let z = R::zero();
        Shaded::lit(view, t, &Surface::matte(ramp(f1 * contrast, stops), [f1, z, z, z]), false)
    }
}

/// (b) F2 - F1 through a colour ramp: zero on the borders between cells, so bright veins
/// around dark cells.
#[derive(Debug, Default)]
pub struct Borders {
    cells: Cells<2>,
}

impl Shader for Borders {
    const NAME: &'static str = "borders";
    const DOC: &'static str =
        "F2 - F1 through a colour ramp: glowing veins along the cell borders (paper, b).";
    const CHANNELS: &'static [&'static str] = &["f1", "f2"];

    #[inline(always)]
    fn shade<R: Real>(&self, p: &mut impl Params<R>, view: &View<R>, t: &Texel<R>) -> Shaded<R> {
        let c = self.cells.declare(p, t, 5.0, 1.0);
        let f = self.cells.nearest(&c, t.uv, 0);
        let (f1, f2) = (f[0].distance, f[1].distance);
        let width = p.float("width", 0.45, 0.02..=2.0, "How far the glow reaches into the cells, in cells.");
        let stops = p.colors(
            ["color_vein", "color_glow", "color_cell"],
            [[1.0, 0.92, 0.70], [0.60, 0.06, 0.02], [0.010, 0.002, 0.006]],
            RAMP_DOCS,
        );
        let z = R::zero();
        Shaded::lit(view, t, &Surface::matte(ramp((f2 - f1) / width, stops), [f1, f2, z, z]), false)
    }
}

/// Worley's weighted sum `w1 F1 + w2 F2 + w3 F3 + w4 F4` through a ramp: with the defaults,
/// soft cells laced with veins where F3 and F4 meet.
#[derive(Debug, Default)]
pub struct Weighted {
    cells: Cells<4>,
}

impl Shader for Weighted {
    const NAME: &'static str = "organic";
    const DOC: &'static str =
        "Worley's weighted sum of F1..F4 through a ramp: soft cells laced with veins where F3 and F4 meet.";
    const CHANNELS: &'static [&'static str] = &["f1", "f2", "f3", "f4"];

    #[inline(always)]
    fn shade<R: Real>(&self, p: &mut impl Params<R>, view: &View<R>, t: &Texel<R>) -> Shaded<R> {
        let c = self.cells.declare(p, t, 3.0, 1.0);
        let f = self.cells.nearest(&c, t.uv, 0);
        let names = ["weight_f1", "weight_f2", "weight_f3", "weight_f4"];
        let defaults = [-1.6, 0.4, 1.4, -0.2];
        let mut sum = p.float("offset", 0.1, -2.0..=2.0, "Added to the weighted sum before the ramp.");
        for (i, feat) in f.iter().enumerate() {
            sum = sum
                + p.float(names[i], defaults[i], -4.0..=4.0, "Weight of this basis function in the sum.")
                    * feat.distance;
        }
        let stops = p.colors(
            ["color_low", "color_middle", "color_high"],
            [[0.01, 0.005, 0.04], [0.25, 0.10, 0.55], [0.85, 0.95, 1.0]],
            RAMP_DOCS,
        );
        let ch = [f[0].distance, f[1].distance, f[2].distance, f[3].distance];
        Shaded::lit(view, t, &Surface::matte(ramp(sum, stops), ch), false)
    }
}
