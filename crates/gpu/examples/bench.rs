//! Samples per second of every backend on this machine: CPU scalar (per point, one thread),
//! CPU lanes on all cores (region rendering), `eval` on all cores, and the GPU, for 2D F1 and
//! F1..F4 (exact search, jitter 1) at 512^2 and 2048^2 (or the sizes given). Prints a Markdown
//! table. On a GPU machine without Rust, `scripts/gpu-bench.sh` runs the binary built here.
//!
//! `cargo run --release -p worley-gpu --example bench [-- 512 2048 4096]`

use std::time::Instant;

use worley_cellular::{Cellular, Input, Region};
use worley_gpu::Gpu;
use worley_shade::{Evaluator, Grid, UniformValues};

/// Best of a few runs of `f`, in seconds.
fn best(runs: usize, mut f: impl FnMut() -> f64) -> f64 {
    (0..runs).map(|_| f()).fold(f64::INFINITY, f64::min)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // SAFETY: first thing in `main`, before any other thread starts.
    unsafe { worley_gpu::set_runtime_dir_if_missing() };
    let sizes: Vec<u32> = std::env::args().skip(1).filter_map(|a| a.parse().ok()).collect();
    let sizes = if sizes.is_empty() { vec![512, 2048] } else { sizes };
    let gpu = match Gpu::new() {
        Ok(g) => {
            println!("GPU: {}", g.adapter());
            Some(g)
        }
        Err(e) => {
            println!("GPU: none ({e})");
            None
        }
    };
    println!(
        "CPU: {} threads, lanes under {:?}\n",
        rayon::current_num_threads(),
        worley_shade::Isa::active()
    );
    println!("| case | size | scalar, 1 thread | lanes, all cores | eval, all cores | GPU | GPU timing |");
    println!("|---|---|---|---|---|---|---|");
    for k in [1, 4] {
        let noise = Cellular::default().k(k).jitter(1.0).seed(1).build()?;
        let program = noise.program("cellular", Input::Position)?.keep_outputs(&["distance", "id"])?;
        let ev = Evaluator::new(&program);
        let u = UniformValues::defaults(&program);
        let kernel = gpu.as_ref().map(|g| g.kernel(&program, "p", 2)).transpose()?;
        for &n in &sizes {
            let samples = (n as usize) * (n as usize);
            let spacing = 64.0 / n as f64;
            let region = Region::image([0.0, 0.0], [n, n], spacing);
            let grid = Grid::image(n, n, [0.0, 0.0], spacing as f32);
            let per_s = |secs: f64| format!("{:.1} M/s", samples as f64 / secs / 1e6);
            // The scalar path on a 256^2 corner (it is slow), scaled to samples per second.
            let corner = 256.min(n);
            let scalar = best(2, || {
                let t = Instant::now();
                for y in 0..corner {
                    for x in 0..corner {
                        let (c, l) = noise.region_point(&region, &[x, y]).expect("in range");
                        std::hint::black_box(noise.sample_split(&c, &l));
                    }
                }
                t.elapsed().as_secs_f64()
            }) * samples as f64
                / (corner as f64 * corner as f64);
            let lanes = best(3, || {
                let t = Instant::now();
                std::hint::black_box(noise.render(&region).expect("renders"));
                t.elapsed().as_secs_f64()
            });
            let eval = best(2, || {
                let t = Instant::now();
                std::hint::black_box(ev.run_grid("p", &grid, &u).expect("runs"));
                t.elapsed().as_secs_f64()
            });
            let (gpu_col, how) = match &kernel {
                Some(kernel) => {
                    kernel.render(&grid, &u)?; // warm up
                    let mut how = "wall clock, readback included";
                    let secs = best(3, || {
                        let r = kernel.render(&grid, &u).expect("renders");
                        if let Some(g) = r.gpu_seconds {
                            how = "GPU timestamps, compute only";
                            g
                        } else {
                            r.wall_seconds
                        }
                    });
                    (per_s(secs), how)
                }
                None => ("-".to_string(), "-"),
            };
            let case = if k == 1 { "2D F1" } else { "2D F1..F4" };
            println!(
                "| {case} | {n}^2 | {} | {} | {} | {gpu_col} | {how} |",
                per_s(scalar),
                per_s(lanes),
                per_s(eval)
            );
        }
    }
    Ok(())
}
