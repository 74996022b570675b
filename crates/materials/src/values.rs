//! Setting a material's parameters from what a user typed, checked against their ranges.

use worley_shade::{Uniform, UniformKind, UniformValues};

use crate::error::{MaterialError, closest};
use crate::material::Material;

/// The declaration of parameter `name` of `material`, or an error suggesting the closest.
fn uniform<'m>(material: &'m dyn Material, name: &str) -> Result<&'m Uniform, MaterialError> {
    let uniforms = material.program().uniforms();
    uniforms.iter().find(|u| u.name == name).ok_or_else(|| MaterialError::UnknownParam {
        material: material.name().to_string(),
        name: name.to_string(),
        suggestion: closest(name, uniforms.iter().map(|u| u.name.as_str())),
    })
}

fn bad(name: &str, problem: String) -> MaterialError {
    MaterialError::BadValue { name: name.to_string(), problem }
}

/// Parses `text` as a value of parameter `name` and returns its words, checking the range:
/// numbers for floats and integers, `true`/`false` (or `on`/`off`, `1`/`0`) for toggles, and
/// `r,g,b` (linear, 0 to 1) or `#rrggbb` (sRGB, as colour pickers show it) for colours.
pub fn set_words(material: &dyn Material, name: &str, text: &str) -> Result<Vec<u32>, MaterialError> {
    let u = uniform(material, name)?;
    let text = text.trim();
    match u.kind {
        UniformKind::Float { min, max, .. } => {
            let v: f32 = text.parse().map_err(|_| bad(name, format!("must be a number, not `{text}`")))?;
            if !(v.is_finite() && (min..=max).contains(&v)) {
                return Err(bad(name, format!("must be from {min} to {max}, not {text}")));
            }
            Ok(vec![v.to_bits()])
        }
        UniformKind::Int { min, max, .. } => {
            let v: u32 = text.parse().map_err(|_| {
                bad(name, format!("must be a whole number from {min} to {max}, not `{text}`"))
            })?;
            if !(min..=max).contains(&v) {
                return Err(bad(name, format!("must be from {min} to {max}, not {text}")));
            }
            Ok(vec![v])
        }
        UniformKind::Toggle { .. } => match text {
            "true" | "on" | "1" | "yes" => Ok(vec![1]),
            "false" | "off" | "0" | "no" => Ok(vec![0]),
            _ => Err(bad(name, format!("must be true or false, not `{text}`"))),
        },
        UniformKind::Color { .. } => {
            parse_color(text).map(|c| c.iter().map(|x| x.to_bits()).collect()).ok_or_else(|| {
                bad(name, format!("must be a colour, `r,g,b` from 0 to 1 or `#rrggbb`, not `{text}`"))
            })
        }
    }
}

/// `r,g,b` (linear, each 0 to 1) or `#rrggbb` (sRGB) as linear RGB.
fn parse_color(text: &str) -> Option<[f32; 3]> {
    if let Some(hex) = text.strip_prefix('#') {
        if hex.len() != 6 || !hex.is_ascii() {
            return None;
        }
        let mut c = [0.0; 3];
        for (i, v) in c.iter_mut().enumerate() {
            let s = u8::from_str_radix(&hex[2 * i..2 * i + 2], 16).ok()? as f32 / 255.0;
            *v = if s <= 0.04045 { s / 12.92 } else { ((s + 0.055) / 1.055).powf(2.4) };
        }
        return Some(c);
    }
    let parts: Vec<f32> = text.split(',').map(|s| s.trim().parse().ok()).collect::<Option<_>>()?;
    let c: [f32; 3] = parts.try_into().ok()?;
    c.iter().all(|x| (0.0..=1.0).contains(x)).then_some(c)
}

/// Sets parameter `name` of `material` in `values` from `text` (see [`set_words`]).
pub fn set(
    material: &dyn Material,
    values: &mut UniformValues,
    name: &str,
    text: &str,
) -> Result<(), MaterialError> {
    let words = set_words(material, name, text)?;
    let u = uniform(material, name)?;
    match u.kind {
        UniformKind::Int { .. } => values.set_u32(name, words[0])?,
        UniformKind::Toggle { .. } => values.set_bool(name, words[0] != 0)?,
        _ => values.set_f32(name, &words.iter().map(|&w| f32::from_bits(w)).collect::<Vec<_>>())?,
    }
    Ok(())
}

/// One line on a parameter: its kind, default and range.
#[must_use]
pub fn describe(u: &Uniform) -> String {
    match u.kind {
        UniformKind::Float { default, min, max } => format!("float, default {default}, {min} to {max}"),
        UniformKind::Int { default, min, max } => format!("integer, default {default}, {min} to {max}"),
        UniformKind::Toggle { default } => format!("toggle, default {default}"),
        UniformKind::Color { default: [r, g, b] } => format!("colour (linear RGB), default {r},{g},{b}"),
    }
}
