//! Recording: executor types whose operations append IR nodes, as Sh's types did.
//!
//! Inside [`Program::record`], [`RecF32`], [`RecU32`] and [`RecBool`] implement the numeric
//! traits by appending nodes to the program being recorded (kept in a thread-local stack), so
//! calling generic code with them records it. Rust control flow runs at record time: a `for`
//! loop unrolls, an `if` on a Rust value picks one branch. Data-dependent choices are written
//! with `select`, `min`, `max` or [`Real::lazy_select`].

use std::cell::RefCell;
use std::ops::{Add, BitAnd, BitOr, BitXor, Div, Mul, Neg, Not, RangeInclusive, Sub};

use crate::error::ShadeError;
use crate::ir::{Builder, Op, Program, ScalarType, Uniform, UniformKind, Value};
use crate::real::{Bundle, LeafZip, Mask, Real, Uint, leaf_bundles};
use crate::tuple::{Tuple, Vec3};

thread_local! {
    static ACTIVE: RefCell<Vec<Builder>> = const { RefCell::new(Vec::new()) };
}

/// Runs `f` on the builder of the innermost active recording.
///
/// # Panics
/// If no recording is active on this thread.
fn with<T>(f: impl FnOnce(&mut Builder) -> T) -> T {
    ACTIVE.with(|a| {
        let mut a = a.borrow_mut();
        let b = a.last_mut().expect("recording types are used only inside Program::record");
        f(b)
    })
}

/// A recorded float.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RecF32(pub Value);
/// A recorded wrapping `u32`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RecU32(pub Value);
/// A recorded boolean.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RecBool(pub Value);

macro_rules! rec_binop {
    ($ty:ident, $tr:ident, $f:ident, $op:expr) => {
        impl $tr for $ty {
            type Output = $ty;
            #[inline]
            fn $f(self, o: $ty) -> $ty {
                $ty(op2($op, self.0, o.0))
            }
        }
    };
}
rec_binop!(RecF32, Add, add, Op::Add);
rec_binop!(RecF32, Sub, sub, Op::Sub);
rec_binop!(RecF32, Mul, mul, Op::Mul);
rec_binop!(RecF32, Div, div, Op::Div);
rec_binop!(RecU32, Add, add, Op::IAdd);
rec_binop!(RecU32, Sub, sub, Op::ISub);
rec_binop!(RecU32, Mul, mul, Op::IMul);
rec_binop!(RecU32, BitXor, bitxor, Op::Xor);
rec_binop!(RecU32, BitAnd, bitand, Op::And);
rec_binop!(RecU32, BitOr, bitor, Op::Or);
rec_binop!(RecBool, BitAnd, bitand, Op::BAnd);
rec_binop!(RecBool, BitOr, bitor, Op::BOr);

macro_rules! rec_scalar_rhs {
    ($tr:ident, $f:ident) => {
        impl $tr<f32> for RecF32 {
            type Output = RecF32;
            #[inline]
            fn $f(self, o: f32) -> RecF32 {
                self.$f(RecF32::splat(o))
            }
        }
    };
}
rec_scalar_rhs!(Add, add);
rec_scalar_rhs!(Sub, sub);
rec_scalar_rhs!(Mul, mul);
rec_scalar_rhs!(Div, div);

macro_rules! rec_unop {
    ($ty:ident, $tr:ident, $f:ident, $op:expr) => {
        impl $tr for $ty {
            type Output = $ty;
            #[inline]
            fn $f(self) -> $ty {
                $ty(op1($op, self.0))
            }
        }
    };
}
rec_unop!(RecF32, Neg, neg, Op::Neg);
rec_unop!(RecU32, Not, not, Op::Not);
rec_unop!(RecBool, Not, not, Op::BNot);

// Every node is appended through one of these calls, never inlined. Generic code recorded with
// these types inlines everything else (its lane code asks for that), so a recording is one
// straight-line function per shape of the code; with the thread-local access and the borrow
// inlined into each node, the cellular crate's 16 recordings were half of its release
// machine code (4.9 of 9.2 MB; 0.65 MB now). Its build time hardly moved: that goes to the
// lane kernels.
#[inline(never)]
fn op1(op: Op, a: Value) -> Value {
    with(|b| b.op(op, &[a]))
}
#[inline(never)]
fn op2(op: Op, a: Value, c: Value) -> Value {
    with(|b| b.op(op, &[a, c]))
}
#[inline(never)]
fn op3(op: Op, a: Value, c: Value, d: Value) -> Value {
    with(|b| b.op(op, &[a, c, d]))
}
#[inline(never)]
fn constant(ty: ScalarType, bits: u32) -> Value {
    with(|b| b.constant(ty, bits))
}
#[inline(never)]
fn lazy_result(then: Value, otherwise: Value) -> Value {
    with(|b| b.lazy_result(then, otherwise))
}

impl Real for RecF32 {
    type U = RecU32;
    type M = RecBool;

    fn splat(c: f32) -> Self {
        RecF32(constant(ScalarType::F32, c.to_bits()))
    }
    fn lt(self, o: Self) -> RecBool {
        RecBool(op2(Op::Lt, self.0, o.0))
    }
    fn le(self, o: Self) -> RecBool {
        RecBool(op2(Op::Le, self.0, o.0))
    }
    fn gt(self, o: Self) -> RecBool {
        RecBool(op2(Op::Gt, self.0, o.0))
    }
    fn ge(self, o: Self) -> RecBool {
        RecBool(op2(Op::Ge, self.0, o.0))
    }
    fn eq(self, o: Self) -> RecBool {
        RecBool(op2(Op::Eq, self.0, o.0))
    }
    fn ne(self, o: Self) -> RecBool {
        RecBool(op2(Op::Ne, self.0, o.0))
    }
    fn select(m: RecBool, a: Self, b: Self) -> Self {
        RecF32(op3(Op::Select, m.0, a.0, b.0))
    }
    fn min(self, o: Self) -> Self {
        RecF32(op2(Op::Min, self.0, o.0))
    }
    fn max(self, o: Self) -> Self {
        RecF32(op2(Op::Max, self.0, o.0))
    }
    fn abs(self) -> Self {
        RecF32(op1(Op::Abs, self.0))
    }
    fn floor(self) -> Self {
        RecF32(op1(Op::Floor, self.0))
    }
    fn sqrt(self) -> Self {
        RecF32(op1(Op::Sqrt, self.0))
    }
    fn from_u32(u: RecU32) -> Self {
        RecF32(op1(Op::FromU32, u.0))
    }
    fn from_i32(u: RecU32) -> Self {
        RecF32(op1(Op::FromI32, u.0))
    }
    fn to_u32(self) -> RecU32 {
        RecU32(op1(Op::ToU32, self.0))
    }
    fn to_i32(self) -> RecU32 {
        RecU32(op1(Op::ToI32, self.0))
    }
    fn to_bits(self) -> RecU32 {
        RecU32(op1(Op::Bits, self.0))
    }
    fn from_bits(u: RecU32) -> Self {
        RecF32(op1(Op::FromBits, u.0))
    }
    fn lazy_select<B: Bundle<Self>>(m: RecBool, then: impl FnOnce() -> B, otherwise: B) -> B {
        with(|b| b.begin_lazy(m.0));
        let result = then().zip(otherwise, &mut PhiZip);
        with(|b| b.end_lazy());
        result
    }
}

/// Turns each pair of leaves into a result of the open lazy region.
struct PhiZip;

impl LeafZip<RecF32> for PhiZip {
    fn float(&mut self, a: RecF32, b: RecF32) -> RecF32 {
        RecF32(lazy_result(a.0, b.0))
    }
    fn uint(&mut self, a: RecU32, b: RecU32) -> RecU32 {
        RecU32(lazy_result(a.0, b.0))
    }
    fn mask(&mut self, a: RecBool, b: RecBool) -> RecBool {
        RecBool(lazy_result(a.0, b.0))
    }
}

impl Uint for RecU32 {
    type M = RecBool;
    fn splat(c: u32) -> Self {
        RecU32(constant(ScalarType::U32, c))
    }
    fn shl(self, n: u32) -> Self {
        self.shift(Op::Shl, n)
    }
    fn shr(self, n: u32) -> Self {
        self.shift(Op::Shr, n)
    }
    fn lt(self, o: Self) -> RecBool {
        RecBool(op2(Op::ILt, self.0, o.0))
    }
    fn eq(self, o: Self) -> RecBool {
        RecBool(op2(Op::IEq, self.0, o.0))
    }
    fn select(m: RecBool, a: Self, b: Self) -> Self {
        RecU32(op3(Op::ISelect, m.0, a.0, b.0))
    }
}

impl RecU32 {
    fn shift(self, op: Op, n: u32) -> Self {
        RecU32(op2(op, self.0, constant(ScalarType::U32, n & 31)))
    }
}

impl Mask for RecBool {
    fn splat(v: bool) -> Self {
        RecBool(constant(ScalarType::Bool, u32::from(v)))
    }
    fn select(m: Self, a: Self, b: Self) -> Self {
        RecBool(op3(Op::BSelect, m.0, a.0, b.0))
    }
}

leaf_bundles!(RecF32, RecU32, RecBool);

/// A recorded scalar type.
pub trait RecLeaf: Copy {
    /// Its IR type.
    const TYPE: ScalarType;
    /// The node it holds.
    fn value(self) -> Value;
    /// Wraps a node.
    fn from_value(v: Value) -> Self;
}
impl RecLeaf for RecF32 {
    const TYPE: ScalarType = ScalarType::F32;
    fn value(self) -> Value {
        self.0
    }
    fn from_value(v: Value) -> Self {
        RecF32(v)
    }
}
impl RecLeaf for RecU32 {
    const TYPE: ScalarType = ScalarType::U32;
    fn value(self) -> Value {
        self.0
    }
    fn from_value(v: Value) -> Self {
        RecU32(v)
    }
}
impl RecLeaf for RecBool {
    const TYPE: ScalarType = ScalarType::Bool;
    fn value(self) -> Value {
        self.0
    }
    fn from_value(v: Value) -> Self {
        RecBool(v)
    }
}

/// A recorded value that can be a program input or output: a scalar or a tuple of them.
pub trait PortValue: Sized {
    /// Component type.
    const TYPE: ScalarType;
    /// Number of components.
    const LEN: u32;
    /// Wraps components.
    fn from_values(v: &[Value]) -> Self;
    /// The components.
    fn values(&self) -> Vec<Value>;
}
impl<T: RecLeaf> PortValue for T {
    const TYPE: ScalarType = T::TYPE;
    const LEN: u32 = 1;
    fn from_values(v: &[Value]) -> Self {
        T::from_value(v[0])
    }
    fn values(&self) -> Vec<Value> {
        vec![self.value()]
    }
}
impl<T: RecLeaf, const N: usize> PortValue for Tuple<T, N> {
    const TYPE: ScalarType = T::TYPE;
    const LEN: u32 = N as u32;
    fn from_values(v: &[Value]) -> Self {
        Tuple::from_fn(|i| T::from_value(v[i]))
    }
    fn values(&self) -> Vec<Value> {
        self.0.iter().map(|t| t.value()).collect()
    }
}

/// Declares a recording's inputs, uniforms and outputs; handed to the closure of
/// [`Program::record`]. A declaration that fails (a bad or duplicate name) returns constants
/// so the recording can go on, and the error is returned by `record`.
#[derive(Debug, Default)]
pub struct Recorder {
    error: Option<ShadeError>,
}

impl Recorder {
    fn fail(&mut self, e: ShadeError) {
        self.error.get_or_insert(e);
    }

    fn zeros<T: PortValue>(n: u32) -> T {
        let v = with(|b| b.constant(T::TYPE, 0));
        T::from_values(&vec![v; n as usize])
    }

    /// Declares an input port of type `T` (for example `Vec2<RecF32>`).
    pub fn input<T: PortValue>(&mut self, name: &str) -> T {
        match with(|b| b.input(name, T::TYPE, T::LEN)) {
            Ok(v) => T::from_values(&v),
            Err(e) => {
                self.fail(e);
                Self::zeros(T::LEN)
            }
        }
    }

    /// Declares a uniform and returns its components.
    pub fn uniform<T: PortValue>(&mut self, uniform: Uniform) -> T {
        let (ty, len, name) = (uniform.ty(), uniform.components(), uniform.name.clone());
        if ty != T::TYPE || len != T::LEN {
            self.fail(ShadeError::WrongValue {
                name,
                expected: crate::ir::type_name(ty, len),
                given: crate::ir::type_name(T::TYPE, T::LEN),
            });
            return Self::zeros(T::LEN);
        }
        match with(|b| b.uniform(uniform)) {
            Ok(v) => T::from_values(&v),
            Err(e) => {
                self.fail(e);
                Self::zeros(T::LEN)
            }
        }
    }

    /// A float parameter with a default and a sensible range.
    pub fn float(&mut self, name: &str, default: f32, range: RangeInclusive<f32>, doc: &str) -> RecF32 {
        let kind = UniformKind::Float { default, min: *range.start(), max: *range.end() };
        self.uniform(Uniform { name: name.into(), doc: doc.into(), kind })
    }

    /// An integer parameter with a default and a sensible range.
    pub fn int(&mut self, name: &str, default: u32, range: RangeInclusive<u32>, doc: &str) -> RecU32 {
        let kind = UniformKind::Int { default, min: *range.start(), max: *range.end() };
        self.uniform(Uniform { name: name.into(), doc: doc.into(), kind })
    }

    /// An on/off parameter.
    pub fn toggle(&mut self, name: &str, default: bool, doc: &str) -> RecBool {
        self.uniform(Uniform { name: name.into(), doc: doc.into(), kind: UniformKind::Toggle { default } })
    }

    /// A colour parameter (linear RGB).
    pub fn color(&mut self, name: &str, default: [f32; 3], doc: &str) -> Vec3<RecF32> {
        self.uniform(Uniform { name: name.into(), doc: doc.into(), kind: UniformKind::Color { default } })
    }

    /// Declares an output port computed by `value`.
    pub fn output<T: PortValue>(&mut self, name: &str, value: T) {
        if let Err(e) = with(|b| b.output(name, &value.values())) {
            self.fail(e);
        }
    }
}

/// Pops the recording's builder even if the closure panics.
struct Active;
impl Drop for Active {
    fn drop(&mut self) {
        if std::thread::panicking() {
            ACTIVE.with(|a| a.borrow_mut().pop());
        }
    }
}

impl Program {
    /// Records a program by running `f` with the recording types.
    ///
    /// `f` declares inputs, uniforms and outputs through the [`Recorder`] and computes with
    /// [`RecF32`] and friends (usually by calling generic code). The result is optimised:
    /// common subexpressions shared, constants folded, dead nodes dropped.
    pub fn record(name: &str, f: impl FnOnce(&mut Recorder)) -> Result<Program, ShadeError> {
        let builder = Builder::new(name)?;
        ACTIVE.with(|a| a.borrow_mut().push(builder));
        let guard = Active;
        let mut recorder = Recorder::default();
        f(&mut recorder);
        std::mem::forget(guard);
        let builder = ACTIVE.with(|a| a.borrow_mut().pop()).expect("the recording's builder");
        match recorder.error {
            Some(e) => Err(e),
            None => Ok(builder.finish()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Vec2;

    #[test]
    fn loops_unroll_and_common_work_is_shared() {
        let p = Program::record("sum", |r| {
            let x: RecF32 = r.input("x");
            let mut acc = RecF32::zero();
            for _ in 0..4 {
                acc = acc + x * x; // x * x is recorded once
            }
            r.output("y", acc);
        })
        .unwrap();
        let muls = p
            .nodes()
            .iter()
            .filter(|(_, n)| matches!(n.kind, crate::ir::NodeKind::Op { op: Op::Mul, .. }))
            .count();
        assert_eq!(muls, 1);
        // 0 + t folds away only where exact: 0 + t is not t for t = -0, so it is kept.
        assert_eq!(p.op_count(), 5);
    }

    #[test]
    fn constants_fold_with_lane_semantics() {
        let p = Program::record("k", |r| {
            let _x: RecF32 = r.input("x");
            let c = RecF32::splat(2.0).sqrt() * 3.0;
            r.output("y", c);
        })
        .unwrap();
        assert_eq!(p.op_count(), 0);
        let v = p.outputs()[0].values[0];
        assert_eq!(p.nodes()[v].kind, crate::ir::NodeKind::Const((2.0f32.sqrt() * 3.0).to_bits()));
    }

    #[test]
    fn dead_nodes_are_dropped() {
        let p = Program::record("dead", |r| {
            let x: Vec2<RecF32> = r.input("p");
            let _unused = x.length().sin();
            r.output("y", x.x() + x.y());
        })
        .unwrap();
        assert_eq!(p.op_count(), 1);
    }

    #[test]
    fn declaration_errors_are_returned() {
        let e = Program::record("bad", |r| {
            let _a: RecF32 = r.input("p");
            let _b: RecF32 = r.input("p");
        })
        .unwrap_err();
        assert!(matches!(e, ShadeError::DuplicateName { .. }), "{e}");
        assert!(matches!(Program::record("fn", |_| {}), Err(ShadeError::InvalidName { .. })));
    }
}
