//! Writing files: never half-written (a temporary name in the same folder, then a rename), and
//! the encoders: PNG (8 or 16 bit), EXR (float, every channel), animated PNG, GIF.

use std::collections::BTreeSet;
use std::ffi::{OsStr, OsString};
use std::fs::{File, OpenOptions};
use std::io::{BufWriter, Seek, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, MutexGuard, PoisonError};

use anyhow::{Context, Result, bail};
use worley_materials::Image;

/// Writes `path` through `write`, to a temporary file in the same folder that is renamed into
/// place only when everything was written ([`stage`], then [`Staged::commit`]); a standard
/// stream, a device or a pipe directly.
pub fn atomic(path: &Path, write: impl FnOnce(&mut BufWriter<File>) -> Result<()>) -> Result<()> {
    stage(path, write)?.commit()
}

/// Where a write to a path goes.
enum Destination {
    /// Standard output or error, named as `/dev/stdout` or `/dev/fd/1`: written through the
    /// stream itself, so that a file it is redirected to is added to, as the shell asked, and
    /// not replaced.
    Stream(File),
    /// A device or a named pipe, which nothing can be renamed over: written in place.
    Device(PathBuf),
    /// A regular file, or none yet: replaced by a rename. A symbolic link is followed (the link
    /// stays); a dangling one is replaced by the file.
    File(PathBuf),
}

impl Destination {
    fn of(path: &Path) -> Self {
        if let Some(stream) = standard_stream(path) {
            return Destination::Stream(stream);
        }
        let is_link = std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_symlink());
        let target =
            is_link.then(|| std::fs::canonicalize(path).ok()).flatten().unwrap_or_else(|| path.into());
        if std::fs::metadata(&target).is_ok_and(|m| !m.is_file() && !m.is_dir()) {
            Destination::Device(target)
        } else {
            Destination::File(target)
        }
    }
}

/// The standard stream that `path` names, as its own handle.
#[cfg(unix)]
fn standard_stream(path: &Path) -> Option<File> {
    use std::os::fd::AsFd;
    let fd = match path.to_str()? {
        "/dev/stdout" | "/dev/fd/1" | "/proc/self/fd/1" => std::io::stdout().as_fd().try_clone_to_owned(),
        "/dev/stderr" | "/dev/fd/2" | "/proc/self/fd/2" => std::io::stderr().as_fd().try_clone_to_owned(),
        _ => return None,
    };
    fd.ok().map(File::from)
}

/// The standard stream that `path` names (none but on Unix).
#[cfg(not(unix))]
fn standard_stream(_: &Path) -> Option<File> {
    None
}

/// A file written to a temporary name beside the one it is for, put in place by
/// [`Staged::commit`] and removed if dropped before: for one file, or for a set that must be
/// written whole or not at all (numbered frames).
#[must_use = "a staged file is removed unless committed"]
pub struct Staged {
    /// The temporary file and where it goes; none where the data went straight to a stream
    /// or device.
    rename: Option<(PathBuf, PathBuf)>,
    /// The name the user gave, for messages.
    shown: PathBuf,
}

/// The temporary files of the [`Staged`] writes of this process not yet put in place or
/// removed, for [`exit_removing_staged`].
static STAGED: Mutex<BTreeSet<PathBuf>> = Mutex::new(BTreeSet::new());

fn staged_files() -> MutexGuard<'static, BTreeSet<PathBuf>> {
    STAGED.lock().unwrap_or_else(PoisonError::into_inner)
}

/// Removes the temporary file of every staged write and ends the process with `code`: for a
/// handler of the signals that stop it (Ctrl-C), which would otherwise leave them behind. No
/// write stages a file once this has begun.
pub fn exit_removing_staged(code: i32) -> ! {
    let files = staged_files();
    for tmp in files.iter() {
        let _ = std::fs::remove_file(tmp);
    }
    std::process::exit(code)
}

impl Staged {
    /// A write of `shown` through the new file `tmp`, to be renamed to `target`: `tmp` made
    /// and listed in [`STAGED`] in one step.
    fn create(tmp: PathBuf, target: PathBuf, shown: &Path) -> std::io::Result<(File, Self)> {
        let mut files = staged_files();
        let file = File::create_new(&tmp)?;
        files.insert(tmp.clone());
        Ok((file, Staged { rename: Some((tmp, target)), shown: shown.to_path_buf() }))
    }

    /// Puts the file in place.
    pub fn commit(mut self) -> Result<()> {
        if let Some((tmp, target)) = &self.rename {
            std::fs::rename(tmp, target).with_context(|| format!("cannot write {}", self.shown.display()))?;
            staged_files().remove(tmp);
            self.rename = None;
        }
        Ok(())
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        if let Some((tmp, _)) = &self.rename {
            let _ = std::fs::remove_file(tmp);
            staged_files().remove(tmp);
        }
    }
}

/// Writes `path`'s contents through `write`: to a temporary file in its folder, with the
/// permissions of the file it replaces, for [`Staged::commit`] to rename into place; a
/// standard stream, a device or a pipe directly.
pub fn stage(path: &Path, write: impl FnOnce(&mut BufWriter<File>) -> Result<()>) -> Result<Staged> {
    let context = || format!("cannot write {}", path.display());
    let direct = |file| (file, Staged { rename: None, shown: path.to_path_buf() });
    // The staged write held from when its file is made, so that the file goes on any error.
    let destination = Destination::of(path);
    let to_stream = matches!(destination, Destination::Stream(_));
    let (file, staged) = match destination {
        Destination::Stream(stream) => direct(stream),
        Destination::Device(device) => {
            direct(OpenOptions::new().write(true).open(&device).with_context(context)?)
        }
        Destination::File(target) => {
            let tmp = temporary_name(writable_folder(path, &target)?);
            let old = std::fs::metadata(&target);
            let (file, staged) = Staged::create(tmp, target, path).with_context(context)?;
            if let Ok(old) = old {
                let _ = file.set_permissions(old.permissions());
            }
            (file, staged)
        }
    };
    let mut w = BufWriter::new(file);
    let written = write(&mut w).and_then(|()| {
        let file = w.into_inner().map_err(|e| e.into_error())?;
        if staged.rename.is_some() {
            file.sync_all()?;
        }
        Ok(())
    });
    match written {
        // A reader that closed the pipe took what it wanted, as with `-o -`.
        Err(e) if to_stream && is_broken_pipe(&e) => Ok(staged),
        written => written.with_context(context).map(|()| staged),
    }
}

/// Whether `e` comes of writing to a pipe that its reader closed.
fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.root_cause()
        .downcast_ref::<std::io::Error>()
        .is_some_and(|e| e.kind() == std::io::ErrorKind::BrokenPipe)
}

/// A name for a temporary file in `dir`, new in this process. Not named after the file: a
/// name near the system's limit of 255 bytes would overflow.
fn temporary_name(dir: &Path) -> PathBuf {
    static WRITES: AtomicU64 = AtomicU64::new(0);
    dir.join(format!(".worley-{}-{}.part", std::process::id(), WRITES.fetch_add(1, Ordering::Relaxed)))
}

/// Checks that `path` can be written as [`atomic`] writes it: a stream or device, or a file
/// whose folder exists and takes new files (tried with an empty one); for failing before long
/// work rather than after it.
pub fn check_writable(path: &Path) -> Result<()> {
    check_all_writable([path])
}

/// [`check_writable`] for every path of a set (a sequence's frames, a gallery's pictures),
/// each folder tried once.
pub fn check_all_writable(paths: impl IntoIterator<Item = impl AsRef<Path>>) -> Result<()> {
    let mut tried = BTreeSet::new();
    for path in paths {
        let path = path.as_ref();
        let Destination::File(target) = Destination::of(path) else { continue };
        let dir = writable_folder(path, &target)?;
        if tried.contains(dir) {
            continue;
        }
        // Made as a write is, and dropped: removed, whatever stops the process.
        let probe = Staged::create(temporary_name(dir), target.clone(), path);
        probe.map(drop).with_context(|| {
            format!("cannot write {}: no file can be made in the folder {}", path.display(), dir.display())
        })?;
        tried.insert(dir.to_path_buf());
    }
    Ok(())
}

/// The folder of `target` (where `path`, the name the user gave, leads), if it is a folder
/// and `target` is not one.
fn writable_folder<'a>(path: &Path, target: &'a Path) -> Result<&'a Path> {
    if path.as_os_str().as_encoded_bytes().ends_with(b"/") {
        bail!("cannot write {}: a name that ends in / names a folder", path.display());
    }
    if target.is_dir() {
        bail!("cannot write {}: it is a folder", path.display());
    }
    let dir = match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    match std::fs::metadata(dir) {
        Ok(m) if m.is_dir() => Ok(dir),
        Ok(_) => bail!("cannot write {}: {} is not a folder", path.display(), dir.display()),
        Err(_) => bail!("cannot write {}: the folder {} does not exist", path.display(), dir.display()),
    }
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
pub fn exr(mut w: impl Write + Seek, image: &Image) -> Result<()> {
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
    let image = exr::prelude::Image::from_layer(layer);
    // The encoder seeks back to fill in its table of offsets: a pipe gets the file whole.
    if w.stream_position().is_ok() {
        image.write().to_buffered(w).context("cannot encode the EXR file")
    } else {
        let mut file = std::io::Cursor::new(Vec::new());
        image.write().to_buffered(&mut file).context("cannot encode the EXR file")?;
        Ok(w.write_all(file.get_ref())?)
    }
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
