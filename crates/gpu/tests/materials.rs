//! Every material on the GPU against the native CPU render, and sliders that never rebuild.

use worley_gpu::Encoding;
use worley_materials::color::srgb8;
use worley_materials::{Image, all, set, view_grid};

use super::gpu;

/// Colours and channels may differ by this much: the GPU fuses multiply-adds and rounds its
/// own way, and a highlight's power (exponent up to 90) magnifies the last bits.
const TOLERANCE: f32 = 2e-3;
/// Share of values allowed beyond [`TOLERANCE`]: samples within rounding of a cell border
/// may see the other cell.
const BORDER_SHARE: f64 = 2e-3;

#[test]
fn materials_on_the_gpu_match_the_cpu() {
    let Some(gpu) = gpu() else { return };
    let (w, h) = (64, 48);
    let mut worst = (0.0f32, 0.0f64);
    for m in all() {
        for sphere in ["false", "true"] {
            let mut v = m.defaults();
            for (k, x) in [("sphere", sphere), ("time", "0.3"), ("zoom", "1.3")] {
                set(&**m, &mut v, k, x).unwrap();
            }
            let cpu = m.render(&v, w, h).unwrap();
            let out = gpu.kernel(m.program(), "p", 2).unwrap().render(&view_grid(w, h), &v).unwrap();
            let on_gpu = Image::from_words(w, h, m.channels(), &out.words);
            assert_eq!(on_gpu.data.len(), cpu.data.len(), "{}: same shape", m.name());
            let diffs: Vec<f32> = cpu.data.iter().zip(&on_gpu.data).map(|(a, b)| (a - b).abs()).collect();
            let beyond =
                diffs.iter().filter(|&&d| d.is_nan() || d > TOLERANCE).count() as f64 / diffs.len() as f64;
            let within = diffs.iter().copied().filter(|&d| d <= TOLERANCE).fold(0.0, f32::max);
            assert!(beyond <= BORDER_SHARE, "{} (sphere {sphere}): {beyond:.4} of values differ", m.name());
            worst = (worst.0.max(within), worst.1.max(beyond));
        }
    }
    eprintln!("largest difference within tolerance {:.2e}, largest share beyond {:.2e}", worst.0, worst.1);
}

#[test]
fn moving_a_parameter_reuses_the_pipeline() {
    let Some(gpu) = gpu() else { return };
    let stone = worley_materials::get("stone").unwrap();
    let mut v = stone.defaults();
    let kernel = gpu.kernel(stone.program(), "p", 2).unwrap();
    let before = kernel.render(&view_grid(32, 32), &v).unwrap().words;
    let built = gpu.pipelines_created();
    set(stone, &mut v, "mortar", "0.4").unwrap();
    let again = gpu.kernel(stone.program(), "p", 2).unwrap();
    let after = again.render(&view_grid(32, 32), &v).unwrap().words;
    assert_ne!(before, after, "the parameter changes the picture");
    assert_eq!(gpu.pipelines_created(), built, "no new pipeline");
}

#[test]
fn a_canvas_holds_the_kernels_colour() {
    let Some(gpu) = gpu() else { return };
    let (w, h) = (70, 45); // not a multiple of the workgroup size
    let mut canvas = worley_gpu::Canvas::new(&gpu, w, h, Encoding::Linear).unwrap();
    let mut encoded = worley_gpu::Canvas::new(&gpu, w, h, Encoding::Srgb).unwrap();
    for name in ["tiles", "stone"] {
        let m = worley_materials::get(name).unwrap();
        let v = m.defaults();
        let kernel = gpu.kernel(m.program(), "p", 2).unwrap();
        let words = kernel.render(&view_grid(w, h), &v).unwrap().words;
        let built = gpu.pipelines_created();
        canvas.draw(&kernel, &view_grid(w, h), &v).unwrap();
        encoded.draw(&kernel, &view_grid(w, h), &v).unwrap();
        let texels = canvas.read().unwrap();
        let srgb = encoded.read().unwrap();
        assert_eq!(texels.len(), (w * h * 4) as usize);
        let stride = words.len() / (w * h) as usize;
        for (i, t) in texels.chunks_exact(4).enumerate() {
            for c in 0..3 {
                let want = f32::from_bits(words[i * stride + c]).clamp(0.0, 1.0);
                // Half floats keep 11 bits.
                assert!(
                    (t[c] - want).abs() <= want * 1e-3 + 1e-6,
                    "{name} texel {i}.{c}: {} vs {want}",
                    t[c]
                );
                // Rounding to 8 bits (half a level), half floats and the GPU's pow.
                let s = srgb[i * 4 + c];
                assert!(
                    (f32::from(srgb8(want)) - s * 255.0).abs() < 0.75,
                    "{name} texel {i}.{c}: sRGB {s} of {want}"
                );
            }
            assert_eq!(t[3], 1.0);
        }
        assert_eq!(gpu.pipelines_created(), built, "drawing builds no pipeline");
    }
    let e = canvas.draw(
        &gpu.kernel(worley_materials::get("cells").unwrap().program(), "p", 2).unwrap(),
        &view_grid(8, 8),
        &worley_materials::get("cells").unwrap().defaults(),
    );
    assert!(e.unwrap_err().to_string().contains("70x45"), "a grid of the wrong size is refused");
    assert!(worley_gpu::Canvas::new(&gpu, 0, 10, Encoding::Linear).is_err());
}
