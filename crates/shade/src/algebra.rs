//! Shader algebra, as in Sh: programs are values that connect, combine and bind.
//!
//! Each operation makes a new program by copying the operands' IR into a fresh
//! [`Builder`] with inputs and uniforms rewired, so the result is optimised as a whole:
//! a bound constant folds through, work shared by both sides is computed once, and outputs
//! nobody reads vanish. Uniforms of the same name and type are one shared parameter.

use crate::error::{NameKind, ShadeError};
use crate::ir::{Builder, Port, Program, ScalarType, Uniform, Value, Word};

/// Declares `p`'s uniforms in `b` (shared by name) and returns their values.
fn uniforms_of(b: &mut Builder, p: &Program) -> Result<Vec<Vec<Value>>, ShadeError> {
    p.uniforms().iter().map(|u| b.uniform(u.clone())).collect()
}

/// Copies `p` into `b` with the given input and uniform values; returns each output's values.
fn import(b: &mut Builder, p: &Program, inputs: &[Vec<Value>], uniforms: &[Vec<Value>]) -> Vec<Vec<Value>> {
    let map = b.import(p, inputs, uniforms, &p.liveness());
    p.outputs().iter().map(|o| o.values.iter().map(|v| map[v.index()].expect("live")).collect()).collect()
}

/// A port of the result, shared with an existing one of the same name if the types agree.
fn input_for(
    b: &mut Builder,
    have: &mut Vec<(Port, Vec<Value>, String)>,
    p: &Program,
    port: &Port,
) -> Result<Vec<Value>, ShadeError> {
    if let Some((q, vals, owner)) = have.iter().find(|(q, _, _)| q.name == port.name) {
        if (q.ty, q.len) != (port.ty, port.len) {
            let left = crate::PortDesc { program: owner.clone(), name: q.name.clone(), ty: q.ty, len: q.len };
            return Err(ShadeError::TypeMismatch { left, right: p.port_desc(port) });
        }
        return Ok(vals.clone());
    }
    let vals = b.input(&port.name, port.ty, port.len)?;
    have.push((port.clone(), vals.clone(), p.name().to_string()));
    Ok(vals)
}

fn finish(b: Builder, outputs: &[(String, Vec<Value>)]) -> Result<Program, ShadeError> {
    let mut b = b;
    for (name, vals) in outputs {
        b.output(name, vals)?;
    }
    Ok(b.finish())
}

impl Program {
    /// `self`'s outputs feed `next`'s inputs, by position (Sh's `next << self`). The result has
    /// `self`'s inputs and `next`'s outputs.
    pub fn connect(&self, next: &Program) -> Result<Program, ShadeError> {
        if self.outputs().len() != next.inputs().len() {
            return Err(ShadeError::ArityMismatch {
                left: self.name().into(),
                left_count: self.outputs().len(),
                right: next.name().into(),
                right_count: next.inputs().len(),
            });
        }
        for (o, i) in self.outputs().iter().zip(next.inputs()) {
            if (o.port.ty, o.port.len) != (i.ty, i.len) {
                return Err(ShadeError::TypeMismatch {
                    left: self.port_desc(&o.port),
                    right: next.port_desc(i),
                });
            }
        }
        let mut b = Builder::new(&format!("{}_{}", self.name(), next.name()))?;
        let inputs: Vec<Vec<Value>> =
            self.inputs().iter().map(|p| b.input(&p.name, p.ty, p.len)).collect::<Result<_, _>>()?;
        let u = uniforms_of(&mut b, self)?;
        let mid = import(&mut b, self, &inputs, &u);
        let u = uniforms_of(&mut b, next)?;
        let outs = import(&mut b, next, &mid, &u);
        finish(b, &next.outputs().iter().map(|o| o.port.name.clone()).zip(outs).collect::<Vec<_>>())
    }

    /// `self`'s outputs feed the inputs of `next` with the same names; `next`'s other inputs
    /// stay inputs (merged with `self`'s inputs of the same name). The result has `next`'s
    /// outputs.
    pub fn connect_by_name(&self, next: &Program) -> Result<Program, ShadeError> {
        let mut matched = false;
        for i in next.inputs() {
            if let Some(o) = self.outputs().iter().find(|o| o.port.name == i.name) {
                if (o.port.ty, o.port.len) != (i.ty, i.len) {
                    return Err(ShadeError::TypeMismatch {
                        left: self.port_desc(&o.port),
                        right: next.port_desc(i),
                    });
                }
                matched = true;
            }
        }
        if !matched {
            return Err(ShadeError::NothingToConnect {
                left: self.name().into(),
                right: next.name().into(),
                outputs: self.outputs().iter().map(|o| o.port.name.clone()).collect(),
                inputs: next.inputs().iter().map(|p| p.name.clone()).collect(),
            });
        }
        let mut b = Builder::new(&format!("{}_{}", self.name(), next.name()))?;
        let mut have = Vec::new();
        let inputs: Vec<Vec<Value>> =
            self.inputs().iter().map(|p| input_for(&mut b, &mut have, self, p)).collect::<Result<_, _>>()?;
        let u = uniforms_of(&mut b, self)?;
        let mid = import(&mut b, self, &inputs, &u);
        let mut next_inputs = Vec::new();
        for i in next.inputs() {
            match self.outputs().iter().position(|o| o.port.name == i.name) {
                Some(k) => next_inputs.push(mid[k].clone()),
                None => next_inputs.push(input_for(&mut b, &mut have, next, i)?),
            }
        }
        let u = uniforms_of(&mut b, next)?;
        let outs = import(&mut b, next, &next_inputs, &u);
        finish(b, &next.outputs().iter().map(|o| o.port.name.clone()).zip(outs).collect::<Vec<_>>())
    }

    /// `self` and `other` side by side (Sh's `&`): inputs of the same name are shared, outputs
    /// are `self`'s then `other`'s (their names must differ).
    pub fn combine(&self, other: &Program) -> Result<Program, ShadeError> {
        let mut b = Builder::new(&format!("{}_{}", self.name(), other.name()))?;
        let mut have = Vec::new();
        let mut outputs = Vec::new();
        for p in [self, other] {
            let inputs: Vec<Vec<Value>> = p
                .inputs()
                .iter()
                .map(|port| input_for(&mut b, &mut have, p, port))
                .collect::<Result<_, _>>()?;
            let u = uniforms_of(&mut b, p)?;
            let outs = import(&mut b, p, &inputs, &u);
            outputs.extend(p.outputs().iter().map(|o| o.port.name.clone()).zip(outs));
        }
        finish(b, &outputs)
    }

    /// Rebuilds with input `name` replaced by `make(builder, port)` and removed from the inputs.
    fn replacing_input(
        &self,
        name: &str,
        make: impl FnOnce(&mut Builder, &Port) -> Result<Vec<Value>, ShadeError>,
    ) -> Result<Program, ShadeError> {
        let k = self.input_index(name)?;
        let mut b = Builder::new(self.name())?;
        let mut inputs = Vec::new();
        for (i, p) in self.inputs().iter().enumerate() {
            if i == k {
                inputs.push(Vec::new());
            } else {
                inputs.push(b.input(&p.name, p.ty, p.len)?);
            }
        }
        let u = uniforms_of(&mut b, self)?;
        inputs[k] = make(&mut b, &self.inputs()[k])?;
        let outs = import(&mut b, self, &inputs, &u);
        finish(b, &self.outputs().iter().map(|o| o.port.name.clone()).zip(outs).collect::<Vec<_>>())
    }

    fn bind_words(&self, name: &str, ty: ScalarType, words: &[u32]) -> Result<Program, ShadeError> {
        self.replacing_input(name, |b, port| {
            if port.ty != ty || port.len as usize != words.len() {
                return Err(ShadeError::WrongValue {
                    name: name.into(),
                    expected: crate::ir::type_name(port.ty, port.len),
                    given: crate::ir::type_name(ty, words.len() as u32),
                });
            }
            Ok(words.iter().map(|&w| b.constant(ty, w)).collect())
        })
    }

    /// Binds float input `name` to constants (one per component); it is no longer an input.
    pub fn bind_f32(&self, name: &str, value: &[f32]) -> Result<Program, ShadeError> {
        self.bind_words(name, ScalarType::F32, &value.iter().map(|v| v.to_bits()).collect::<Vec<_>>())
    }
    /// Binds integer input `name` to constants.
    pub fn bind_u32(&self, name: &str, value: &[u32]) -> Result<Program, ShadeError> {
        self.bind_words(name, ScalarType::U32, value)
    }
    /// Binds boolean input `name` to constants.
    pub fn bind_bool(&self, name: &str, value: &[bool]) -> Result<Program, ShadeError> {
        self.bind_words(name, ScalarType::Bool, &value.iter().map(|v| v.to_word()).collect::<Vec<_>>())
    }

    /// Turns input `name` into the new uniform `uniform` (of the same type).
    pub fn bind_uniform(&self, name: &str, uniform: Uniform) -> Result<Program, ShadeError> {
        self.replacing_input(name, |b, port| {
            if (port.ty, port.len) != (uniform.ty(), uniform.components()) {
                return Err(ShadeError::WrongValue {
                    name: uniform.name.clone(),
                    expected: crate::ir::type_name(port.ty, port.len),
                    given: crate::ir::type_name(uniform.ty(), uniform.components()),
                });
            }
            b.uniform(uniform)
        })
    }

    /// Turns uniform `name` into a constant: `value` (its words) or, if `None`, its default.
    pub fn freeze(&self, name: &str, value: Option<&[u32]>) -> Result<Program, ShadeError> {
        let k = self.uniform_index(name)?;
        let u = &self.uniforms()[k];
        let words = value.map_or_else(|| u.default_words(), <[u32]>::to_vec);
        if words.len() != u.components() as usize {
            return Err(ShadeError::WrongValue {
                name: name.into(),
                expected: crate::ir::type_name(u.ty(), u.components()),
                given: format!("{} values", words.len()),
            });
        }
        let mut b = Builder::new(self.name())?;
        let inputs: Vec<Vec<Value>> =
            self.inputs().iter().map(|p| b.input(&p.name, p.ty, p.len)).collect::<Result<_, _>>()?;
        let mut uniforms = Vec::new();
        for (i, v) in self.uniforms().iter().enumerate() {
            uniforms.push(if i == k {
                words.iter().map(|&w| b.constant(v.ty(), w)).collect()
            } else {
                b.uniform(v.clone())?
            });
        }
        let outs = import(&mut b, self, &inputs, &uniforms);
        finish(b, &self.outputs().iter().map(|o| o.port.name.clone()).zip(outs).collect::<Vec<_>>())
    }

    /// The program with output `old` called `new`.
    pub fn rename_output(&self, old: &str, new: &str) -> Result<Program, ShadeError> {
        let k = self.output_index(old)?;
        crate::ir::check_name(NameKind::Output, new)?;
        if old != new && self.outputs().iter().any(|o| o.port.name == new) {
            return Err(ShadeError::DuplicateName {
                kind: NameKind::Output,
                name: new.into(),
                program: self.name().into(),
            });
        }
        let mut p = self.clone();
        p.outputs[k].port.name = new.into();
        Ok(p)
    }

    /// The program with input `old` called `new`.
    pub fn rename_input(&self, old: &str, new: &str) -> Result<Program, ShadeError> {
        let k = self.input_index(old)?;
        crate::ir::check_name(NameKind::Input, new)?;
        if old != new && self.inputs().iter().any(|p| p.name == new) {
            return Err(ShadeError::DuplicateName {
                kind: NameKind::Input,
                name: new.into(),
                program: self.name().into(),
            });
        }
        let mut p = self.clone();
        p.inputs[k].name = new.into();
        Ok(p)
    }

    /// Only the named outputs, in the order given; what only the others needed is dropped.
    pub fn keep_outputs(&self, names: &[&str]) -> Result<Program, ShadeError> {
        let mut p = self.clone();
        p.outputs = names
            .iter()
            .map(|n| self.output_index(n).map(|k| self.outputs[k].clone()))
            .collect::<Result<_, _>>()?;
        Ok(p.compacted())
    }

    /// Every output but the named ones; what only those needed is dropped.
    pub fn drop_outputs(&self, names: &[&str]) -> Result<Program, ShadeError> {
        for n in names {
            self.output_index(n)?;
        }
        let mut p = self.clone();
        p.outputs.retain(|o| !names.contains(&o.port.name.as_str()));
        Ok(p.compacted())
    }
}
