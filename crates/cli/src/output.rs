//! Writing files: never half-written (a temporary name in the same folder, then a rename), and
//! the encoders: PNG (8 or 16 bit), EXR (float, every channel), animated PNG, GIF.

use std::ffi::{OsStr, OsString};
use std::fs::{File, OpenOptions};
use std::io::{BufWriter, Seek, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use anyhow::{Context, Result, bail};
use worley_materials::Image;

/// Writes `path` through `write`, to a temporary file in the same folder that is renamed into
/// place only when everything was written. A `path` that is a symbolic link is written where
/// it points (the link stays); one that is not a regular file, such as `/dev/stdout` or a
/// named pipe, is written directly, as nothing can be renamed over it.
pub fn atomic(path: &Path, write: impl FnOnce(&mut BufWriter<File>) -> Result<()>) -> Result<()> {
    // A link is resolved to the file it names; a dangling one is replaced by the file.
    let is_link = std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_symlink());
    let resolved = if is_link { std::fs::canonicalize(path).ok() } else { None };
    let target = resolved.as_deref().unwrap_or(path);
    if std::fs::metadata(target).is_ok_and(|m| !m.is_file() && !m.is_dir()) {
        let file = OpenOptions::new()
            .write(true)
            .open(target)
            .with_context(|| format!("cannot write {}", path.display()))?;
        let mut w = BufWriter::new(file);
        let written = write(&mut w).and_then(|()| Ok(w.flush()?));
        return written.with_context(|| format!("cannot write {}", path.display()));
    }
    let dir = check_writable(target)?;
    // Not named after the file: a name near the system's limit of 255 bytes would overflow.
    static WRITES: AtomicU64 = AtomicU64::new(0);
    let tmp =
        dir.join(format!(".worley-{}-{}.part", std::process::id(), WRITES.fetch_add(1, Ordering::Relaxed)));
    let result = write_then_rename(&tmp, target, write);
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.with_context(|| format!("cannot write {}", path.display()))
}

/// Checks that `path` names a file in an existing folder (what [`atomic`] needs), returning
/// the folder; for failing before long work rather than after it.
pub fn check_writable(path: &Path) -> Result<&Path> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    if !dir.is_dir() {
        bail!("cannot write {}: the folder {} does not exist", path.display(), dir.display());
    }
    if path.is_dir() {
        bail!("cannot write {}: it is a folder", path.display());
    }
    Ok(dir)
}

fn write_then_rename(
    tmp: &Path,
    path: &Path,
    write: impl FnOnce(&mut BufWriter<File>) -> Result<()>,
) -> Result<()> {
    let mut w = BufWriter::new(File::create(tmp)?);
    write(&mut w)?;
    w.into_inner().map_err(|e| e.into_error())?.sync_all()?;
    Ok(std::fs::rename(tmp, path)?)
}

/// The file kinds `render` writes, from the extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Still {
    /// PNG.
    Png,
    /// OpenEXR.
    Exr,
}

/// The still-image kind of `path`, or an error naming the ones there are.
pub fn still_kind(path: &Path) -> Result<Still> {
    match extension(path).as_deref() {
        Some("png") => Ok(Still::Png),
        Some("exr") => Ok(Still::Exr),
        _ => bail!("cannot tell the format of {}: name it .png or .exr", path.display()),
    }
}

/// The name of a numbered sequence of frames: a path with `{frame}` in it, cut there, each
/// piece's bytes kept as they are (a name need not be UTF-8).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FramePattern(Vec<OsString>);

impl FramePattern {
    /// What stands for the frame's number.
    const FRAME: &str = "{frame}";

    /// The pattern of `path`, or `None` where it has no `{frame}`.
    #[must_use]
    pub fn new(path: &Path) -> Option<Self> {
        let pieces = split(path.as_os_str(), Self::FRAME);
        (pieces.len() > 1).then_some(FramePattern(pieces))
    }

    /// The path of frame `i`: every `{frame}` replaced by `i` in four digits or more.
    #[must_use]
    pub fn at(&self, i: u32) -> PathBuf {
        let number = format!("{i:04}");
        let mut path = self.0[0].clone();
        for piece in &self.0[1..] {
            path.push(&number);
            path.push(piece);
        }
        PathBuf::from(path)
    }
}

/// `text` cut at every `sep`, byte for byte.
#[cfg(unix)]
fn split(text: &OsStr, sep: &str) -> Vec<OsString> {
    use std::os::unix::ffi::OsStrExt;
    let (bytes, sep) = (text.as_bytes(), sep.as_bytes());
    let mut pieces = Vec::new();
    let mut start = 0;
    let mut at = 0;
    while at + sep.len() <= bytes.len() {
        if &bytes[at..at + sep.len()] == sep {
            pieces.push(OsStr::from_bytes(&bytes[start..at]).to_owned());
            at += sep.len();
            start = at;
        } else {
            at += 1;
        }
    }
    pieces.push(OsStr::from_bytes(&bytes[start..]).to_owned());
    pieces
}

/// `text` cut at every `sep` (where the name is not Unicode, its odd parts replaced).
#[cfg(not(unix))]
fn split(text: &OsStr, sep: &str) -> Vec<OsString> {
    text.to_string_lossy().split(sep).map(OsString::from).collect()
}

/// The lower-case extension of `path`.
pub fn extension(path: &Path) -> Option<String> {
    path.extension().map(|e| e.to_string_lossy().to_ascii_lowercase())
}

/// A PNG of the image's colour, sRGB, 8 or 16 bits per channel.
pub fn png(w: impl Write, image: &Image, depth: u8) -> Result<()> {
    let mut enc = png::Encoder::new(w, image.width, image.height);
    enc.set_color(png::ColorType::Rgb);
    enc.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
    let writer = if depth == 16 {
        enc.set_depth(png::BitDepth::Sixteen);
        let mut writer = enc.write_header()?;
        let bytes: Vec<u8> = image.rgb16().iter().flat_map(|v| v.to_be_bytes()).collect();
        writer.write_image_data(&bytes)?;
        writer
    } else {
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc.write_header()?;
        writer.write_image_data(&image.rgb8())?;
        writer
    };
    writer.finish()?;
    Ok(())
}

/// An OpenEXR file of every channel as 32-bit floats: `R`, `G`, `B` (linear), then the raw
/// channels under their own names.
pub fn exr(w: impl Write + Seek, image: &Image) -> Result<()> {
    use exr::prelude::*;
    let n = image.channels.len();
    let channels: Vec<AnyChannel<FlatSamples>> = image
        .channels
        .iter()
        .enumerate()
        .map(|(c, name)| {
            let name = match name.as_str() {
                "r" => "R",
                "g" => "G",
                "b" => "B",
                other => other,
            };
            let samples = image.data.chunks_exact(n).map(|px| px[c]).collect();
            AnyChannel::new(name, FlatSamples::F32(samples))
        })
        .collect();
    let layer = Layer::new(
        (image.width as usize, image.height as usize),
        LayerAttributes::named("worley"),
        Encoding::FAST_LOSSLESS,
        AnyChannels::sort(channels.into()),
    );
    exr::prelude::Image::from_layer(layer).write().to_buffered(w).context("cannot encode the EXR file")?;
    Ok(())
}

/// An animated PNG of `count` frames that loops forever, `fps` frames per second, each frame
/// made by `frame` (given its index) as the file needs it, so that only one is held at a time.
pub fn apng(w: impl Write, count: u32, fps: f32, mut frame: impl FnMut(u32) -> Result<Image>) -> Result<()> {
    let first = frame(0)?;
    let mut enc = png::Encoder::new(w, first.width, first.height);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_animated(count, 0)?;
    let (num, den) = delay(fps);
    enc.set_frame_delay(num, den)?;
    let mut writer = enc.write_header()?;
    writer.write_image_data(&first.rgb8())?;
    for i in 1..count {
        writer.write_image_data(&frame(i)?.rgb8())?;
    }
    writer.finish()?;
    Ok(())
}

/// A GIF of `count` frames that loops forever (colours quantised to 256 per frame), each frame
/// made by `frame` as the file needs it.
pub fn gif(w: impl Write, count: u32, fps: f32, mut frame: impl FnMut(u32) -> Result<Image>) -> Result<()> {
    use image::codecs::gif::{GifEncoder, Repeat};
    let mut enc = GifEncoder::new_with_speed(w, 10);
    enc.set_repeat(Repeat::Infinite)?;
    let (num, den) = delay(fps);
    for i in 0..count {
        let f = frame(i)?;
        let rgba: Vec<u8> = f.rgb8().chunks_exact(3).flat_map(|p| [p[0], p[1], p[2], 255]).collect();
        let buffer = image::RgbaImage::from_raw(f.width, f.height, rgba).expect("sized");
        let delay = image::Delay::from_numer_denom_ms(u32::from(num) * 1000, u32::from(den));
        enc.encode_frame(image::Frame::from_parts(buffer, 0, 0, delay))?;
    }
    Ok(())
}

/// A frame's duration, `1 / fps` seconds, as a fraction of 16-bit integers.
fn delay(fps: f32) -> (u16, u16) {
    (100, (fps * 100.0).round().clamp(1.0, 65535.0) as u16)
}
