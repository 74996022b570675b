//! Run-time data for programs: uniform values, evaluation columns, and sample grids.

use crate::error::{NameKind, ShadeError};
use crate::ir::{Program, ScalarType, Word, type_name};

/// The current values of a program's uniforms, as words in declaration order.
#[derive(Clone, Debug, PartialEq)]
pub struct UniformValues {
    program: String,
    slots: Vec<Slot>,
    words: Vec<u32>,
}

#[derive(Clone, Debug, PartialEq)]
struct Slot {
    name: String,
    ty: ScalarType,
    len: u32,
    offset: usize,
}

impl UniformValues {
    /// Every uniform of `program` at its default.
    #[must_use]
    pub fn defaults(program: &Program) -> Self {
        let mut slots = Vec::new();
        let mut words = Vec::new();
        for u in program.uniforms() {
            slots.push(Slot { name: u.name.clone(), ty: u.ty(), len: u.components(), offset: words.len() });
            words.extend(u.default_words());
        }
        UniformValues { program: program.name().to_string(), slots, words }
    }

    /// All values, as words, in declaration order (one per component).
    #[must_use]
    pub fn words(&self) -> &[u32] {
        &self.words
    }

    /// The words of uniform `name`.
    #[must_use]
    pub fn get(&self, name: &str) -> Option<&[u32]> {
        self.slots.iter().find(|s| s.name == name).map(|s| &self.words[s.offset..s.offset + s.len as usize])
    }

    fn set_words(&mut self, name: &str, ty: ScalarType, words: &[u32]) -> Result<(), ShadeError> {
        let slot = self.slots.iter().find(|s| s.name == name).ok_or_else(|| ShadeError::UnknownName {
            kind: NameKind::Uniform,
            name: name.to_string(),
            program: self.program.clone(),
            available: self.slots.iter().map(|s| s.name.clone()).collect(),
        })?;
        if slot.ty != ty || slot.len as usize != words.len() {
            return Err(ShadeError::WrongValue {
                name: name.to_string(),
                expected: type_name(slot.ty, slot.len),
                given: type_name(ty, words.len() as u32),
            });
        }
        self.words[slot.offset..slot.offset + words.len()].copy_from_slice(words);
        Ok(())
    }

    /// Sets a float uniform (or a colour, with three values).
    pub fn set_f32(&mut self, name: &str, v: &[f32]) -> Result<(), ShadeError> {
        let w: Vec<u32> = v.iter().map(|x| x.to_bits()).collect();
        self.set_words(name, ScalarType::F32, &w)
    }
    /// Sets an integer uniform.
    pub fn set_u32(&mut self, name: &str, v: u32) -> Result<(), ShadeError> {
        self.set_words(name, ScalarType::U32, &[v])
    }
    /// Sets a toggle.
    pub fn set_bool(&mut self, name: &str, v: bool) -> Result<(), ShadeError> {
        self.set_words(name, ScalarType::Bool, &[v.to_word()])
    }
}

/// One column of per-sample values of one scalar type, held as words.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Column {
    /// The type of every value.
    pub ty: ScalarType,
    /// The values as words (float bits; booleans all ones or zero).
    pub words: Vec<u32>,
}

impl Column {
    /// A float column.
    #[must_use]
    pub fn from_f32(v: &[f32]) -> Self {
        Column { ty: ScalarType::F32, words: v.iter().map(|x| x.to_bits()).collect() }
    }
    /// An integer column.
    #[must_use]
    pub fn from_u32(v: &[u32]) -> Self {
        Column { ty: ScalarType::U32, words: v.to_vec() }
    }
    /// A boolean column.
    #[must_use]
    pub fn from_bool(v: &[bool]) -> Self {
        Column { ty: ScalarType::Bool, words: v.iter().map(|b| b.to_word()).collect() }
    }
    /// The values as floats (reinterpreting the words).
    #[must_use]
    pub fn to_f32(&self) -> Vec<f32> {
        self.words.iter().map(|&w| f32::from_bits(w)).collect()
    }
    /// Number of samples.
    #[must_use]
    pub fn len(&self) -> usize {
        self.words.len()
    }
    /// Whether there are no samples.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.words.is_empty()
    }
}

/// A 1D to 3D grid of sample points: point `(x, y, z)` is
/// `origin + x * step[0] + y * step[1] + z * step[2]`, in that order of operations, on every
/// executor (the GPU may fuse the multiply-adds).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    /// Number of points along each axis (1 for unused axes).
    pub size: [u32; 3],
    /// The first point (4 components; a shorter position input reads the first ones).
    pub origin: [f32; 4],
    /// The step between neighbours along each axis.
    pub step: [[f32; 4]; 3],
}

impl Grid {
    /// A `width` x `height` image of square pixels of side `spacing`, starting at `origin`.
    #[must_use]
    pub fn image(width: u32, height: u32, origin: [f32; 2], spacing: f32) -> Self {
        Grid {
            size: [width, height, 1],
            origin: [origin[0], origin[1], 0.0, 0.0],
            step: [[spacing, 0.0, 0.0, 0.0], [0.0, spacing, 0.0, 0.0], [0.0; 4]],
        }
    }
    /// Total number of points.
    #[must_use]
    pub fn len(&self) -> usize {
        self.size.iter().map(|&s| s as usize).product()
    }
    /// Whether the grid has no points.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// The point at grid index `(x, y, z)`.
    #[must_use]
    pub fn point(&self, x: u32, y: u32, z: u32) -> [f32; 4] {
        let (fx, fy, fz) = (x as f32, y as f32, z as f32);
        std::array::from_fn(|c| {
            self.origin[c] + fx * self.step[0][c] + fy * self.step[1][c] + fz * self.step[2][c]
        })
    }
}
