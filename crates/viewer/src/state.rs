//! What the viewer remembers between runs: the material, each material's parameters, the
//! animation, and where files were last saved.
//!
//! The state is a TOML file. Every field has a default, so a file written by an older viewer
//! (or edited by hand) still loads: missing fields take their defaults, and a remembered
//! parameter that a material no longer has, or whose value is out of range, is dropped.

use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use worley_materials::{Material, Preset};
use worley_shade::UniformValues;

/// The viewer's remembered state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ViewerState {
    /// The material shown.
    pub material: String,
    /// Each material's parameters, by material name (as in a preset).
    pub params: BTreeMap<String, BTreeMap<String, toml::Value>>,
    /// Whether time runs.
    pub playing: bool,
    /// Loops of the animation per second.
    pub speed: f32,
    /// Size of a saved image, in pixels.
    pub image_size: [u32; 2],
    /// Where the last image was saved.
    pub image_path: String,
    /// Where the last preset was saved or loaded.
    pub preset_path: String,
    /// Where the last shader was saved.
    pub shader_path: String,
}

impl Default for ViewerState {
    fn default() -> Self {
        ViewerState {
            material: "stone".into(),
            params: BTreeMap::new(),
            playing: true,
            speed: 0.1,
            image_size: [1024, 1024],
            image_path: "worley.png".into(),
            preset_path: "worley.toml".into(),
            shader_path: "worley.wgsl".into(),
        }
    }
}

impl ViewerState {
    /// Where the state lives unless told otherwise: `$XDG_CONFIG_HOME/worley/viewer.toml`, or
    /// `~/.config/worley/viewer.toml`.
    #[must_use]
    pub fn default_path() -> Option<PathBuf> {
        let config = std::env::var_os("XDG_CONFIG_HOME")
            .filter(|d| !d.is_empty())
            .map(PathBuf::from)
            .or_else(|| std::env::var_os("HOME").map(|h| Path::new(&h).join(".config")))?;
        Some(config.join("worley").join("viewer.toml"))
    }

    /// Reads the state at `path`: the defaults when there is no file, an error when it is not
    /// a state file.
    pub fn load(path: &Path) -> anyhow::Result<ViewerState> {
        match std::fs::read_to_string(path) {
            Ok(text) => toml::from_str(&text)
                .map_err(|e| anyhow::anyhow!("{}: {}", path.display(), e.to_string().trim_end())),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(ViewerState::default()),
            Err(e) => Err(anyhow::anyhow!("cannot read {}: {e}", path.display())),
        }
    }

    /// Writes the state to `path` (making its folder), all or nothing.
    pub fn save(&self, path: &Path) -> anyhow::Result<()> {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir)?;
        }
        let text = toml::to_string(self)?;
        worley_cli::output::atomic(path, |f| Ok(f.write_all(text.as_bytes())?))
    }

    /// `material`'s remembered parameters over its defaults; values it cannot take are dropped.
    #[must_use]
    pub fn values(&self, material: &dyn Material) -> UniformValues {
        let mut values = material.defaults();
        for (name, value) in self.params.get(material.name()).into_iter().flatten() {
            let one = Preset {
                material: material.name().into(),
                params: BTreeMap::from([(name.clone(), value.clone())]),
            };
            // A parameter the material no longer has, or a value out of its range, is dropped.
            let _ = one.apply(material, &mut values);
        }
        values
    }

    /// Remembers `values` as `material`'s parameters.
    pub fn remember(&mut self, material: &dyn Material, values: &UniformValues) {
        self.params.insert(material.name().into(), Preset::capture(material, values).params);
    }
}
