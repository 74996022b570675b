//! The viewer's tests: its state file, the UI driven in-process (egui_kittest, drawing on the
//! GPU), and the real window under Xvfb.

mod state;
mod ui;
mod window;

/// A fresh folder under the target directory for one test's files.
pub fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("viewer").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a scratch folder");
    dir
}

/// How far an 8-bit sRGB picture of the window is from the CPU's render of the same values:
/// the share of pixels whose largest channel difference exceeds `tolerance` levels.
pub fn mismatch_share(shown: &[[u8; 3]], reference: &[u8], tolerance: u8) -> f64 {
    assert_eq!(shown.len() * 3, reference.len(), "same size");
    let bad = shown
        .iter()
        .zip(reference.chunks_exact(3))
        .filter(|(a, b)| a.iter().zip(b.iter()).any(|(x, y)| x.abs_diff(*y) > tolerance))
        .count();
    bad as f64 / shown.len() as f64
}

/// The pixels of `rect` (x, y, width, height, in pixels) of an RGBA image, as RGB.
pub fn crop(image: &image::RgbaImage, rect: [u32; 4]) -> Vec<[u8; 3]> {
    let [x0, y0, w, h] = rect;
    (y0..y0 + h)
        .flat_map(|y| (x0..x0 + w).map(move |x| (x, y)))
        .map(|(x, y)| {
            let p = image.get_pixel(x, y).0;
            [p[0], p[1], p[2]]
        })
        .collect()
}
