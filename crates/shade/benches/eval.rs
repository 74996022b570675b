//! The interpreter against native lanes on one program of about 300 ops: a PCG hash of the
//! 3x3 cells around a point and the minimum distance to their jittered points (a cellular F1
//! written out by hand, so this crate stays free of the noise crates).

#![allow(missing_docs)] // criterion_group! makes an undocumented function.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;
use worley_shade::{
    Column, Evaluator, F32x16, LaneKernel, Program, Real, RecF32, Uint, UniformValues, Vec2, dispatch,
};

#[inline(always)]
fn hash<R: Real>(x: R::U, y: R::U) -> (R::U, R::U) {
    let k = R::U::splat(1_664_525);
    let c = R::U::splat(1_013_904_223);
    let (mut a, mut b) = (x * k + c, y * k + c);
    a = a + b * k;
    b = b + a * k;
    a = a ^ a.shr(16);
    b = b ^ b.shr(16);
    a = a + b * k;
    b = b + a * k;
    (a, b)
}

#[inline(always)]
fn f1<R: Real>(p: Vec2<R>) -> R {
    let cell = p.floor();
    let local = p - cell;
    let (cx, cy) = (cell.x().to_i32(), cell.y().to_i32());
    let mut best = R::splat(1e9);
    for dy in [-1i32, 0, 1] {
        for dx in [-1i32, 0, 1] {
            let (hx, hy) = hash::<R>(cx + R::U::splat(dx as u32), cy + R::U::splat(dy as u32));
            let u = R::from_u32(hx.shr(8)) * (1.0 / 16_777_216.0);
            let v = R::from_u32(hy.shr(8)) * (1.0 / 16_777_216.0);
            let d = Vec2::<R>::from_fn(|i| [u + dx as f32, v + dy as f32][i]) - local;
            best = best.min(d.dot(d));
        }
    }
    best.sqrt()
}

const N: usize = 512 * 512;

fn points() -> (Vec<f32>, Vec<f32>) {
    (0..N).map(|i| ((i % 512) as f32 * 0.03125, (i / 512) as f32 * 0.03125)).unzip()
}

struct Native<'a>(&'a [f32], &'a [f32], &'a mut [f32]);
impl LaneKernel for Native<'_> {
    type Output = ();
    #[inline(always)]
    fn run(self) {
        for ((x, y), o) in
            self.0.chunks_exact(16).zip(self.1.chunks_exact(16)).zip(self.2.chunks_exact_mut(16))
        {
            let p = Vec2::<F32x16>::from_fn(|i| F32x16(std::array::from_fn(|l| [x, y][i][l])));
            o.copy_from_slice(&f1(p).0);
        }
    }
}

fn bench(c: &mut Criterion) {
    let program = Program::record("f1", |r| {
        let p: Vec2<RecF32> = r.input("p");
        r.output("f1", f1(p));
    })
    .unwrap();
    let ev = Evaluator::new(&program);
    let (xs, ys) = points();
    let cols = [Column::from_f32(&xs), Column::from_f32(&ys)];
    let u = UniformValues::defaults(&program);
    let mut g = c.benchmark_group(format!("f1_{}_ops", program.op_count()));
    g.throughput(Throughput::Elements(N as u64));
    g.bench_function("native_lanes_1_thread", |b| {
        let mut out = vec![0.0; N];
        b.iter(|| dispatch(Native(black_box(&xs), black_box(&ys), &mut out)));
    });
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    g.bench_function("eval_1_thread", |b| b.iter(|| pool.install(|| ev.run(black_box(&cols), &u).unwrap())));
    g.bench_function("eval_all_cores", |b| b.iter(|| ev.run(black_box(&cols), &u).unwrap()));
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
