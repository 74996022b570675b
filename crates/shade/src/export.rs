//! Export to other shading languages through naga's back ends.

use crate::error::ShadeError;
use crate::wgsl::{ComputeShader, validate};

/// A shading language a compute shader can be exported to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Lang {
    /// WGSL, as this crate writes it.
    Wgsl,
    /// GLSL 4.50 (desktop), compute stage.
    Glsl,
    /// HLSL, shader model 6.0.
    Hlsl,
    /// Metal Shading Language 2.0.
    Msl,
    /// SPIR-V 1.0 binary.
    SpirV,
}

impl Lang {
    /// Every language, in a fixed order.
    pub const ALL: [Lang; 5] = [Lang::Wgsl, Lang::Glsl, Lang::Hlsl, Lang::Msl, Lang::SpirV];

    /// The usual file extension.
    #[must_use]
    pub fn extension(self) -> &'static str {
        match self {
            Lang::Wgsl => "wgsl",
            Lang::Glsl => "comp",
            Lang::Hlsl => "hlsl",
            Lang::Msl => "metal",
            Lang::SpirV => "spv",
        }
    }
}

/// Shader code in some language: text, or SPIR-V words.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ShaderCode {
    /// Source text.
    Text(String),
    /// A SPIR-V module.
    SpirV(Vec<u32>),
}

impl ShaderCode {
    /// The bytes to write to a file (SPIR-V little-endian).
    #[must_use]
    pub fn to_bytes(&self) -> Vec<u8> {
        match self {
            ShaderCode::Text(s) => s.as_bytes().to_vec(),
            ShaderCode::SpirV(w) => w.iter().flat_map(|w| w.to_le_bytes()).collect(),
        }
    }
}

fn naga_error(stage: &str, e: impl std::fmt::Display) -> ShadeError {
    ShadeError::Naga { stage: stage.into(), message: e.to_string() }
}

/// Translates `shader` (entry point `main`) to `lang`, validating it with naga first.
pub fn export(shader: &ComputeShader, lang: Lang) -> Result<ShaderCode, ShadeError> {
    let (module, info) = validate(&shader.source)?;
    let stage = naga::ShaderStage::Compute;
    let entry = "main".to_string();
    Ok(match lang {
        Lang::Wgsl => ShaderCode::Text(shader.source.clone()),
        Lang::Glsl => {
            use naga::back::glsl;
            let options = glsl::Options { version: glsl::Version::Desktop(450), ..Default::default() };
            let pipeline = glsl::PipelineOptions { shader_stage: stage, entry_point: entry, multiview: None };
            let mut out = String::new();
            let mut w = glsl::Writer::new(
                &mut out,
                &module,
                &info,
                &options,
                &pipeline,
                naga::proc::BoundsCheckPolicies::default(),
            )
            .map_err(|e| naga_error("GLSL", e))?;
            w.write().map_err(|e| naga_error("GLSL", e))?;
            ShaderCode::Text(out)
        }
        Lang::Hlsl => {
            use naga::back::hlsl;
            let options = hlsl::Options { shader_model: hlsl::ShaderModel::V6_0, ..Default::default() };
            let pipeline = hlsl::PipelineOptions { entry_point: Some((stage, entry)) };
            let mut out = String::new();
            let reflection = hlsl::Writer::new(&mut out, &options, &pipeline)
                .write(&module, &info, None)
                .map_err(|e| naga_error("HLSL", e))?;
            for r in reflection.entry_point_names {
                r.map_err(|e| naga_error("HLSL", e))?;
            }
            ShaderCode::Text(out)
        }
        Lang::Msl => {
            use naga::back::msl;
            let options = msl::Options { lang_version: (2, 0), ..Default::default() };
            let pipeline = msl::PipelineOptions { entry_point: Some((stage, entry)), ..Default::default() };
            let (out, translation) =
                msl::write_string(&module, &info, &options, &pipeline).map_err(|e| naga_error("MSL", e))?;
            for r in translation.entry_point_names {
                r.map_err(|e| naga_error("MSL", e))?;
            }
            ShaderCode::Text(out)
        }
        Lang::SpirV => {
            use naga::back::spv;
            let pipeline = spv::PipelineOptions { shader_stage: stage, entry_point: entry };
            let words = spv::write_vec(&module, &info, &spv::Options::default(), Some(&pipeline))
                .map_err(|e| naga_error("SPIR-V", e))?;
            ShaderCode::SpirV(words)
        }
    })
}
