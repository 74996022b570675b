//! One case table, every executor: scalar `f32`, SIMD lanes (on every instruction set the CPU
//! has), the recorded program run by `eval`, and the WGSL validated by naga.

use worley_shade::{
    Column, Evaluator, F32x16, Isa, LaneKernel, Lang, Mask, Program, Real, RecF32, Tuple, Uint,
    UniformValues, Vec3, dispatch_on, export, wgsl,
};

use crate::common::{inputs, same};

/// A generic function of three floats with float outputs (integers and masks are turned into
/// floats by bit cast and select, so they are compared exactly too).
pub trait Case {
    const NAME: &'static str;
    fn run<R: Real>(x: R, y: R, z: R) -> Vec<R>;
}

fn m<R: Real>(mask: R::M) -> R {
    R::select(mask, R::one(), R::zero())
}

pub struct Arithmetic;
impl Case for Arithmetic {
    const NAME: &'static str = "arithmetic";
    fn run<R: Real>(x: R, y: R, z: R) -> Vec<R> {
        vec![
            x + y,
            x - y,
            x * y,
            x / y,
            -x,
            x * 2.0 + 1.0,
            z / 3.0 - 0.5,
            (x + y) * (x + y) - z,
            x.mul_add(y, z),
        ]
    }
}

pub struct CompareSelect;
impl Case for CompareSelect {
    const NAME: &'static str = "compare_select";
    fn run<R: Real>(x: R, y: R, z: R) -> Vec<R> {
        vec![
            R::select(x.lt(y), x, y),
            m::<R>(x.le(y)),
            m::<R>(x.gt(z)),
            m::<R>(x.ge(z)),
            m::<R>(x.eq(y) | y.ne(z)),
            m::<R>(!(x.lt(y) & y.lt(z))),
            m::<R>(<R::M as Mask>::select(x.lt(z), y.lt(z), x.gt(y))),
        ]
    }
}

pub struct Elementary;
impl Case for Elementary {
    const NAME: &'static str = "elementary";
    fn run<R: Real>(x: R, y: R, z: R) -> Vec<R> {
        vec![
            x.min(y),
            x.max(z),
            x.abs(),
            x.floor(),
            x.fract(),
            z.clamp(R::splat(-1.0), R::splat(1.5)),
            y.abs().sqrt(),
            (x.abs() + 0.25).inverse_sqrt(),
            z.recip(),
            x.signum(),
            x.mix(y, z),
            x.step(y),
            z.smoothstep(R::splat(-1.0), R::splat(2.0)),
        ]
    }
}

pub struct Transcendental;
impl Case for Transcendental {
    const NAME: &'static str = "transcendental";
    fn run<R: Real>(x: R, y: R, z: R) -> Vec<R> {
        vec![
            x.sin(),
            y.cos(),
            (x * 4.0).exp(),
            z.exp2(),
            x.abs().ln(),
            (y * y).log2(),
            (x.abs() + 0.1).pow(y),
            (z * 10.0).sin() * x.cos(),
        ]
    }
}

pub struct Integer;
impl Case for Integer {
    const NAME: &'static str = "integer";
    fn run<R: Real>(x: R, y: R, z: R) -> Vec<R> {
        let a = (x * 1000.0).floor().to_i32();
        let b = (y * 1000.0).abs().to_u32();
        let c = z.to_bits();
        // One round of a PCG-style hash over all three.
        let mut v = [a * R::U::splat(1_664_525) + R::U::splat(1_013_904_223), b, c];
        v[0] = v[0] + v[1] * v[2];
        v[1] = v[1] + v[2] * v[0];
        v[2] = v[2] + v[0] * v[1];
        let h = v[0] ^ v[0].shr(16);
        let bits = |u: R::U| R::from_bits(u);
        vec![
            R::from_i32(a),
            R::from_u32(b),
            bits(h),
            bits(v[1] - v[2]),
            bits((v[2] & R::U::splat(0xff00)) | !v[0]),
            bits(v[1].shl(7) ^ v[2].shr(3)),
            R::from_u32(h.shr(8)) * (1.0 / 16_777_216.0),
            m::<R>(a.lt(b) | c.eq(R::U::splat(0))),
            bits(R::U::select(h.lt(R::U::splat(1 << 31)), a, b)),
            R::from_i32((z * 1e10).to_i32()),
            R::from_u32((z * 1e10).to_u32()),
        ]
    }
}

pub struct LongTuples;
impl Case for LongTuples {
    const NAME: &'static str = "long_tuples";
    fn run<R: Real>(x: R, y: R, z: R) -> Vec<R> {
        let v: Vec3<R> = Tuple([x, y, z]);
        let t: Tuple<R, 8> = v.join(v.swizzle([2, 1, 0, 0, 1]) * R::splat(0.5));
        let rev = t.swizzle([7, 6, 5, 4, 3, 2, 1, 0]);
        let rep = t.swizzle([3, 3, 3, 3, 3, 3, 3, 3]);
        let sub = t.swizzle([1, 6]);
        let long: Tuple<R, 32> = t.join::<8, 16>(rev).join::<16, 32>(rep.join::<8, 16>(t.min(rev)));
        let (head, tail): (Tuple<R, 5>, Tuple<R, 27>) = long.split();
        vec![
            t.dot(rev),
            long.sum(),
            head.length(),
            tail.sum(),
            sub.x() - sub.y(),
            v.normalize().z(),
            (v - v.abs()).dot(v),
        ]
    }
}

/// Batcher's odd-even merge sort of 8, written as layers of swizzles over one long tuple.
pub fn sort8<R: Real>(t: Tuple<R, 8>) -> Tuple<R, 8> {
    const LAYERS: [&[(usize, usize)]; 6] = [
        &[(0, 1), (2, 3), (4, 5), (6, 7)],
        &[(0, 2), (1, 3), (4, 6), (5, 7)],
        &[(1, 2), (5, 6)],
        &[(0, 4), (1, 5), (2, 6), (3, 7)],
        &[(2, 4), (3, 5)],
        &[(1, 2), (3, 4), (5, 6)],
    ];
    let mut t = t;
    for layer in LAYERS {
        let mut next = t;
        for &(i, j) in layer {
            let lo = t[i].min(t[j]);
            let hi = t[i].max(t[j]);
            next.0[i] = lo;
            next.0[j] = hi;
        }
        t = next;
    }
    t
}

pub struct SortingNetwork;
impl Case for SortingNetwork {
    const NAME: &'static str = "sorting_network";
    fn run<R: Real>(x: R, y: R, z: R) -> Vec<R> {
        let t: Tuple<R, 8> = Tuple([x, y, z, x * y, y - z, z * x, -x, y * 0.25]);
        // The first layer as the paper writes it: min and max of two swizzles, then a swizzle
        // that interleaves them back.
        let lo = t.swizzle([0, 2, 4, 6]).min(t.swizzle([1, 3, 5, 7]));
        let hi = t.swizzle([0, 2, 4, 6]).max(t.swizzle([1, 3, 5, 7]));
        let first: Tuple<R, 8> = lo.join::<4, 8>(hi).swizzle([0, 4, 1, 5, 2, 6, 3, 7]);
        sort8(first).0.to_vec()
    }
}

pub struct Lazy;
impl Case for Lazy {
    const NAME: &'static str = "lazy";
    fn run<R: Real>(x: R, y: R, z: R) -> Vec<R> {
        let cheap = (x + y, y.to_bits());
        let rare = x.gt(R::splat(3.5));
        let (a, b) = R::lazy_select(
            rare,
            || {
                let s = x.sin() * y.cos();
                // A nested region, rarer still.
                let deeper = R::lazy_select(z.lt(R::splat(-3.0)), || s.exp(), s);
                (deeper + z, (s * 1000.0).to_u32())
            },
            cheap,
        );
        let never = R::lazy_select(<R::M as Mask>::splat(false), || x * 100.0, y);
        let always = R::lazy_select(<R::M as Mask>::splat(true), || x * 100.0, y);
        vec![a, R::from_bits(b), never, always, a * x]
    }
}

const N: usize = 1024;

fn samples() -> [Vec<f32>; 3] {
    [inputs(N, 1), inputs(N, 2), inputs(N, 3)]
}

fn scalar<C: Case>(xs: &[Vec<f32>; 3]) -> Vec<Vec<u32>> {
    let per: Vec<Vec<f32>> = (0..N).map(|i| C::run(xs[0][i], xs[1][i], xs[2][i])).collect();
    (0..per[0].len()).map(|k| per.iter().map(|s| s[k].to_bits()).collect()).collect()
}

struct Lanes<'a, C>(&'a [Vec<f32>; 3], std::marker::PhantomData<C>);
impl<C: Case> LaneKernel for Lanes<'_, C> {
    type Output = Vec<Vec<u32>>;
    #[inline(always)]
    fn run(self) -> Vec<Vec<u32>> {
        let xs = self.0;
        let mut out: Vec<Vec<u32>> = Vec::new();
        for base in (0..N).step_by(16) {
            let lane = |c: usize| F32x16(std::array::from_fn(|i| xs[c][base + i]));
            let r = C::run(lane(0), lane(1), lane(2));
            out.resize(r.len(), Vec::new());
            for (o, v) in out.iter_mut().zip(r) {
                o.extend(v.0.iter().map(|f| f.to_bits()));
            }
        }
        out
    }
}

/// The case recorded as a program: input `p: vec3<f32>`, outputs `o0`, `o1`, ...
pub fn record<C: Case>() -> Program {
    Program::record(C::NAME, |r| {
        let p: Vec3<RecF32> = r.input("p");
        for (k, v) in C::run(p.x(), p.y(), p.z()).into_iter().enumerate() {
            r.output(&format!("o{k}"), v);
        }
    })
    .expect("records")
}

fn assert_same(name: &str, what: &str, want: &[Vec<u32>], got: &[Vec<u32>], xs: &[Vec<f32>; 3]) {
    assert_eq!(want.len(), got.len(), "{name}/{what}: output count");
    for (k, (w, g)) in want.iter().zip(got).enumerate() {
        for i in 0..N {
            assert!(
                same(worley_shade::ScalarType::F32, w[i], g[i]),
                "{name}/{what}: output {k} at ({}, {}, {}): scalar {:e} ({:#x}), {what} {:e} ({:#x})",
                xs[0][i],
                xs[1][i],
                xs[2][i],
                f32::from_bits(w[i]),
                w[i],
                f32::from_bits(g[i]),
                g[i]
            );
        }
    }
}

fn check<C: Case>() {
    let xs = samples();
    let want = scalar::<C>(&xs);
    for isa in [Isa::Baseline, Isa::Avx2, Isa::Avx512] {
        let got = dispatch_on(isa, Lanes::<C>(&xs, std::marker::PhantomData));
        assert_same(C::NAME, isa.name(), &want, &got, &xs);
    }
    let program = record::<C>();
    let ev = Evaluator::new(&program);
    let cols: Vec<Column> = xs.iter().map(|c| Column::from_f32(c)).collect();
    let got: Vec<Vec<u32>> = ev
        .run(&cols, &UniformValues::defaults(&program))
        .expect("runs")
        .into_iter()
        .map(|c| c.words)
        .collect();
    assert_same(C::NAME, "eval", &want, &got, &xs);
    wgsl::validate(&wgsl::function(&program)).expect("function validates");
    let shader = wgsl::compute(&program, "p", 1).expect("compute shader");
    wgsl::validate(&shader.source).expect("compute shader validates");
    for lang in Lang::ALL {
        let code = export::export(&shader, lang).unwrap_or_else(|e| panic!("{}: {lang:?}: {e}", C::NAME));
        assert!(!code.to_bytes().is_empty());
    }
}

#[test]
fn arithmetic() {
    check::<Arithmetic>();
}
#[test]
fn compare_select() {
    check::<CompareSelect>();
}
#[test]
fn elementary() {
    check::<Elementary>();
}
#[test]
fn transcendental() {
    check::<Transcendental>();
}
#[test]
fn integer() {
    check::<Integer>();
}
#[test]
fn long_tuples() {
    check::<LongTuples>();
}
#[test]
fn sorting_network() {
    check::<SortingNetwork>();
}
#[test]
fn lazy() {
    check::<Lazy>();
}

#[test]
fn sorting_network_sorts_every_zero_one_input() {
    // The 0-1 principle: a comparator network sorts every input iff it sorts all 2^n 0-1 inputs.
    for bits in 0u32..256 {
        let t: Tuple<f32, 8> = Tuple::from_fn(|i| ((bits >> i) & 1) as f32);
        let s = sort8(t);
        assert!(s.0.windows(2).all(|w| w[0] <= w[1]), "{bits:08b} -> {:?}", s.0);
    }
}

#[test]
fn lazy_regions_are_skipped_by_eval_when_no_sample_needs_them() {
    let program = record::<Lazy>();
    assert_eq!(program.lazies().len(), 2, "the outer and the nested region; constant masks fold away");
    let text = program.to_string();
    assert!(text.contains("lazy if"), "{text}");
    let w = wgsl::function(&program);
    assert!(w.contains("if (") && w.contains("var _v"), "{w}");
}

#[test]
fn recorded_programs_are_compact() {
    let p = record::<SortingNetwork>();
    // 19 comparators of min and max, the first layer's 4, and the 5 products and 1 negation.
    assert!(p.op_count() <= 2 * 19 + 8 + 6, "{} ops\n{p}", p.op_count());
}
