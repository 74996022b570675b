//! Records a small generic function, prints its IR and WGSL, evaluates it on the CPU, and
//! writes it in every shading language naga can produce.
//!
//! `cargo run -p worley-shade --example ring -- out/shaders`

use worley_shade::{Column, Evaluator, Lang, Program, Real, RecF32, UniformValues, Vec2, export, wgsl};

/// A soft ring: 1 on the circle of the given radius, falling to 0 at `width` from it.
fn ring<R: Real>(p: Vec2<R>, radius: R, width: R) -> R {
    let d = (p.length() - radius).abs();
    R::one() - d.smoothstep(R::zero(), width)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::path::PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "out/shaders".into()));
    let program = Program::record("ring", |r| {
        let p: Vec2<RecF32> = r.input("p");
        let radius = r.float("radius", 0.6, 0.0..=1.0, "Radius of the ring.");
        let width = r.float("width", 0.1, 0.001..=0.5, "Half width of the soft edge.");
        r.output("value", ring(p, radius, width));
    })?;
    println!("{program}");
    let shader = wgsl::compute(&program, "p", 2)?;
    println!("{}", shader.source);

    // The interpreter and native f32 agree bit for bit.
    let xs: Vec<f32> = (0..8).map(|i| i as f32 * 0.125).collect();
    let out = Evaluator::new(&program)
        .run(&[Column::from_f32(&xs), Column::from_f32(&xs)], &UniformValues::defaults(&program))?;
    for (x, v) in xs.iter().zip(out[0].to_f32()) {
        let native = ring(Vec2::<f32>::from_fn(|_| *x), 0.6, 0.1);
        assert_eq!(v.to_bits(), native.to_bits());
        println!("ring({x}, {x}) = {v}");
    }

    std::fs::create_dir_all(&dir)?;
    for lang in Lang::ALL {
        let path = dir.join(format!("ring.{}", lang.extension()));
        std::fs::write(&path, export::export(&shader, lang)?.to_bytes())?;
        println!("wrote {}", path.display());
    }
    Ok(())
}
