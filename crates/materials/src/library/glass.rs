//! (f) Stained glass, made by shader algebra: a glass shader of its own, whose inputs a
//! cellular program sets per cell.
//!
//! [`glass`] is an ordinary glass shader: given a tint, an opacity and the light arriving at
//! the pane, it returns the light that comes through (and the little an opaque part reflects).
//! It knows nothing about cells. [`glass_program`] records it alone, with inputs `tint`,
//! `opacity` and `light`. The stained glass's cellular part picks per cell a tint from a palette
//! (cellnoise), an opacity (the lead came along the borders, from F2 - F1, and a little
//! per-pane variation), and the light the view casts there; its outputs have the glass
//! program's input names, and [`Program::connect_by_name`] joins the two. The raw channels
//! are taken from the cellular part alongside ([`Program::combine`]), and the shared work is
//! computed once.

use worley_shade::{Program, Real, ShadeError, Vec3};

use crate::cells::Cells;
use crate::color::pick;
use crate::material::{Shaded, Shader};
use crate::params::Params;
use crate::view::{Surface, Texel, View};

/// The glass shader: light through a pane of `tint` and `opacity` (0 clear, 1 opaque) lit
/// by `light` from behind.
#[inline(always)]
pub fn glass<R: Real>(p: &mut impl Params<R>, tint: Vec3<R>, opacity: R, light: Vec3<R>) -> Vec3<R> {
    let brightness = p.float("glass_brightness", 1.6, 0.0..=4.0, "How much light comes through clear glass.");
    let sheen = p.float("glass_sheen", 0.04, 0.0..=1.0, "Light an opaque part reflects.");
    let through = tint * ((R::one() - opacity) * brightness);
    let reflected = Vec3::splat(sheen * opacity);
    (through + reflected) * light
}

/// [`glass`] alone as a program: inputs `tint` (vec3), `opacity`, `light` (vec3); output
/// `color`.
pub fn glass_program() -> Result<Program, ShadeError> {
    Program::record("glass", |r| {
        let tint = r.input("tint");
        let opacity = r.input("opacity");
        let light = r.input("light");
        let color = glass(r, tint, opacity, light);
        r.output("color", color);
    })
}

/// What the cellular part decides for one texel.
#[derive(Clone, Copy, Debug)]
struct Pane<R: Real> {
    tint: Vec3<R>,
    opacity: R,
    light: Vec3<R>,
    channels: [R; 4],
}

/// Stained glass: panes of jewel colours in lead cames, backlit.
#[derive(Debug, Default)]
pub struct StainedGlass {
    cells: Cells<2>,
}

impl StainedGlass {
    /// The cellular part: the pane at texel `t`.
    #[inline(always)]
    fn pane<R: Real>(&self, p: &mut impl Params<R>, view: &View<R>, t: &Texel<R>) -> Pane<R> {
        let c = self.cells.declare(p, t, 3.5, 1.0);
        let f = self.cells.nearest(&c, t.uv, 0);
        let (f1, f2) = (f[0].distance, f[1].distance);
        let lead = p.float("lead", 0.07, 0.0..=0.5, "Width of the lead between panes, in cells.");
        let cloud = p.float(
            "cloudiness",
            0.35,
            0.0..=1.0,
            "How much the glass thickens away from each pane's middle.",
        );
        let back = p.color("backlight", [1.0, 0.95, 0.85], "Colour of the light behind the window.");
        let names = ["color_1", "color_2", "color_3", "color_4", "color_5"];
        let defaults = [
            [0.60, 0.02, 0.02],
            [0.02, 0.08, 0.55],
            [0.80, 0.50, 0.02],
            [0.03, 0.35, 0.08],
            [0.35, 0.03, 0.40],
        ];
        let palette = p.colors(names, defaults, ["One colour of the palette panes are picked from."; 5]);
        let cn = f[0].cellnoise();
        let came = R::one() - (f2 - f1).smoothstep(lead, lead + 0.04);
        let thickness = (f1 * cloud).min(R::one()) * 0.6 + cn.0[1] * 0.15;
        let opacity = thickness.max(came);
        let white = Surface::matte(Vec3::splat(R::one()), [R::zero(); 4]);
        let light = view.light(t, &white, false) * back;
        Pane { tint: pick(cn.0[0], palette), opacity, light, channels: [f1, f2, came, R::zero()] }
    }
}

impl Shader for StainedGlass {
    const NAME: &'static str = "stained_glass";
    const DOC: &'static str = "Stained glass: a glass shader whose tint and opacity a cellular program sets per cell, joined by shader algebra (paper, f).";
    const CHANNELS: &'static [&'static str] = &["f1", "f2", "lead"];

    #[inline(always)]
    fn shade<R: Real>(&self, p: &mut impl Params<R>, view: &View<R>, t: &Texel<R>) -> Shaded<R> {
        let pane = self.pane(p, view, t);
        Shaded { color: glass(p, pane.tint, pane.opacity, pane.light), channels: pane.channels }
    }

    fn program(&self) -> Result<Program, ShadeError> {
        let cells = Program::record("stained_glass_cells", |r| {
            let pos = r.input("p");
            let (view, t) = View::at(r, pos);
            let pane = self.pane(r, &view, &t);
            r.output("tint", pane.tint);
            r.output("opacity", pane.opacity);
            r.output("light", pane.light);
            for (name, v) in Self::CHANNELS.iter().zip(pane.channels) {
                r.output(name, v);
            }
        })?;
        let lit = cells.connect_by_name(&glass_program()?)?;
        lit.combine(&cells.keep_outputs(Self::CHANNELS)?)?.renamed(Self::NAME)
    }
}
