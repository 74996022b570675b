//! The operation table: every IR operation declared once.
//!
//! Each line of [`op_table!`] gives an operation's signature, its name in the IR text, its WGSL
//! spelling and its meaning on one lane (the same [`crate::sem`] functions the native
//! executors call). The enum, the type checker, the printer, the WGSL emitter, constant
//! folding and the `eval` interpreter's kernels all follow from that one line, so they cannot
//! drift apart, and every `match` over operations is generated and exhaustive.

use crate::sem;

/// The type of one scalar value in the IR.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ScalarType {
    /// 32-bit IEEE float.
    F32,
    /// 32-bit unsigned integer with wrapping arithmetic.
    U32,
    /// Boolean (a mask lane).
    Bool,
}

impl ScalarType {
    /// The WGSL (and IR text) name.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            ScalarType::F32 => "f32",
            ScalarType::U32 => "u32",
            ScalarType::Bool => "bool",
        }
    }
}

/// How a lane value is held in a 32-bit word by folding and `eval`: floats by their bits,
/// booleans as all ones or zero.
pub(crate) trait Word: Copy {
    fn from_word(w: u32) -> Self;
    fn to_word(self) -> u32;
}
impl Word for f32 {
    #[inline(always)]
    fn from_word(w: u32) -> Self {
        f32::from_bits(w)
    }
    #[inline(always)]
    fn to_word(self) -> u32 {
        self.to_bits()
    }
}
impl Word for u32 {
    #[inline(always)]
    fn from_word(w: u32) -> Self {
        w
    }
    #[inline(always)]
    fn to_word(self) -> u32 {
        self
    }
}
impl Word for bool {
    #[inline(always)]
    fn from_word(w: u32) -> Self {
        w != 0
    }
    #[inline(always)]
    fn to_word(self) -> u32 {
        sem::mask(self)
    }
}

/// One word standing for every lane: an immediate operand of the `eval` interpreter.
pub(crate) struct Splat(pub u32);

impl std::ops::Index<usize> for Splat {
    type Output = u32;
    #[inline(always)]
    fn index(&self, _: usize) -> &u32 {
        &self.0
    }
}

macro_rules! lane_ty {
    (F) => {
        f32
    };
    (U) => {
        u32
    };
    (B) => {
        bool
    };
}
macro_rules! scalar_ty {
    (F) => {
        ScalarType::F32
    };
    (U) => {
        ScalarType::U32
    };
    (B) => {
        ScalarType::Bool
    };
}

macro_rules! op_table {
    (lanes($pa:ident, $pb:ident, $pc:ident);
     $( $(#[doc = $doc:literal])* $name:ident ( $($a:ident : $at:ident),+ ) -> $rt:ident,
        $text:literal, $wgsl:literal, $body:expr; )+) => {
        /// An IR operation on scalars; see the table in this module's source.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum Op {
            $( $(#[doc = $doc])* $name, )+
        }

        impl Op {
            /// Every operation, in table order.
            pub const ALL: &'static [Op] = &[$(Op::$name),+];

            /// The argument types.
            #[must_use]
            pub fn args(self) -> &'static [ScalarType] {
                match self { $( Op::$name => &[$(scalar_ty!($at)),+], )+ }
            }
            /// The result type.
            #[must_use]
            pub fn result(self) -> ScalarType {
                match self { $( Op::$name => scalar_ty!($rt), )+ }
            }
            /// The name in the IR text.
            #[must_use]
            pub fn name(self) -> &'static str {
                match self { $( Op::$name => $text, )+ }
            }
            /// The WGSL template: `{a}`, `{b}`, `{c}` stand for the arguments.
            #[must_use]
            pub fn wgsl(self) -> &'static str {
                match self { $( Op::$name => $wgsl, )+ }
            }
            /// Evaluates on constant words (arguments and result as [`Word`]s).
            pub(crate) fn fold(self, args: &[u32]) -> u32 {
                match self {
                    $( Op::$name => {
                        let mut it = args.iter().copied();
                        $( let $a: lane_ty!($at) = Word::from_word(it.next().expect("arity checked")); )+
                        let r: lane_ty!($rt) = $body;
                        r.to_word()
                    } )+
                }
            }
        }

        /// Runs `op` over `B` lanes of words: `dst[i] = op(a[i], b[i], c[i])`; `b` is a lane
        /// array or a [`Splat`] constant.
        #[inline(always)]
        #[allow(unused_variables)]
        pub(crate) fn run_lanes<const B: usize, S: std::ops::Index<usize, Output = u32>>(
            op: Op, dst: &mut [u32; B], $pa: &[u32; B], $pb: &S, $pc: &[u32; B],
        ) {
            match op {
                $( Op::$name => {
                    for i in 0..B {
                        $( let $a: lane_ty!($at) = Word::from_word($a[i]); )+
                        let r: lane_ty!($rt) = $body;
                        dst[i] = r.to_word();
                    }
                } )+
            }
        }
    };
}

op_table! {
    lanes(a, b, c);
    /// Float addition.
    Add(a: F, b: F) -> F, "add", "({a} + {b})", a + b;
    /// Float subtraction.
    Sub(a: F, b: F) -> F, "sub", "({a} - {b})", a - b;
    /// Float multiplication.
    Mul(a: F, b: F) -> F, "mul", "({a} * {b})", a * b;
    /// Float division.
    Div(a: F, b: F) -> F, "div", "({a} / {b})", a / b;
    /// Float negation.
    Neg(a: F) -> F, "neg", "(-{a})", -a;
    /// Absolute value.
    Abs(a: F) -> F, "abs", "abs({a})", sem::abs(a);
    /// Floor.
    Floor(a: F) -> F, "floor", "floor({a})", a.floor();
    /// Square root.
    Sqrt(a: F) -> F, "sqrt", "sqrt({a})", a.sqrt();
    /// `a < b ? a : b`.
    Min(a: F, b: F) -> F, "min", "min({a}, {b})", sem::min(a, b);
    /// `a > b ? a : b`.
    Max(a: F, b: F) -> F, "max", "max({a}, {b})", sem::max(a, b);
    /// Float `<`.
    Lt(a: F, b: F) -> B, "lt", "({a} < {b})", a < b;
    /// Float `<=`.
    Le(a: F, b: F) -> B, "le", "({a} <= {b})", a <= b;
    /// Float `>`.
    Gt(a: F, b: F) -> B, "gt", "({a} > {b})", a > b;
    /// Float `>=`.
    Ge(a: F, b: F) -> B, "ge", "({a} >= {b})", a >= b;
    /// Float `==`.
    Eq(a: F, b: F) -> B, "eq", "({a} == {b})", a == b;
    /// Float `!=`.
    Ne(a: F, b: F) -> B, "ne", "({a} != {b})", a != b;
    /// `a ? b : c` on floats.
    Select(a: B, b: F, c: F) -> F, "select", "select({c}, {b}, {a})", if a { b } else { c };
    /// Wrapping integer addition.
    IAdd(a: U, b: U) -> U, "iadd", "({a} + {b})", a.wrapping_add(b);
    /// Wrapping integer subtraction.
    ISub(a: U, b: U) -> U, "isub", "({a} - {b})", a.wrapping_sub(b);
    /// Wrapping integer multiplication.
    IMul(a: U, b: U) -> U, "imul", "({a} * {b})", a.wrapping_mul(b);
    /// Bitwise exclusive or.
    Xor(a: U, b: U) -> U, "xor", "({a} ^ {b})", a ^ b;
    /// Bitwise and.
    And(a: U, b: U) -> U, "and", "({a} & {b})", a & b;
    /// Bitwise or.
    Or(a: U, b: U) -> U, "or", "({a} | {b})", a | b;
    /// Bitwise not.
    Not(a: U) -> U, "not", "(~{a})", !a;
    /// Shift left by `b mod 32`.
    Shl(a: U, b: U) -> U, "shl", "({a} << {b})", a.wrapping_shl(b);
    /// Logical shift right by `b mod 32`.
    Shr(a: U, b: U) -> U, "shr", "({a} >> {b})", a.wrapping_shr(b);
    /// Integer `<`.
    ILt(a: U, b: U) -> B, "ilt", "({a} < {b})", a < b;
    /// Integer `==`.
    IEq(a: U, b: U) -> B, "ieq", "({a} == {b})", a == b;
    /// `a ? b : c` on integers.
    ISelect(a: B, b: U, c: U) -> U, "iselect", "select({c}, {b}, {a})", if a { b } else { c };
    /// Boolean and.
    BAnd(a: B, b: B) -> B, "band", "({a} & {b})", a & b;
    /// Boolean or.
    BOr(a: B, b: B) -> B, "bor", "({a} | {b})", a | b;
    /// Boolean not.
    BNot(a: B) -> B, "bnot", "(!{a})", !a;
    /// `a ? b : c` on booleans.
    BSelect(a: B, b: B, c: B) -> B, "bselect", "select({c}, {b}, {a})", if a { b } else { c };
    /// Unsigned integer to nearest float.
    FromU32(a: U) -> F, "f32_from_u32", "f32({a})", sem::f32_from_u32(a);
    /// Signed (two's-complement) integer to nearest float.
    FromI32(a: U) -> F, "f32_from_i32", "f32(bitcast<i32>({a}))", sem::f32_from_i32(a);
    /// Float to unsigned integer, truncating and saturating.
    ToU32(a: F) -> U, "u32_from_f32", "u32({a})", sem::u32_from_f32(a);
    /// Float to signed integer bits, truncating and saturating.
    ToI32(a: F) -> U, "i32_from_f32", "bitcast<u32>(i32({a}))", sem::i32_from_f32(a);
    /// The bits of a float.
    Bits(a: F) -> U, "bits", "bitcast<u32>({a})", a.to_bits();
    /// The float with the given bits.
    FromBits(a: U) -> F, "from_bits", "bitcast<f32>({a})", f32::from_bits(a);
}

impl Op {
    /// Whether `op(a, b) == op(b, a)` bit for bit, so CSE may order the arguments.
    #[must_use]
    pub fn commutes(self) -> bool {
        matches!(
            self,
            Op::Add
                | Op::Mul
                | Op::Eq
                | Op::Ne
                | Op::IAdd
                | Op::IMul
                | Op::Xor
                | Op::And
                | Op::Or
                | Op::IEq
                | Op::BAnd
                | Op::BOr
        )
    }
    /// The number of arguments.
    #[must_use]
    pub fn arity(self) -> usize {
        self.args().len()
    }
    /// The select of the given type.
    #[must_use]
    pub fn select_for(ty: ScalarType) -> Op {
        match ty {
            ScalarType::F32 => Op::Select,
            ScalarType::U32 => Op::ISelect,
            ScalarType::Bool => Op::BSelect,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folding_and_lanes_agree_for_every_op() {
        let words = [0u32, 1, 7, 0x3f80_0000, 0xbf00_0000, 0x7fc0_0000, 0xffff_ffff, 0x4120_0000, 40];
        for &op in Op::ALL {
            for &a in &words {
                for &b in &words {
                    let c = words[(a as usize ^ b as usize) % words.len()];
                    let norm =
                        |w: u32, t: ScalarType| if t == ScalarType::Bool { sem::mask(w != 0) } else { w };
                    let ts = op.args();
                    let args = [a, b, c].iter().zip(ts).map(|(&w, &t)| norm(w, t)).collect::<Vec<_>>();
                    let folded = op.fold(&args);
                    let pad = |i: usize| [*args.get(i).unwrap_or(&0); 4];
                    let mut dst = [0u32; 4];
                    run_lanes(op, &mut dst, &pad(0), &pad(1), &pad(2));
                    // NaN payloads are left open by IEEE 754 and by Rust: any NaN matches any.
                    let nan = |w: u32| op.result() == ScalarType::F32 && f32::from_bits(w).is_nan();
                    for d in dst {
                        assert!(
                            d == folded || nan(d) && nan(folded),
                            "{op:?}({args:x?}): {d:#x} vs {folded:#x}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn table_spells_every_argument_in_wgsl() {
        for &op in Op::ALL {
            for (i, name) in ["{a}", "{b}", "{c}"].iter().enumerate() {
                assert_eq!(op.wgsl().contains(name), i < op.arity(), "{op:?}");
            }
        }
    }
}
