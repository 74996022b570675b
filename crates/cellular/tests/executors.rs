//! One case table through the recorded program: `eval` gives the scalar path's bits, and the
//! WGSL validates. (The SIMD lanes are held to the scalar path by the render tests.)

use worley_cellular::Input;
use worley_shade::{Column, Evaluator, UniformValues, wgsl};

use worley_cellular::oracle::{Rng, case_table};

#[test]
fn scalar_and_eval_agree_bit_for_bit_and_the_wgsl_validates() {
    for cfg in case_table() {
        let noise = cfg.build().unwrap();
        let dims = cfg.dims;
        let program = noise.program("cellular", Input::Split).unwrap();
        let mut rng = Rng(99);
        let n = 512;
        let cells: Vec<Vec<i32>> = (0..n).map(|_| (0..dims).map(|_| rng.cell()).collect()).collect();
        let locals: Vec<Vec<f32>> = (0..n).map(|_| (0..dims).map(|_| rng.unit()).collect()).collect();
        let mut cols = Vec::new();
        for a in 0..dims {
            cols.push(Column::from_u32(&cells.iter().map(|c| c[a] as u32).collect::<Vec<_>>()));
        }
        for a in 0..dims {
            cols.push(Column::from_f32(&locals.iter().map(|l| l[a]).collect::<Vec<_>>()));
        }
        let out = Evaluator::new(&program).run(&cols, &UniformValues::defaults(&program)).unwrap();
        for i in 0..n {
            let s = noise.sample_split(&cells[i], &locals[i]);
            for k in 0..cfg.k {
                assert_eq!(out[k].words[i], s.distances[k].to_bits(), "{cfg:?}: F{} at sample {i}", k + 1);
                assert_eq!(out[cfg.k + k].words[i], s.ids[k], "{cfg:?}: id");
            }
        }
        wgsl::validate(&wgsl::function(&program)).unwrap_or_else(|e| panic!("{cfg:?}: {e}"));
    }
}
