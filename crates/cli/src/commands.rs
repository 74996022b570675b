//! The commands, each a function from validated arguments to files or a report.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;
use std::time::{Duration, Instant};

use anyhow::{Context, Result, anyhow, bail};
use indicatif::{ProgressBar, ProgressStyle};
use worley_materials::{Material, Preset, all, describe, evaluate, get, set, view_grid};
use worley_shade::{UniformValues, export, wgsl};

use worley_cli::args::{Backend, Cli, Command, Lang, Look, Preview};
use worley_cli::backend::Renderer;
use worley_cli::output::{self, FramePattern, Still, atomic};

/// Runs the command `cli` names.
pub fn run(cli: Cli) -> Result<()> {
    let quiet = cli.quiet;
    match cli.command {
        Command::List => list(),
        Command::Params { material } => params(&material),
        Command::Render { material, output, depth, look } => render(&material, &output, depth, &look, quiet),
        Command::Animate { material, output, frames, fps, look } => {
            animate(&material, &output, frames, fps, &look, quiet)
        }
        Command::Export { material, lang, output } => export_shader(&material, lang, &output),
        Command::Gallery { output, size, backend } => gallery(&output, size, backend, quiet),
        Command::Bench { size, frames, materials } => bench(size, frames, &materials),
        Command::View { args } => view(&args),
    }
}

/// Runs the viewer, `worley-viewer`, found beside this program or on the `PATH`.
fn view(args: &[std::ffi::OsString]) -> Result<()> {
    let name = format!("worley-viewer{}", std::env::consts::EXE_SUFFIX);
    let beside = std::env::current_exe().ok().and_then(|e| e.parent().map(|d| d.join(&name)));
    let program = beside.filter(|p| p.is_file()).unwrap_or_else(|| name.clone().into());
    let status = std::process::Command::new(&program).args(args).status().map_err(|e| {
        anyhow!(
            "cannot start {}: {e} (build it with `cargo build --release -p worley-viewer`, or run `cargo run --release -p worley-viewer`)",
            program.display()
        )
    })?;
    match status.code() {
        Some(0) => Ok(()),
        Some(code) => bail!("the viewer exited with code {code}"),
        None => bail!("the viewer was stopped by a signal"),
    }
}

/// A progress bar of `len` steps on standard error, or nothing when `quiet`.
fn bar(len: u64, quiet: bool, what: &str) -> ProgressBar {
    if quiet {
        return ProgressBar::hidden();
    }
    let pb = ProgressBar::new(len);
    pb.set_style(
        ProgressStyle::with_template("{msg:>12} [{bar:30}] {pos}/{len} {elapsed_precise} (eta {eta})")
            .expect("a valid template")
            .progress_chars("=> "),
    );
    pb.set_message(what.to_string());
    pb
}

/// A spinner for one long step.
fn spinner(quiet: bool, what: String) -> ProgressBar {
    if quiet {
        return ProgressBar::hidden();
    }
    let pb = ProgressBar::new_spinner();
    pb.set_message(what);
    pb.enable_steady_tick(Duration::from_millis(100));
    pb
}

fn list() -> Result<()> {
    let mut out = String::new();
    for m in all() {
        let _ = writeln!(out, "{:<14} {}", m.name(), m.doc());
    }
    print(&out)
}

/// Writes `text` to standard output, an error (not a panic) where it cannot, as on a full disk.
/// A reader that closed the pipe (`worley list | head -1`) took what it wanted: that is no
/// error.
fn print(text: &str) -> Result<()> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(e).context("cannot write to standard output")
        }
        _ => Ok(()),
    }
}

/// Writes a line to standard error, as `eprintln!` does but without its panic where standard
/// error is closed (`worley gallery 2>&1 | head -1`): the work goes on, unreported.
pub(crate) fn note(line: std::fmt::Arguments<'_>) {
    let _ = writeln!(std::io::stderr().lock(), "{line}");
}

fn params(name: &str) -> Result<()> {
    let m = get(name)?;
    let mut out = format!("{} — {}\n\n", m.name(), m.doc());
    for u in m.program().uniforms() {
        let _ = writeln!(out, "{:<18} {:<44} {}", u.name, describe(u), u.doc);
    }
    let _ = writeln!(out, "\nraw channels (EXR): {}", m.channels()[3..].join(", "));
    print(&out)
}

/// The material `name` with the parameters `look` gives: its preset, then `--set`, then the
/// `--preview` and `--seed` shorthands.
fn configure(name: &str, look: &Look) -> Result<(&'static dyn Material, UniformValues)> {
    let m = get(name)?;
    let mut values = m.defaults();
    if let Some(path) = &look.preset {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read the preset {}", path.display()))?;
        let preset =
            Preset::parse(&text).with_context(|| format!("the preset {} is not valid", path.display()))?;
        if preset.material != m.name() {
            bail!("the preset {} is for `{}`, not `{}`", path.display(), preset.material, m.name());
        }
        preset.apply(m, &mut values).with_context(|| format!("in the preset {}", path.display()))?;
    }
    for s in &look.set {
        let (k, v) = s.split_once('=').ok_or_else(|| anyhow!("`--set {s}`: write it as NAME=VALUE"))?;
        set(m, &mut values, k.trim(), v)?;
    }
    if let Some(p) = look.preview {
        values.set_bool("sphere", p == Preview::Sphere)?;
    }
    if let Some(seed) = look.seed {
        values.set_u32("seed", seed)?;
    }
    Ok((m, values))
}

fn render(name: &str, path: &Path, depth: u8, look: &Look, quiet: bool) -> Result<()> {
    let kind = output::still_kind(path)?;
    if kind == Still::Exr && depth != 8 {
        bail!("--depth is for PNG files: an EXR file always holds 32-bit floats");
    }
    output::check_writable(path)?;
    let (m, values) = configure(name, look)?;
    let (w, h) = look.size;
    let renderer = Renderer::new(look.backend)?;
    let pb = spinner(quiet, format!("rendering {} at {w}x{h} on the {}", m.name(), renderer.describe()));
    let image = renderer.render(m, &values, w, h)?;
    pb.finish_and_clear();
    atomic(path, |f| match kind {
        Still::Png => output::png(f, &image, depth),
        Still::Exr => output::exr(f, &image),
    })
}

/// Where `animate` puts its frames.
enum Movie {
    Apng,
    Gif,
    Numbered(FramePattern),
}

fn animate(name: &str, path: &Path, frames: u32, fps: f32, look: &Look, quiet: bool) -> Result<()> {
    let movie = if let Some(pattern) = FramePattern::new(path) {
        if output::extension(path).as_deref() != Some("png") {
            bail!(
                "numbered frames are PNG files: name them .png, as in frame_{{frame}}.png, not {}",
                path.display()
            );
        }
        Movie::Numbered(pattern)
    } else {
        match output::extension(path).as_deref() {
            Some("png" | "apng") => Movie::Apng,
            Some("gif") => Movie::Gif,
            _ => bail!(
                "cannot tell the format of {}: name it .png, .gif, or put {{frame}} in it",
                path.display()
            ),
        }
    };
    if !(1..=10_000).contains(&frames) {
        bail!("--frames must be from 1 to 10000, not {frames}");
    }
    if !(fps.is_finite() && (0.1..=240.0).contains(&fps)) {
        bail!("--fps must be from 0.1 to 240, not {fps}");
    }
    match &movie {
        Movie::Numbered(pattern) => output::check_all_writable((0..frames).map(|i| pattern.at(i)))?,
        Movie::Apng | Movie::Gif => output::check_writable(path)?,
    }
    let (m, mut values) = configure(name, look)?;
    let (w, h) = look.size;
    let renderer = Renderer::new(look.backend)?;
    let start: f32 = values.get("time").map_or(0.0, |t| f32::from_bits(t[0]));
    let pb = bar(u64::from(frames), quiet, "frames");
    // Frame `i`, rendered as the output needs it: a movie holds one frame at a time.
    let mut frame = |i: u32| {
        values.set_f32("time", &[start + i as f32 / frames as f32])?;
        let image = renderer.render(m, &values, w, h)?;
        pb.inc(1);
        Ok(image)
    };
    let made = match movie {
        Movie::Apng => atomic(path, |f| output::apng(f, frames, fps, frame)),
        Movie::Gif => atomic(path, |f| output::gif(f, frames, fps, frame)),
        // No partial sequence: every frame is staged, and put in place once all are written
        // (on an error, the staged ones go, and the files there before stay as they were).
        Movie::Numbered(pattern) => (0..frames)
            .map(|i| {
                let image = frame(i)?;
                output::stage(&pattern.at(i), |f| output::png(f, &image, 8))
            })
            .collect::<Result<Vec<_>>>()
            .and_then(|staged| staged.into_iter().try_for_each(output::Staged::commit)),
    };
    pb.finish_and_clear();
    made
}

fn export_shader(name: &str, lang: Lang, path: &Path) -> Result<()> {
    let m = get(name)?;
    let shader = wgsl::compute(m.program(), "p", 2)?;
    let lang = match lang {
        Lang::Wgsl => export::Lang::Wgsl,
        Lang::Glsl => export::Lang::Glsl,
        Lang::Hlsl => export::Lang::Hlsl,
        Lang::Msl => export::Lang::Msl,
        Lang::Spirv => export::Lang::SpirV,
    };
    let code = export::export(&shader, lang)?;
    if path == Path::new("-") {
        let export::ShaderCode::Text(text) = code else {
            bail!("SPIR-V is binary: give a file with -o");
        };
        return print(&text);
    }
    atomic(path, |f| Ok(f.write_all(&code.to_bytes())?))
}

/// Halves an image's colour (2x2 box filter) for the contact sheet.
fn thumbnail(rgb: &[u8], w: u32, h: u32) -> Vec<u8> {
    let (tw, th) = (w / 2, h / 2);
    let mut out = Vec::with_capacity((tw * th * 3) as usize);
    for y in 0..th {
        for x in 0..tw {
            for c in 0..3 {
                let at =
                    |dx: u32, dy: u32| u32::from(rgb[(((2 * y + dy) * w + 2 * x + dx) * 3 + c) as usize]);
                out.push(((at(0, 0) + at(1, 0) + at(0, 1) + at(1, 1) + 2) / 4) as u8);
            }
        }
    }
    out
}

fn gallery(dir: &Path, size: u32, backend: Backend, quiet: bool) -> Result<()> {
    worley_materials::check_size(size, size)?;
    if size < 2 {
        bail!(
            "--size must be at least 2 for the gallery, whose contact sheet halves every picture, not {size}"
        );
    }
    let renderer = Renderer::new(backend)?;
    std::fs::create_dir_all(dir).with_context(|| format!("cannot make the folder {}", dir.display()))?;
    let picture = |m: &dyn Material, preview: Preview| match preview {
        Preview::Flat => format!("{}.png", m.name()),
        Preview::Sphere => format!("{}_sphere.png", m.name()),
    };
    output::check_all_writable(
        all()
            .iter()
            .flat_map(|m| [picture(&**m, Preview::Flat), picture(&**m, Preview::Sphere)])
            .chain(["gallery.png".into(), "index.html".into()])
            .map(|name| dir.join(name)),
    )?;
    if !quiet {
        note(format_args!(
            "rendering {} materials at {size}x{size} on the {}",
            all().len(),
            renderer.describe()
        ));
    }
    let pb = bar(all().len() as u64 * 2, quiet, "pictures");
    let (tw, th) = (size / 2, size / 2);
    let columns = 4;
    let rows = (all().len() * 2).div_ceil(columns) as u32;
    let mut sheet = vec![0u8; (columns as u32 * tw * rows * th * 3) as usize];
    let mut html = String::from(
        "<!doctype html>\n<meta charset=\"utf-8\">\n<title>worley gallery</title>\n<style>body{font-family:sans-serif;background:#111;color:#ddd;max-width:1100px;margin:auto}img{width:48%;margin:1%}h2{margin-bottom:0}</style>\n<h1>worley: the paper's cellular materials</h1>\n",
    );
    let mut times = Vec::new();
    for (i, m) in all().iter().enumerate() {
        let _ = writeln!(html, "<h2>{}</h2>\n<p>{}</p>", m.name(), m.doc());
        for (j, preview) in [Preview::Flat, Preview::Sphere].into_iter().enumerate() {
            let mut values = m.defaults();
            values.set_bool("sphere", preview == Preview::Sphere)?;
            let t = Instant::now();
            let image = renderer.render(&**m, &values, size, size)?;
            times.push(t.elapsed());
            let file = picture(&**m, preview);
            atomic(&dir.join(&file), |f| output::png(f, &image, 8))?;
            let _ =
                writeln!(html, "<img src=\"{file}\" alt=\"{} {}\">", m.name(), ["flat", "on a sphere"][j]);
            let thumb = thumbnail(&image.rgb8(), size, size);
            let cell = i * 2 + j;
            let (cx, cy) = ((cell % columns) as u32, (cell / columns) as u32);
            for y in 0..th {
                let dst = (((cy * th + y) * columns as u32 * tw + cx * tw) * 3) as usize;
                sheet[dst..dst + (tw * 3) as usize]
                    .copy_from_slice(&thumb[(y * tw * 3) as usize..((y + 1) * tw * 3) as usize]);
            }
            pb.inc(1);
        }
    }
    pb.finish_and_clear();
    atomic(&dir.join("gallery.png"), |f| {
        let mut enc = png::Encoder::new(f, columns as u32 * tw, rows * th);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut w = enc.write_header()?;
        w.write_image_data(&sheet)?;
        w.finish()?;
        Ok(())
    })?;
    let _ = writeln!(html, "<p>Rendered by <code>worley gallery</code> on the {}.</p>", renderer.describe());
    atomic(&dir.join("index.html"), |f| Ok(f.write_all(html.as_bytes())?))?;
    if !quiet {
        let total: Duration = times.iter().sum();
        note(format_args!(
            "wrote {} pictures, gallery.png and index.html to {} in {:.2} s",
            times.len(),
            dir.display(),
            total.as_secs_f64()
        ));
    }
    Ok(())
}

/// One backend for the benchmark: a name and how to render a frame, returning GPU seconds
/// where the adapter measures them.
type Frame<'a> = Box<dyn Fn(&dyn Material, &UniformValues) -> Result<Option<f64>> + 'a>;

fn bench(size: u32, frames: u32, only: &[String]) -> Result<()> {
    worley_materials::check_size(size, size)?;
    let materials: Vec<&dyn Material> = if only.is_empty() {
        all().iter().map(|m| &**m).collect()
    } else {
        let mut named: Vec<&dyn Material> = Vec::new();
        for m in only.iter().map(|n| get(n)) {
            let m = m?;
            if !named.iter().any(|n| n.name() == m.name()) {
                named.push(m);
            }
        }
        named
    };
    let gpu = worley_gpu::Gpu::new().ok();
    let cpu = Renderer::Cpu.describe();
    let mut backends: Vec<(String, Frame<'_>)> = vec![
        (
            format!("native ({cpu})"),
            Box::new(|m, v| m.render(v, size, size).map(|_| None).map_err(Into::into)),
        ),
        (
            "eval (interpreter)".into(),
            Box::new(|m, v| evaluate(m, v, size, size).map(|_| None).map_err(Into::into)),
        ),
    ];
    if let Some(g) = &gpu {
        backends.push((
            format!("GPU ({})", g.adapter().name),
            Box::new(move |m, v| {
                let out = g.kernel(m.program(), "p", 2)?.render(&view_grid(size, size), v)?;
                Ok(out.gpu_seconds)
            }),
        ));
    } else {
        note(format_args!("no GPU adapter found: benchmarking the CPU only"));
    }
    let mut table = format!("frames per second at {size}x{size}\n\n| material |");
    for (name, _) in &backends {
        let _ = write!(table, " {name} |");
    }
    let _ = write!(table, "\n|---|{}\n", "---|".repeat(backends.len()));
    for m in materials {
        let _ = write!(table, "| {} |", m.name());
        let values = m.defaults();
        for (_, frame) in &backends {
            frame(m, &values)?;
            let (mut wall, mut gpu_time) = (Duration::ZERO, Some(0.0));
            for _ in 0..frames {
                let t = Instant::now();
                let g = frame(m, &values)?;
                wall += t.elapsed();
                gpu_time = gpu_time.zip(g).map(|(a, b)| a + b);
            }
            let seconds = gpu_time.unwrap_or(wall.as_secs_f64()) / f64::from(frames);
            let _ = write!(table, " {:.1} |", 1.0 / seconds);
        }
        table.push('\n');
    }
    print(&table)
}
