//! The viewer's command line, and what it starts with: material, values, remembered state.

use std::path::PathBuf;

use anyhow::{Context, bail};
use worley_materials::{Material, Preset};
use worley_shade::UniformValues;

use crate::state::ViewerState;

/// Design a cellular material interactively: every parameter is a live control, drawn on the
/// GPU (or on the CPU when there is no GPU adapter).
#[derive(Clone, Debug, Default, clap::Parser)]
#[command(name = "worley-viewer", version, about, long_about = None)]
pub struct Options {
    /// The material to open (`worley list` shows them); by default the last one shown.
    #[arg(long, short)]
    pub material: Option<String>,
    /// A preset (TOML, as `worley render --preset` reads) to start from.
    #[arg(long)]
    pub preset: Option<PathBuf>,
    /// Set a parameter, NAME=VALUE (after the preset); may be repeated.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Start with time stopped.
    #[arg(long)]
    pub paused: bool,
    /// Draw on the CPU even when there is a GPU adapter.
    #[arg(long)]
    pub cpu: bool,
    /// The state file [default: $XDG_CONFIG_HOME/worley/viewer.toml].
    #[arg(long)]
    pub state: Option<PathBuf>,
    /// Size of the window, in points.
    #[arg(long, default_value = "1280x800", value_parser = worley_cli::args::parse_size)]
    pub size: (u32, u32),
    /// Draw --frames frames, save a screenshot of the whole window to this PNG, and exit
    /// (the saved state is left alone).
    #[arg(long, value_name = "FILE")]
    pub screenshot: Option<PathBuf>,
    /// Frames to draw before the screenshot.
    #[arg(long, default_value_t = 10)]
    pub frames: u32,
}

/// What a session starts with.
pub struct Start {
    /// The material shown first.
    pub material: &'static dyn Material,
    /// Its values.
    pub values: UniformValues,
    /// The remembered state (with the command line applied).
    pub state: ViewerState,
    /// Where to save the state on exit (none for a screenshot run).
    pub state_path: Option<PathBuf>,
    /// A screenshot to take: file and frames to draw first.
    pub screenshot: Option<(PathBuf, u32)>,
}

impl Options {
    /// Reads the state and applies the command line to it; every bad material, preset or value
    /// is an error here, before a window opens.
    pub fn start(&self) -> anyhow::Result<Start> {
        let state_path = self.state.clone().or_else(ViewerState::default_path);
        let mut state = match &state_path {
            Some(path) => ViewerState::load(path).unwrap_or_else(|e| {
                eprintln!("worley-viewer: starting afresh, the saved state is unreadable: {e:#}");
                ViewerState::default()
            }),
            None => ViewerState::default(),
        };
        let preset = match &self.preset {
            Some(path) => {
                let text = std::fs::read_to_string(path)
                    .with_context(|| format!("cannot read {}", path.display()))?;
                Some(Preset::parse(&text).with_context(|| format!("preset {}", path.display()))?)
            }
            None => None,
        };
        let name = match (&self.material, &preset) {
            (Some(m), Some(p)) if *m != p.material => {
                bail!("the preset is for `{}`, not `{m}`", p.material)
            }
            (Some(m), _) => m.clone(),
            (None, Some(p)) => p.material.clone(),
            (None, None) => state.material.clone(),
        };
        let material = match worley_materials::get(&name) {
            Ok(m) => m,
            // A remembered material that no longer exists is forgotten; a named one is an error.
            Err(_) if self.material.is_none() && preset.is_none() => {
                worley_materials::get(&ViewerState::default().material)?
            }
            Err(e) => return Err(e.into()),
        };
        let mut values = state.values(material);
        if let Some(p) = &preset {
            p.apply(material, &mut values)?;
        }
        for s in &self.set {
            let (k, v) = s.split_once('=').with_context(|| format!("--set {s}: write it NAME=VALUE"))?;
            worley_materials::set(material, &mut values, k.trim(), v)?;
        }
        if let Some(path) = &self.screenshot {
            worley_cli::output::check_writable(path)?;
        }
        state.material = material.name().into();
        state.playing &= !self.paused;
        Ok(Start {
            material,
            values,
            state,
            state_path: if self.screenshot.is_some() { None } else { state_path },
            screenshot: self.screenshot.clone().map(|p| (p, self.frames)),
        })
    }
}
