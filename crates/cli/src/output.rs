//! Writing files: never half-written (a temporary name in the same folder, then a rename), and
//! the encoders: PNG (8 or 16 bit), EXR (float, every channel), animated PNG, GIF.

use std::fs::File;
use std::io::{BufWriter, Seek, Write};
use std::path::Path;

use anyhow::{Context, Result, bail};
use worley_materials::Image;

/// Writes `path` through `write`, to a temporary file in the same folder that is renamed into
/// place only when everything was written.
pub fn atomic(path: &Path, write: impl FnOnce(&mut BufWriter<File>) -> Result<()>) -> Result<()> {
    let dir = check_writable(path)?;
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let tmp = dir.join(format!(".{name}.{}.part", std::process::id()));
    let result = write_then_rename(&tmp, path, write);
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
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
    let file = File::create(tmp).with_context(|| format!("cannot write {}", path.display()))?;
    let mut w = BufWriter::new(file);
    write(&mut w)?;
    w.into_inner().map_err(|e| e.into_error())?.sync_all()?;
    std::fs::rename(tmp, path).with_context(|| format!("cannot write {}", path.display()))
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

/// An animated PNG that loops forever, `fps` frames per second.
pub fn apng(w: impl Write, frames: &[Image], fps: f32) -> Result<()> {
    let first = &frames[0];
    let mut enc = png::Encoder::new(w, first.width, first.height);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_animated(frames.len() as u32, 0)?;
    let (num, den) = delay(fps);
    enc.set_frame_delay(num, den)?;
    let mut writer = enc.write_header()?;
    for f in frames {
        writer.write_image_data(&f.rgb8())?;
    }
    writer.finish()?;
    Ok(())
}

/// A GIF that loops forever (colours quantised to 256 per frame).
pub fn gif(w: impl Write, frames: &[Image], fps: f32) -> Result<()> {
    use image::codecs::gif::{GifEncoder, Repeat};
    let mut enc = GifEncoder::new_with_speed(w, 10);
    enc.set_repeat(Repeat::Infinite)?;
    let (num, den) = delay(fps);
    for f in frames {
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
