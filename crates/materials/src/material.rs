//! What a material is: shading code written once ([`Shader`]), and the object every tool
//! uses ([`Material`]): its program, its parameters, and native rendering.

use std::sync::OnceLock;

use worley_shade::{Home, Program, Real, RecF32, ShadeError, Tuple, UniformValues, Vec2, Vec3};

use crate::error::MaterialError;
use crate::image::Image;
use crate::params::{Layout, Params, Probe};
use crate::render;
use crate::view::{Surface, Texel, View};

/// What a material computes at one texel: its colour and its raw channels.
#[derive(Clone, Copy, Debug)]
pub struct Shaded<R: Real> {
    /// Linear RGB.
    pub color: Vec3<R>,
    /// The values named by [`Shader::CHANNELS`] (the rest are ignored).
    pub channels: [R; 4],
}

impl<R: Real> Shaded<R> {
    /// `surface` at `t` under `view`'s light (see [`View::light`]), with its channels.
    #[inline(always)]
    #[must_use]
    pub fn lit(view: &View<R>, t: &Texel<R>, surface: &Surface<R>, lit: bool) -> Self {
        Shaded { color: view.light(t, surface, lit), channels: surface.channels }
    }
}

/// A material's shading code, generic over the executor: scalar `f32`, SIMD lanes, or the
/// recording types. Implementations declare their parameters through `p` as they use them.
pub trait Shader: Sized + Send + Sync + 'static {
    /// Its name (an identifier).
    const NAME: &'static str;
    /// One line saying what it looks like.
    const DOC: &'static str;
    /// Names of the raw channels it outputs beside the colour (at most 4).
    const CHANNELS: &'static [&'static str];

    /// The colour at texel `t` under view `view`.
    fn shade<R: Real>(&self, p: &mut impl Params<R>, view: &View<R>, t: &Texel<R>) -> Shaded<R>;

    /// The recorded program (input `p`, the screen position; outputs `color` then the
    /// channels). By default recorded from [`pixel`] in one piece.
    fn program(&self) -> Result<Program, ShadeError> {
        record(Self::NAME, Self::CHANNELS, |r, pos| pixel(self, r, pos))
    }
}

/// The whole pixel: the view's parameters, the texel at screen position `pos`, the shading.
#[inline(always)]
pub fn pixel<S: Shader, R: Real>(s: &S, p: &mut impl Params<R>, pos: Vec2<R>) -> Shaded<R> {
    let (view, t) = View::at(p, pos);
    s.shade(p, &view, &t)
}

/// Records `f` (given the recorder and the screen position `p`) as a material's program.
pub fn record(
    name: &str,
    channels: &[&str],
    f: impl FnOnce(&mut worley_shade::Recorder, Vec2<RecF32>) -> Shaded<RecF32>,
) -> Result<Program, ShadeError> {
    Program::record(name, |r| {
        let pos = r.input("p");
        let out = f(r, pos);
        r.output("color", out.color);
        for (i, name) in channels.iter().enumerate() {
            r.output(name, out.channels[i]);
        }
    })
}

/// A material as every tool sees it (object-safe, listed in the [`registry`](crate::all)).
pub trait Material: Send + Sync {
    /// Its name.
    fn name(&self) -> &'static str;
    /// One line saying what it looks like.
    fn doc(&self) -> &'static str;
    /// Names of every output channel: `r`, `g`, `b`, then the raw channels.
    fn channels(&self) -> Vec<String>;
    /// The recorded program, made once.
    fn program(&self) -> &Program;
    /// Its parameters at their defaults.
    fn defaults(&self) -> UniformValues {
        UniformValues::defaults(self.program())
    }
    /// Renders a `width` x `height` view natively: SIMD lanes on all cores.
    fn render(&self, values: &UniformValues, width: u32, height: u32) -> Result<Image, MaterialError>;
    /// The colour at one screen position, in scalar code (the reference).
    fn sample(&self, values: &UniformValues, pos: [f32; 2]) -> Result<Vec<f32>, MaterialError>;
}

/// A [`Shader`] with its program and parameter layout made on first use, rendered natively
/// through its [`Home`]'s dispatcher.
pub(crate) struct Entry<S: Shader + Home> {
    shader: S,
    program: OnceLock<Program>,
    layout: OnceLock<Layout>,
}

impl<S: Shader + Home> Entry<S> {
    pub(crate) fn new(shader: S) -> Self {
        Entry { shader, program: OnceLock::new(), layout: OnceLock::new() }
    }

    fn layout(&self) -> &Layout {
        self.layout.get_or_init(|| {
            let mut probe = Probe::default();
            let _ = pixel(&self.shader, &mut probe, Tuple([0.0, 0.0]));
            Layout::new(&probe.names, self.program())
        })
    }

    fn check(&self, values: &UniformValues) -> Result<(), MaterialError> {
        if values.words().len() == self.layout().words() {
            Ok(())
        } else {
            Err(MaterialError::Values { material: S::NAME })
        }
    }
}

impl<S: Shader + Home> Material for Entry<S> {
    fn name(&self) -> &'static str {
        S::NAME
    }
    fn doc(&self) -> &'static str {
        S::DOC
    }
    fn channels(&self) -> Vec<String> {
        ["r", "g", "b"].iter().chain(S::CHANNELS).map(|s| s.to_string()).collect()
    }
    fn program(&self) -> &Program {
        self.program.get_or_init(|| {
            let p = self.shader.program().unwrap_or_else(|e| panic!("material `{}` records: {e}", S::NAME));
            assert_eq!(p.outputs().len(), 1 + S::CHANNELS.len(), "`{}`: color and channels", S::NAME);
            p
        })
    }
    fn render(&self, values: &UniformValues, width: u32, height: u32) -> Result<Image, MaterialError> {
        self.check(values)?;
        render::native(&self.shader, self.layout(), values, width, height, self.channels())
    }
    fn sample(&self, values: &UniformValues, pos: [f32; 2]) -> Result<Vec<f32>, MaterialError> {
        self.check(values)?;
        let out = pixel(&self.shader, &mut self.layout().reader(values), Tuple(pos));
        Ok(out.color.0.iter().chain(&out.channels[..S::CHANNELS.len()]).copied().collect())
    }
}
