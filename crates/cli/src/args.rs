//! The command line, as clap derives it.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

/// Worley cellular textures: render, animate and export the paper's materials.
#[derive(Debug, Parser)]
#[command(name = "worley", version, about, long_about = None)]
pub struct Cli {
    /// Print nothing but errors (no progress bars).
    #[arg(long, short, global = true)]
    pub quiet: bool,
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Render every material, flat and on a sphere, to PNG files and an index.html.
    Gallery {
        /// Folder to write into (made if missing).
        #[arg(long, short)]
        output: PathBuf,
        /// Side of each picture in pixels.
        #[arg(long, default_value_t = 512)]
        size: u32,
        /// Where to render.
        #[arg(long, value_enum, default_value_t = Backend::Auto)]
        backend: Backend,
    },
    /// Render one material to a PNG (8 or 16 bit) or EXR (float, with raw channels) file.
    Render {
        /// The material (`worley list` shows them).
        material: String,
        /// Output file: .png or .exr.
        #[arg(long, short)]
        output: PathBuf,
        /// Bits per channel of a PNG.
        #[arg(long, default_value_t = 8, value_parser = parse_depth)]
        depth: u8,
        #[command(flatten)]
        /// How it is rendered.
        look: Look,
    },
    /// Render a looping animation (one loop of the points' motion) to an animated PNG, a GIF,
    /// or numbered PNG frames (a file name containing `{frame}`).
    Animate {
        /// The material.
        material: String,
        /// Output: .png (animated), .gif, or a .png name with `{frame}` in it (numbered frames).
        #[arg(long, short)]
        output: PathBuf,
        /// Number of frames in the loop.
        #[arg(long, default_value_t = 48)]
        frames: u32,
        /// Frames per second when played.
        #[arg(long, default_value_t = 24.0)]
        fps: f32,
        #[command(flatten)]
        /// How it is rendered.
        look: Look,
    },
    /// Write a material's shader for another engine.
    Export {
        /// The material.
        material: String,
        /// Shading language.
        #[arg(long, value_enum, default_value_t = Lang::Wgsl)]
        lang: Lang,
        /// Output file, or `-` for standard output (text languages only).
        #[arg(long, short)]
        output: PathBuf,
    },
    /// List the materials.
    List,
    /// List a material's parameters: name, kind, default, range and what it does.
    Params {
        /// The material.
        material: String,
    },
    /// Frames per second of every material on every backend.
    Bench {
        /// Side of the frame in pixels.
        #[arg(long, default_value_t = 512)]
        size: u32,
        /// Frames rendered per material and backend (after one warm-up frame).
        #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u32).range(1..))]
        frames: u32,
        /// Only these materials (default: all).
        #[arg(long = "material")]
        materials: Vec<String>,
    },
    /// Open the interactive viewer (`worley-viewer`), passing it the rest of the line
    /// (`worley view -- --help` lists its options).
    View {
        /// The viewer's options.
        #[arg(trailing_var_arg = true, allow_hyphen_values = true)]
        args: Vec<std::ffi::OsString>,
    },
}

/// How a material is rendered: its parameters, size, view and backend.
#[derive(Debug, Args)]
pub struct Look {
    /// Image size, WIDTHxHEIGHT.
    #[arg(long, default_value = "512x512", value_parser = parse_size)]
    pub size: (u32, u32),
    /// Set a parameter, NAME=VALUE (repeatable; `worley params MATERIAL` lists them).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Read parameters from a preset (TOML); `--set` values override it.
    #[arg(long)]
    pub preset: Option<PathBuf>,
    /// Where to render.
    #[arg(long, value_enum, default_value_t = Backend::Auto)]
    pub backend: Backend,
    /// Show the material flat or on a lit sphere.
    #[arg(long, value_enum)]
    pub preview: Option<Preview>,
    /// Pattern seed.
    #[arg(long)]
    pub seed: Option<u32>,
}

/// Where to render.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Backend {
    /// The GPU when one is found, else the CPU.
    Auto,
    /// SIMD lanes on all CPU cores.
    Cpu,
    /// The GPU (an error when there is none).
    Gpu,
}

/// Flat texture or lit sphere.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Preview {
    /// The texture itself.
    Flat,
    /// On a lit sphere, so relief reads.
    Sphere,
}

/// Shading languages for `export`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Lang {
    /// WGSL (WebGPU, wgpu).
    Wgsl,
    /// GLSL 4.50 (Vulkan/OpenGL).
    Glsl,
    /// HLSL shader model 6.0 (Direct3D).
    Hlsl,
    /// Metal Shading Language 2.0.
    Msl,
    /// SPIR-V binary.
    Spirv,
}

/// Parses a PNG bit depth.
fn parse_depth(s: &str) -> Result<u8, String> {
    match s {
        "8" => Ok(8),
        "16" => Ok(16),
        _ => Err(format!("a PNG has 8 or 16 bits per channel, not `{s}`")),
    }
}

/// Parses `WIDTHxHEIGHT`.
pub fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let bad = || format!("`{s}` is not a size like 512x512");
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(bad)?;
    let (w, h): (u32, u32) = (w.trim().parse().map_err(|_| bad())?, h.trim().parse().map_err(|_| bad())?);
    worley_materials::check_size(w, h).map_err(|e| e.to_string())?;
    Ok((w, h))
}
