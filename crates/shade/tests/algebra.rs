//! Laws of the shader algebra, as property tests over random programs.

use proptest::prelude::*;
use worley_shade::{
    Column, Evaluator, Program, Real, RecF32, ScalarType, Uniform, UniformKind, UniformValues, wgsl,
};

use crate::common::{inputs, same};

/// A random program of two floats `a`, `b` to two floats `a`, `b`: each step applies one of a
/// few operations to two earlier values.
#[derive(Clone, Debug)]
struct Recipe(Vec<(u8, usize, usize)>);

fn recipe() -> impl Strategy<Value = Recipe> {
    prop::collection::vec((0u8..9, 0usize..64, 0usize..64), 1..24).prop_map(Recipe)
}

fn apply<R: Real>(recipe: &Recipe, a: R, b: R) -> (R, R) {
    let mut vals = vec![a, b];
    for &(op, i, j) in &recipe.0 {
        let (x, y) = (vals[i % vals.len()], vals[j % vals.len()]);
        vals.push(match op {
            0 => x + y,
            1 => x - y,
            2 => x * y,
            3 => x.min(y),
            4 => x.max(y) * 0.5,
            5 => x.abs().sqrt(),
            6 => x.floor() + y.fract(),
            7 => x.sin(),
            _ => R::select(x.lt(y), y - x, x * 0.75),
        });
    }
    let n = vals.len();
    (vals[n - 1], vals[n - 2])
}

fn program(name: &str, recipe: &Recipe, outputs: &[&str]) -> Program {
    Program::record(name, |r| {
        let a: RecF32 = r.input("a");
        let b: RecF32 = r.input("b");
        let (x, y) = apply(recipe, a, b);
        for &o in outputs {
            r.output(o, if o == "a" { x } else { y });
        }
    })
    .expect("records")
}

/// Evaluates `p` on the CPU, after checking that its WGSL passes naga (every program these
/// tests make, composed ones included).
fn eval(p: &Program, cols: &[Column]) -> Vec<Vec<u32>> {
    wgsl::validate(&wgsl::function(p)).unwrap_or_else(|e| panic!("{}: {e}", p.name()));
    Evaluator::new(p)
        .run(cols, &UniformValues::defaults(p))
        .expect("runs")
        .into_iter()
        .map(|c| c.words)
        .collect()
}

fn cols(n: usize) -> Vec<Column> {
    vec![Column::from_f32(&inputs(n, 7)), Column::from_f32(&inputs(n, 8))]
}

fn assert_same_words(x: &[Vec<u32>], y: &[Vec<u32>]) -> Result<(), TestCaseError> {
    prop_assert_eq!(x.len(), y.len());
    for (cx, cy) in x.iter().zip(y) {
        for (&u, &v) in cx.iter().zip(cy) {
            prop_assert!(same(ScalarType::F32, u, v), "{:e} vs {:e}", f32::from_bits(u), f32::from_bits(v));
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn connect_is_associative_and_means_composition(p in recipe(), q in recipe(), r in recipe()) {
        let (p, q, r) = (program("p", &p, &["a", "b"]), program("q", &q, &["a", "b"]), program("r", &r, &["a", "b"]));
        let left = p.connect(&q).unwrap().connect(&r).unwrap();
        let right = p.connect(&q.connect(&r).unwrap()).unwrap();
        let c = cols(256);
        let l = eval(&left, &c);
        assert_same_words(&l, &eval(&right, &c))?;
        // And both are "run p, then q, then r".
        let step = |p: &Program, c: Vec<Vec<u32>>| eval(p, &c.into_iter().map(|w| Column { ty: ScalarType::F32, words: w }).collect::<Vec<_>>());
        let seq = step(&r, step(&q, eval(&p, &c)));
        assert_same_words(&l, &seq)?;
        // By name, the same wiring (outputs and inputs are both called a, b).
        assert_same_words(&l, &eval(&p.connect_by_name(&q).unwrap().connect_by_name(&r).unwrap(), &c))?;
    }

    #[test]
    fn bind_then_evaluate_is_evaluate_with_the_value(p in recipe(), k in 0usize..12) {
        let v = inputs(12, 5)[k];
        let p = program("p", &p, &["a", "b"]);
        let bound = p.bind_f32("a", &[v]).unwrap();
        prop_assert_eq!(bound.inputs().len(), 1);
        let c = cols(128);
        let with_value = eval(&p, &[Column::from_f32(&vec![v; 128]), c[1].clone()]);
        assert_same_words(&eval(&bound, &c[1..]), &with_value)?;
        // Binding to a uniform, then freezing it at the value, is the same again.
        let u = Uniform { name: "level".into(), doc: "A level.".into(), kind: UniformKind::Float { default: v, min: -4.0, max: 4.0 } };
        let via_uniform = p.bind_uniform("a", u).unwrap();
        assert_same_words(&eval(&via_uniform, &c[1..]), &with_value)?;
        let frozen = via_uniform.freeze("level", None).unwrap();
        prop_assert!(frozen.uniforms().is_empty());
        assert_same_words(&eval(&frozen, &c[1..]), &with_value)?;
        prop_assert_eq!(wgsl::function(&frozen), wgsl::function(&bound));
    }

    #[test]
    fn dead_outputs_vanish_from_the_wgsl(p in recipe()) {
        let both = program("p", &p, &["a", "b"]);
        let only_a = program("p", &p, &["a"]);
        let dropped = both.drop_outputs(&["b"]).unwrap();
        prop_assert_eq!(wgsl::function(&dropped), wgsl::function(&only_a));
        prop_assert_eq!(wgsl::function(&both.keep_outputs(&["a"]).unwrap()), wgsl::function(&only_a));
        prop_assert!(dropped.op_count() <= both.op_count());
    }

    #[test]
    fn combine_shares_inputs_and_keeps_both_outputs(p in recipe(), q in recipe()) {
        let p = program("p", &p, &["a", "b"]);
        let q = program("q", &q, &["a", "b"]).rename_output("a", "c").unwrap().rename_output("b", "d").unwrap();
        let both = p.combine(&q).unwrap();
        prop_assert_eq!(both.inputs().len(), 2);
        let c = cols(64);
        let mut want = eval(&p, &c);
        want.extend(eval(&q, &c));
        assert_same_words(&eval(&both, &c), &want)?;
    }
}

#[test]
fn a_uniform_changes_the_result_without_recording_again() {
    let p = Program::record("scaled", |r| {
        let x: RecF32 = r.input("x");
        let s = r.float("scale", 2.0, 0.0..=10.0, "Scale factor.");
        r.output("y", x * s);
    })
    .unwrap();
    let ev = Evaluator::new(&p);
    let c = [Column::from_f32(&[1.0, 2.0, 3.0])];
    let mut u = UniformValues::defaults(&p);
    assert_eq!(ev.run(&c, &u).unwrap()[0].to_f32(), vec![2.0, 4.0, 6.0]);
    u.set_f32("scale", &[0.5]).unwrap();
    assert_eq!(ev.run(&c, &u).unwrap()[0].to_f32(), vec![0.5, 1.0, 1.5]);
    assert!(u.set_f32("speed", &[1.0]).is_err());
    assert!(u.set_u32("scale", 1).is_err());
}

#[test]
fn mismatches_name_both_sides() {
    let a = Program::record("a", |r| {
        let x: RecF32 = r.input("x");
        r.output("y", x);
    })
    .unwrap();
    let b = Program::record("b", |r| {
        let x: worley_shade::RecU32 = r.input("y");
        r.output("z", x);
    })
    .unwrap();
    let e = a.connect(&b).unwrap_err().to_string();
    assert!(e.contains("a.y: f32") && e.contains("b.y: u32"), "{e}");
    let e = a.connect_by_name(&b).unwrap_err().to_string();
    assert!(e.contains("a.y") && e.contains("b.y"), "{e}");
}
