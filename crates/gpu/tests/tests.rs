//! GPU tests, on whatever adapter wgpu finds (lavapipe in CI). Without an adapter they say so
//! and pass, unless `WORLEY_REQUIRE_GPU=1`, where they fail.

use worley_cellular::oracle::case_table;
use worley_cellular::{Cellular, Input};
use worley_gpu::{Gpu, test_gpu};
use worley_shade::{Evaluator, Grid, ScalarType, UniformValues};

fn gpu() -> Option<Gpu> {
    let g = test_gpu().expect("a GPU adapter (WORLEY_REQUIRE_GPU=1)");
    if let Some(g) = &g {
        eprintln!("adapter: {}", g.adapter());
    }
    g
}

/// A grid of `dims` dimensions (1 to 4; the fourth coordinate fixed by the origin).
fn grid(dims: usize) -> Grid {
    let s = 0.137;
    let mut g = Grid {
        size: [1, 1, 1],
        origin: [-3.31, 2.07, 5.5, 0.25],
        step: [[s, 0.0, 0.0, 0.0], [0.0, s, 0.0, 0.0], [0.0, 0.0, s, 0.0]],
    };
    match dims {
        1 => g.size = [256, 1, 1],
        2 => g.size = [48, 40, 1],
        _ => g.size = [16, 12, 10],
    }
    g
}

/// The largest difference seen between GPU and CPU, per kind of output.
#[derive(Default, Debug)]
struct Diff {
    distance: f32,
    other: f32,
    ids_compared: usize,
}

fn compare(cfg: &Cellular, diff: &mut Diff, gpu: &Gpu) {
    let noise = cfg.build().unwrap();
    let program = noise.program("cellular", Input::Position).unwrap();
    let dims = cfg.dims.min(3);
    let g = grid(cfg.dims);
    let u = UniformValues::defaults(&program);
    let cpu = Evaluator::new(&program).run_grid("p", &g, &u).unwrap();
    let kernel = gpu.kernel(&program, "p", dims as u32).unwrap();
    let out = kernel.render(&g, &u).unwrap();
    assert_eq!(out.words.len(), cpu.len(), "{cfg:?}: same shape");
    // Which word of a sample is what.
    let mut kinds = Vec::new();
    for o in program.outputs() {
        for _ in 0..o.port.len {
            kinds.push((o.port.name.clone(), o.port.ty));
        }
    }
    let wps = kinds.len();
    let k = cfg.k;
    for (s, (c, w)) in cpu.chunks(wps).zip(out.words.chunks(wps)).enumerate() {
        let d: Vec<f32> = c[..k].iter().map(|&x| f32::from_bits(x)).collect();
        // Near-ties may legitimately swap order between CPU and GPU arithmetic.
        let tie = d.windows(2).any(|p| p[1] - p[0] < 1e-4);
        for (i, (name, ty)) in kinds.iter().enumerate() {
            match ty {
                ScalarType::F32 if !tie => {
                    let e = (f32::from_bits(c[i]) - f32::from_bits(w[i])).abs();
                    if name == "distance" {
                        diff.distance = diff.distance.max(e);
                    } else {
                        diff.other = diff.other.max(e);
                    }
                }
                ScalarType::U32 if !tie => {
                    assert_eq!(c[i], w[i], "{cfg:?}: {name} of sample {s}");
                    diff.ids_compared += 1;
                }
                _ => {}
            }
        }
    }
}

#[test]
fn cellular_case_table_matches_the_cpu() {
    let Some(gpu) = gpu() else { return };
    let mut diff = Diff::default();
    for cfg in case_table() {
        compare(&cfg, &mut diff, &gpu);
    }
    eprintln!("largest GPU-CPU differences: {diff:?}");
    assert!(diff.distance <= 1e-5, "{diff:?}");
    assert!(diff.other <= 1e-3, "{diff:?}");
    assert!(diff.ids_compared > 10_000);
}

#[test]
fn a_uniform_changes_the_output_without_a_new_pipeline() {
    let Some(gpu) = gpu() else { return };
    let noise = Cellular::default().k(1).build().unwrap();
    let program = noise.program("cellular", Input::Position).unwrap();
    let g = grid(2);
    let kernel = gpu.kernel(&program, "p", 2).unwrap();
    let mut u = UniformValues::defaults(&program);
    let a = kernel.render(&g, &u).unwrap();
    u.set_f32("jitter", &[0.25]).unwrap();
    let b = kernel.render(&g, &u).unwrap();
    assert_ne!(a.words, b.words);
    let again = gpu.kernel(&program, "p", 2).unwrap();
    let c = again.render(&g, &u).unwrap();
    assert_eq!(b.words, c.words);
    assert_eq!(gpu.pipelines_created(), 1, "one pipeline for one program, however many frames");
}

#[test]
fn a_tiled_render_equals_the_untiled_one() {
    let Some(gpu) = gpu() else { return };
    let noise = Cellular::default().dims(3).k(2).build().unwrap();
    let program = noise.program("cellular", Input::Position).unwrap();
    let g = grid(3);
    let kernel = gpu.kernel(&program, "p", 3).unwrap();
    let u = UniformValues::defaults(&program);
    let whole = kernel.render(&g, &u).unwrap();
    let tiled = kernel.render_tiled(&g, &u, 100).unwrap();
    assert_eq!(whole.tiles, 1);
    assert!(tiled.tiles > 10, "{} tiles", tiled.tiles);
    assert_eq!(whole.words, tiled.words);
}

mod materials;
