//! Presets: a material and values for some of its parameters, in a small TOML file that the
//! CLI reads and the viewer writes.
//!
//! ```toml
//! material = "stone"
//!
//! [params]
//! scale = 6.0
//! sphere = true
//! seed = 3
//! color_mortar = [0.1, 0.09, 0.08]   # linear RGB, or "#1a1816" (sRGB)
//! ```

use std::collections::BTreeMap;

use worley_shade::{UniformKind, UniformValues};

use crate::error::MaterialError;
use crate::material::Material;
use crate::values::set;

/// A material and some of its parameter values.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Preset {
    /// The material's name.
    pub material: String,
    /// Parameter values by name; the rest keep their defaults.
    #[serde(default)]
    pub params: BTreeMap<String, toml::Value>,
}

/// A preset that cannot be read.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PresetError {
    /// Not TOML, or not a preset (the message names the line and column).
    #[error("{0}")]
    Syntax(String),
    /// A value of the wrong kind (a table where a number belongs, say).
    #[error("parameter `{name}`: {value} is not a number, a toggle or a colour")]
    Kind {
        /// The parameter.
        name: String,
        /// What was there.
        value: String,
    },
    /// A bad material, parameter or value.
    #[error(transparent)]
    Material(#[from] MaterialError),
}

impl Preset {
    /// Parses a preset's text.
    pub fn parse(text: &str) -> Result<Preset, PresetError> {
        toml::from_str(text).map_err(|e| PresetError::Syntax(e.to_string().trim_end().to_string()))
    }

    /// The preset's values applied over `material`'s defaults.
    pub fn values(&self, material: &dyn Material) -> Result<UniformValues, PresetError> {
        let mut values = material.defaults();
        self.apply(material, &mut values)?;
        Ok(values)
    }

    /// Applies the preset's values to `values` (of `material`).
    pub fn apply(&self, material: &dyn Material, values: &mut UniformValues) -> Result<(), PresetError> {
        for (name, v) in &self.params {
            let text = match v {
                toml::Value::Float(x) => x.to_string(),
                toml::Value::Integer(x) => x.to_string(),
                toml::Value::Boolean(x) => x.to_string(),
                toml::Value::String(s) => s.clone(),
                toml::Value::Array(a) if a.len() == 3 => {
                    let parts: Option<Vec<String>> = a
                        .iter()
                        .map(|c| {
                            c.as_float().or_else(|| c.as_integer().map(|i| i as f64)).map(|f| f.to_string())
                        })
                        .collect();
                    parts
                        .ok_or_else(|| PresetError::Kind { name: name.clone(), value: v.to_string() })?
                        .join(",")
                }
                _ => return Err(PresetError::Kind { name: name.clone(), value: v.to_string() }),
            };
            set(material, values, name, &text)?;
        }
        Ok(())
    }

    /// A preset holding every parameter of `material` that `values` sets away from its default.
    #[must_use]
    pub fn capture(material: &dyn Material, values: &UniformValues) -> Preset {
        let defaults = material.defaults();
        let mut params = BTreeMap::new();
        for u in material.program().uniforms() {
            let (Some(w), Some(d)) = (values.get(&u.name), defaults.get(&u.name)) else { continue };
            if w == d {
                continue;
            }
            let f = |i: usize| toml::Value::Float(f64::from(f32::from_bits(w[i])));
            let v = match u.kind {
                UniformKind::Float { .. } => f(0),
                UniformKind::Int { .. } => toml::Value::Integer(i64::from(w[0])),
                UniformKind::Toggle { .. } => toml::Value::Boolean(w[0] != 0),
                UniformKind::Color { .. } => toml::Value::Array(vec![f(0), f(1), f(2)]),
            };
            params.insert(u.name.clone(), v);
        }
        Preset { material: material.name().to_string(), params }
    }

    /// The preset as TOML text.
    #[must_use]
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a preset is plain data")
    }
}
