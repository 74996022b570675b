//! Every material on the GPU against the native CPU render, and sliders that never rebuild.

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
