//! Renders the basis functions to PNG: F1, F2 - F1, F3 and cellnoise tile colours, 512x512,
//! on all cores with SIMD lanes, and reports the exact search's program size.
//!
//! `cargo run --release -p worley-cellular --example basis -- out/basis`

use std::path::{Path, PathBuf};
use std::time::Instant;

use worley_cellular::{Cellular, Region, hash};

fn save(path: &Path, size: u32, pixels: &[[u8; 3]]) -> Result<(), Box<dyn std::error::Error>> {
    let mut img = image::RgbImage::new(size, size);
    for (i, p) in pixels.iter().enumerate() {
        img.put_pixel(i as u32 % size, i as u32 / size, image::Rgb(*p));
    }
    img.save(path)?;
    println!("wrote {}", path.display());
    Ok(())
}

/// Colours a pixel from its F1..F4 and cell ids.
type Shade<'a> = &'a dyn Fn(&[f32], &[u32]) -> [u8; 3];

fn grey(v: f32) -> [u8; 3] {
    let g = (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8;
    [g, g, g]
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "out/basis".into()));
    std::fs::create_dir_all(&dir)?;
    let size = 512;
    let noise = Cellular::default().k(4).jitter(1.0).seed(1).build()?;
    let region = Region::image([0.0, 0.0], [size, size], 8.0 / size as f64);
    let t = Instant::now();
    let field = noise.render(&region)?;
    let secs = t.elapsed().as_secs_f64();
    println!(
        "rendered {size}x{size} F1..F4 (exact) in {:.1} ms: {:.1} ns/sample",
        secs * 1e3,
        secs * 1e9 / (size * size) as f64
    );
    let px = |f: Shade<'_>| -> Vec<[u8; 3]> {
        field.distances.chunks(4).zip(field.ids.chunks(4)).map(|(d, id)| f(d, id)).collect()
    };
    save(&dir.join("f1.png"), size, &px(&|d, _| grey(d[0] / 1.2)))?;
    save(&dir.join("f2_minus_f1.png"), size, &px(&|d, _| grey((d[1] - d[0]) * 2.0)))?;
    save(&dir.join("f3.png"), size, &px(&|d, _| grey(d[2] / 1.6)))?;
    save(
        &dir.join("cellnoise.png"),
        size,
        &px(&|d, id| {
            let c = hash::cellnoise::<f32>(std::num::Wrapping(id[0]));
            let mortar = ((d[1] - d[0]) * 12.0).clamp(0.0, 1.0);
            c.0.map(|v| ((0.25 + 0.75 * v) * mortar * 255.0) as u8)
        }),
    )?;
    Ok(())
}
