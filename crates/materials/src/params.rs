//! Parameters, declared once, where the shading code uses them.
//!
//! A material asks for a parameter at the point it needs it:
//! `p.float("scale", 4.0, 0.5..=32.0, "Cells per unit of texture.")`. Recorded, the call
//! declares a uniform of the program, so the GPU reads it per frame, and the CLI, presets and
//! viewer list it from [`Program::uniforms`]. Natively, the same call reads the current value
//! out of the program's [`UniformValues`] words as a splat. Shading code is straight-line, so
//! the calls come in the same order on every run: a [`Layout`], made once by a probing run,
//! maps the i-th call to its words.

use std::ops::RangeInclusive;

use worley_shade::{Mask, Program, Real, RecF32, Recorder, Uint, UniformValues, Vec3};

/// Where shading code gets its parameters: each call declares one (name, default, range, one
/// line of doc) and returns its value for this executor.
pub trait Params<R: Real> {
    /// A float parameter.
    fn float(&mut self, name: &str, default: f32, range: RangeInclusive<f32>, doc: &str) -> R;
    /// An unsigned integer parameter.
    fn int(&mut self, name: &str, default: u32, range: RangeInclusive<u32>, doc: &str) -> R::U;
    /// A linear RGB colour parameter.
    fn color(&mut self, name: &str, default: [f32; 3], doc: &str) -> Vec3<R>;
    /// An on/off parameter.
    fn toggle(&mut self, name: &str, default: bool, doc: &str) -> R::M;
    /// `N` colour parameters at once: a ramp's stops, a palette.
    #[inline(always)]
    fn colors<const N: usize>(
        &mut self,
        names: [&str; N],
        defaults: [[f32; 3]; N],
        docs: [&str; N],
    ) -> [Vec3<R>; N] {
        worley_shade::array(
            #[inline(always)]
            |i| self.color(names[i], defaults[i], docs[i]),
        )
    }
}

impl Params<RecF32> for Recorder {
    fn float(&mut self, name: &str, default: f32, range: RangeInclusive<f32>, doc: &str) -> RecF32 {
        Recorder::float(self, name, default, range, doc)
    }
    fn int(
        &mut self,
        name: &str,
        default: u32,
        range: RangeInclusive<u32>,
        doc: &str,
    ) -> worley_shade::RecU32 {
        Recorder::int(self, name, default, range, doc)
    }
    fn color(&mut self, name: &str, default: [f32; 3], doc: &str) -> Vec3<RecF32> {
        Recorder::color(self, name, default, doc)
    }
    fn toggle(&mut self, name: &str, default: bool, doc: &str) -> worley_shade::RecBool {
        Recorder::toggle(self, name, default, doc)
    }
}

/// The names of the parameters, in the order the code asks for them (a probing run).
#[derive(Debug, Default)]
pub(crate) struct Probe {
    pub(crate) names: Vec<String>,
}

impl Params<f32> for Probe {
    fn float(&mut self, name: &str, default: f32, _: RangeInclusive<f32>, _: &str) -> f32 {
        self.names.push(name.into());
        default
    }
    fn int(&mut self, name: &str, default: u32, _: RangeInclusive<u32>, _: &str) -> worley_shade::W32 {
        self.names.push(name.into());
        std::num::Wrapping(default)
    }
    fn color(&mut self, name: &str, default: [f32; 3], _: &str) -> Vec3<f32> {
        self.names.push(name.into());
        worley_shade::Tuple(default)
    }
    fn toggle(&mut self, name: &str, default: bool, _: &str) -> bool {
        self.names.push(name.into());
        default
    }
}

/// Where the i-th parameter call finds its first word in a program's [`UniformValues`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Layout {
    offsets: Vec<usize>,
    words: usize,
}

impl Layout {
    /// The layout of calls named `names` (in call order) in `program`'s uniforms.
    ///
    /// # Panics
    /// If a name is not a uniform of `program` (the program was not recorded from the same
    /// code).
    #[must_use]
    pub(crate) fn new(names: &[String], program: &Program) -> Layout {
        let mut at = Vec::new();
        let mut offset = 0;
        for u in program.uniforms() {
            at.push((u.name.as_str(), offset));
            offset += u.components() as usize;
        }
        let offsets = names
            .iter()
            .map(|n| at.iter().find(|(m, _)| m == n).unwrap_or_else(|| panic!("`{n}` is a uniform")).1)
            .collect();
        Layout { offsets, words: offset }
    }

    /// The number of words all the program's uniforms take.
    #[must_use]
    pub fn words(&self) -> usize {
        self.words
    }

    /// A reader of `values` for one run of the shading code.
    #[must_use]
    pub fn reader<'a>(&'a self, values: &'a UniformValues) -> Values<'a> {
        Values { words: values.words(), offsets: &self.offsets, next: 0 }
    }
}

/// Reads parameter values in call order, as splats: the native [`Params`].
#[derive(Clone, Debug)]
pub struct Values<'a> {
    words: &'a [u32],
    offsets: &'a [usize],
    next: usize,
}

impl Values<'_> {
    #[inline(always)]
    fn take(&mut self) -> usize {
        let at = self.offsets[self.next];
        self.next += 1;
        at
    }
}

impl<R: Real> Params<R> for Values<'_> {
    #[inline(always)]
    fn float(&mut self, _: &str, _: f32, _: RangeInclusive<f32>, _: &str) -> R {
        let at = self.take();
        R::splat(f32::from_bits(self.words[at]))
    }
    #[inline(always)]
    fn int(&mut self, _: &str, _: u32, _: RangeInclusive<u32>, _: &str) -> R::U {
        let at = self.take();
        R::U::splat(self.words[at])
    }
    #[inline(always)]
    fn color(&mut self, _: &str, _: [f32; 3], _: &str) -> Vec3<R> {
        let at = self.take();
        worley_shade::Tuple(worley_shade::array(
            #[inline(always)]
            |i| R::splat(f32::from_bits(self.words[at + i])),
        ))
    }
    #[inline(always)]
    fn toggle(&mut self, _: &str, _: bool, _: &str) -> R::M {
        let at = self.take();
        R::M::splat(self.words[at] != 0)
    }
}
