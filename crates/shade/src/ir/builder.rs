//! [`Builder`]: appends nodes to a program, hash-consing and folding as it goes.

use std::collections::HashMap;

use super::{
    Arena, Handle, Lazy, LazyResult, Node, NodeKind, Op, Output, Port, Program, ScalarType, Stmt, Uniform,
    Value, Word,
};
use crate::error::{NameKind, ShadeError};

/// Checks that `name` is an identifier usable in WGSL and in our generated code.
pub(crate) fn check_name(kind: NameKind, name: &str) -> Result<(), ShadeError> {
    let mut chars = name.chars();
    let ok = chars.next().is_some_and(|c| c.is_ascii_alphabetic())
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
        && !naga::keywords::wgsl::RESERVED.contains(&name)
        && !matches!(name, "params" | "out_data" | "gid" | "main");
    if ok { Ok(()) } else { Err(ShadeError::InvalidName { kind, name: name.to_string() }) }
}

/// What an open scope is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum ScopeMode {
    /// The top level, or a lazy region's body.
    Normal,
    /// The body of a lazy region whose mask is constant false: recorded, then discarded.
    Discard,
}

#[derive(Debug)]
struct Scope {
    id: u32,
    mode: ScopeMode,
    stmts: Vec<Stmt>,
    /// CSE keys added in this scope, forgotten when it closes.
    keys: Vec<Node>,
    /// For a lazy body: the mask and the results so far.
    lazy: Option<(Value, Vec<LazyResult>)>,
}

/// A lazy region being recorded: either a real region, or one resolved by a constant mask.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Pending {
    Region,
    /// Mask constant true: the body was recorded inline, results are the `then` values.
    Inline,
    /// Mask constant false: the body is discarded, results are the `otherwise` values.
    Discarded,
}

/// Appends nodes to a program under construction.
///
/// Every node is hash-consed (an equal node already visible is returned instead), ops with
/// constant arguments are folded with the same lane semantics every executor uses, and
/// [`Builder::finish`] drops what no output needs. The recording types
/// ([`RecF32`](crate::RecF32), ...) drive a builder through [`Program::record`]; a builder can
/// also be used directly to make programs at run time.
#[derive(Debug)]
pub struct Builder {
    name: String,
    inputs: Vec<Port>,
    uniforms: Vec<Uniform>,
    outputs: Vec<Output>,
    nodes: Arena<Node>,
    /// The scope id each node was made in.
    node_scope: Vec<u32>,
    lazies: Arena<Lazy>,
    scopes: Vec<Scope>,
    pending: Vec<Pending>,
    next_scope: u32,
    cse: HashMap<Node, Value>,
}

impl Builder {
    /// A builder for an empty program called `name`.
    pub fn new(name: &str) -> Result<Self, ShadeError> {
        check_name(NameKind::Program, name)?;
        Ok(Builder {
            name: name.to_string(),
            inputs: Vec::new(),
            uniforms: Vec::new(),
            outputs: Vec::new(),
            nodes: Arena::default(),
            node_scope: Vec::new(),
            lazies: Arena::default(),
            scopes: vec![Scope {
                id: 0,
                mode: ScopeMode::Normal,
                stmts: Vec::new(),
                keys: Vec::new(),
                lazy: None,
            }],
            pending: Vec::new(),
            next_scope: 1,
            cse: HashMap::new(),
        })
    }

    /// The program's name.
    #[must_use]
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The type of `v`.
    #[must_use]
    pub fn ty(&self, v: Value) -> ScalarType {
        self.nodes[v].ty
    }

    /// The constant word of `v`, if it is a constant.
    #[must_use]
    pub fn const_word(&self, v: Value) -> Option<u32> {
        match self.nodes[v].kind {
            NodeKind::Const(w) => Some(w),
            _ => None,
        }
    }

    /// Appends (or finds) a node. Constants, inputs and uniforms go to the top level.
    fn intern(&mut self, node: Node) -> Value {
        if let Some(&v) = self.cse.get(&node) {
            return v;
        }
        let top = !matches!(node.kind, NodeKind::Op { .. });
        let scope = if top { 0 } else { self.scopes.len() - 1 };
        let v = self.nodes.push(node);
        self.node_scope.push(self.scopes[scope].id);
        self.scopes[scope].stmts.push(Stmt::Node(v));
        self.scopes[scope].keys.push(node);
        self.cse.insert(node, v);
        v
    }

    /// A constant of type `ty` with word `word` (float bits; booleans all ones or zero).
    pub fn constant(&mut self, ty: ScalarType, word: u32) -> Value {
        let word = if ty == ScalarType::Bool { (word != 0).to_word() } else { word };
        self.intern(Node { kind: NodeKind::Const(word), ty })
    }
    /// A float constant.
    pub fn f32(&mut self, v: f32) -> Value {
        self.constant(ScalarType::F32, v.to_bits())
    }
    /// An integer constant.
    pub fn u32(&mut self, v: u32) -> Value {
        self.constant(ScalarType::U32, v)
    }
    /// A boolean constant.
    pub fn bool(&mut self, v: bool) -> Value {
        self.constant(ScalarType::Bool, v.to_word())
    }

    /// `op(args)`, folded and simplified where the result is exactly known.
    ///
    /// # Panics
    /// If the arguments do not match the op's signature, or an argument was made inside a lazy
    /// region that is no longer open (a value escaped its region): both are bugs in the calling
    /// code, not bad input.
    pub fn op(&mut self, op: Op, args: &[Value]) -> Value {
        let sig = op.args();
        assert_eq!(args.len(), sig.len(), "{} takes {} arguments", op.name(), sig.len());
        for (i, (&a, &t)) in args.iter().zip(sig).enumerate() {
            assert_eq!(self.nodes[a].ty, t, "argument {i} of {} must be {}", op.name(), t.name());
            let scope = self.node_scope[a.index()];
            assert!(
                self.scopes.iter().any(|s| s.id == scope),
                "a value made inside a lazy region was used outside it"
            );
        }
        let words: Vec<Option<u32>> = args.iter().map(|&a| self.const_word(a)).collect();
        if words.iter().all(Option::is_some) {
            let ws: Vec<u32> = words.iter().map(|w| w.expect("all constant")).collect();
            return self.constant(op.result(), op.fold(&ws));
        }
        if let Some(v) = self.simplify(op, args, &words) {
            return v;
        }
        let mut a = [args[0]; 3];
        a[..args.len()].copy_from_slice(args);
        if op.commutes() && a[1] < a[0] {
            a.swap(0, 1);
        }
        if matches!(op, Op::Shl | Op::Shr) {
            if let Some(n) = words[1] {
                a[1] = self.u32(n & 31);
            }
        }
        self.intern(Node { kind: NodeKind::Op { op, args: a }, ty: op.result() })
    }

    /// Identities that hold bit for bit for every input (so no `x + 0 -> x`: `-0 + 0` is `+0`).
    fn simplify(&mut self, op: Op, args: &[Value], words: &[Option<u32>]) -> Option<Value> {
        let is = |i: usize, w: u32| words[i] == Some(w);
        let one = 1.0f32.to_bits();
        let neg_zero = (-0.0f32).to_bits();
        match op {
            Op::Select | Op::ISelect | Op::BSelect => {
                if args[1] == args[2] {
                    return Some(args[1]);
                }
                words[0].map(|w| if w != 0 { args[1] } else { args[2] })
            }
            Op::Mul if is(1, one) => Some(args[0]),
            Op::Mul if is(0, one) => Some(args[1]),
            Op::Div if is(1, one) => Some(args[0]),
            Op::Add if is(1, neg_zero) => Some(args[0]),
            Op::Add if is(0, neg_zero) => Some(args[1]),
            Op::Sub if is(1, 0) => Some(args[0]),
            Op::IAdd | Op::Xor | Op::Or if is(1, 0) => Some(args[0]),
            Op::IAdd | Op::Xor | Op::Or if is(0, 0) => Some(args[1]),
            Op::ISub if is(1, 0) => Some(args[0]),
            Op::Shl | Op::Shr if words[1].is_some_and(|w| w & 31 == 0) => Some(args[0]),
            Op::IMul if is(1, 1) => Some(args[0]),
            Op::IMul if is(0, 1) => Some(args[1]),
            Op::IMul | Op::And if is(0, 0) || is(1, 0) => Some(self.u32(0)),
            Op::And if is(1, u32::MAX) => Some(args[0]),
            Op::And if is(0, u32::MAX) => Some(args[1]),
            Op::BAnd if is(0, 0) || is(1, 0) => Some(self.bool(false)),
            Op::BAnd if is(0, u32::MAX) => Some(args[1]),
            Op::BAnd if is(1, u32::MAX) => Some(args[0]),
            Op::BOr if is(0, u32::MAX) || is(1, u32::MAX) => Some(self.bool(true)),
            Op::BOr if is(0, 0) => Some(args[1]),
            Op::BOr if is(1, 0) => Some(args[0]),
            Op::BNot | Op::Not | Op::Neg => match self.nodes[args[0]].kind {
                NodeKind::Op { op: inner, args: a } if inner == op => Some(a[0]),
                _ => None,
            },
            _ => None,
        }
    }

    /// Declares an input port and returns its components.
    pub fn input(&mut self, name: &str, ty: ScalarType, len: u32) -> Result<Vec<Value>, ShadeError> {
        check_name(NameKind::Input, name)?;
        if self.inputs.iter().any(|p| p.name == name) {
            return Err(self.duplicate(NameKind::Input, name));
        }
        let port = self.inputs.len() as u32;
        self.inputs.push(Port { name: name.to_string(), ty, len });
        Ok((0..len)
            .map(|component| self.intern(Node { kind: NodeKind::Input { port, component }, ty }))
            .collect())
    }

    /// Declares a uniform and returns its components.
    pub fn uniform(&mut self, uniform: Uniform) -> Result<Vec<Value>, ShadeError> {
        check_name(NameKind::Uniform, &uniform.name)?;
        if let Some(i) = self.uniforms.iter().position(|u| u.name == uniform.name) {
            // The same name and type: one shared parameter (the first declaration's default and
            // range stand).
            if (self.uniforms[i].ty(), self.uniforms[i].components()) != (uniform.ty(), uniform.components())
            {
                return Err(self.duplicate(NameKind::Uniform, &uniform.name));
            }
            return Ok(self.uniform_values(i));
        }
        self.uniforms.push(uniform);
        Ok(self.uniform_values(self.uniforms.len() - 1))
    }

    fn uniform_values(&mut self, index: usize) -> Vec<Value> {
        let (ty, len) = (self.uniforms[index].ty(), self.uniforms[index].components());
        (0..len)
            .map(|component| {
                self.intern(Node { kind: NodeKind::Uniform { index: index as u32, component }, ty })
            })
            .collect()
    }

    /// Declares an output port computed by `values`.
    pub fn output(&mut self, name: &str, values: &[Value]) -> Result<(), ShadeError> {
        check_name(NameKind::Output, name)?;
        if self.outputs.iter().any(|o| o.port.name == name) {
            return Err(self.duplicate(NameKind::Output, name));
        }
        let ty = values.first().map_or(ScalarType::F32, |&v| self.nodes[v].ty);
        if values.is_empty() || values.iter().any(|&v| self.nodes[v].ty != ty) {
            return Err(ShadeError::WrongValue {
                name: name.to_string(),
                expected: "one or more components of one type".into(),
                given: format!("{} values of mixed types", values.len()),
            });
        }
        if self.scopes.len() != 1 {
            panic!("outputs are declared at the top level, not inside a lazy region");
        }
        let port = Port { name: name.to_string(), ty, len: values.len() as u32 };
        self.outputs.push(Output { port, values: values.to_vec() });
        Ok(())
    }

    fn duplicate(&self, kind: NameKind, name: &str) -> ShadeError {
        ShadeError::DuplicateName { kind, name: name.to_string(), program: self.name.clone() }
    }

    /// Opens a lazy region needed where `mask` is set; record its body, then call
    /// [`Builder::lazy_result`] for each result and [`Builder::end_lazy`].
    pub fn begin_lazy(&mut self, mask: Value) {
        assert_eq!(self.nodes[mask].ty, ScalarType::Bool, "a lazy region's mask is a bool");
        let pending = match self.const_word(mask) {
            Some(0) => Pending::Discarded,
            Some(_) => Pending::Inline,
            None => Pending::Region,
        };
        self.pending.push(pending);
        if pending != Pending::Inline {
            let id = self.next_scope;
            self.next_scope += 1;
            let mode = if pending == Pending::Discarded { ScopeMode::Discard } else { ScopeMode::Normal };
            self.scopes.push(Scope {
                id,
                mode,
                stmts: Vec::new(),
                keys: Vec::new(),
                lazy: Some((mask, Vec::new())),
            });
        }
    }

    /// Adds a result `mask ? then : otherwise` to the open lazy region and returns it.
    pub fn lazy_result(&mut self, then: Value, otherwise: Value) -> Value {
        let pending = *self.pending.last().expect("lazy_result outside a lazy region");
        assert_eq!(self.nodes[then].ty, self.nodes[otherwise].ty, "a lazy result's two values share a type");
        match pending {
            Pending::Inline => return then,
            Pending::Discarded => return otherwise,
            Pending::Region => {}
        }
        if then == otherwise {
            return otherwise;
        }
        let lazy = Handle::new(self.lazies.len());
        let scope = self.scopes.last_mut().expect("open region");
        let results = &mut scope.lazy.as_mut().expect("lazy scope").1;
        let index = results.len() as u32;
        let phi = self.nodes.push(Node { kind: NodeKind::Phi { lazy, index }, ty: self.nodes[then].ty });
        // The phi belongs to the enclosing scope: it is defined when the region ends.
        let parent = self.scopes[self.scopes.len() - 2].id;
        self.node_scope.push(parent);
        let scope = self.scopes.last_mut().expect("open region");
        scope.lazy.as_mut().expect("lazy scope").1.push(LazyResult { phi, then, otherwise });
        phi
    }

    /// Closes the innermost lazy region.
    pub fn end_lazy(&mut self) {
        let pending = self.pending.pop().expect("end_lazy without begin_lazy");
        if pending == Pending::Inline {
            return;
        }
        let scope = self.scopes.pop().expect("open region");
        for key in &scope.keys {
            if !matches!(key.kind, NodeKind::Const(_) | NodeKind::Input { .. } | NodeKind::Uniform { .. }) {
                self.cse.remove(key);
            }
        }
        let (mask, results) = scope.lazy.expect("lazy scope");
        if scope.mode == ScopeMode::Discard || results.is_empty() {
            return;
        }
        let handle = self.lazies.push(Lazy { mask, body: scope.stmts, results });
        self.scopes.last_mut().expect("parent scope").stmts.push(Stmt::Lazy(handle));
    }

    /// The program, with every node no output needs dropped and the rest renumbered.
    pub fn finish(self) -> Program {
        assert!(self.pending.is_empty(), "finish with a lazy region still open");
        let raw = self.into_raw();
        raw.compacted()
    }

    fn into_raw(mut self) -> Program {
        let body = std::mem::take(&mut self.scopes[0].stmts);
        Program {
            name: self.name,
            inputs: self.inputs,
            uniforms: self.uniforms,
            outputs: self.outputs,
            nodes: self.nodes,
            lazies: self.lazies,
            body,
        }
    }

    /// Copies the nodes of `src` that `live` marks, with its inputs and uniforms replaced by
    /// `inputs[port][component]` and `uniforms[index][component]`. Returns the new value of
    /// every copied node.
    pub(crate) fn import(
        &mut self,
        src: &Program,
        inputs: &[Vec<Value>],
        uniforms: &[Vec<Value>],
        live: &[bool],
    ) -> Vec<Option<Value>> {
        let mut map = vec![None; src.nodes.len()];
        self.import_stmts(src, &src.body, inputs, uniforms, live, &mut map);
        map
    }

    fn import_stmts(
        &mut self,
        src: &Program,
        stmts: &[Stmt],
        inputs: &[Vec<Value>],
        uniforms: &[Vec<Value>],
        live: &[bool],
        map: &mut [Option<Value>],
    ) {
        let get = |map: &[Option<Value>], v: Value| map[v.index()].expect("arguments precede their uses");
        for stmt in stmts {
            match *stmt {
                Stmt::Node(v) if live[v.index()] => {
                    let node = src.nodes[v];
                    let new = match node.kind {
                        NodeKind::Const(w) => self.constant(node.ty, w),
                        NodeKind::Input { port, component } => inputs[port as usize][component as usize],
                        NodeKind::Uniform { index, component } => {
                            uniforms[index as usize][component as usize]
                        }
                        NodeKind::Op { op, args } => {
                            let args: Vec<Value> = args[..op.arity()].iter().map(|&a| get(map, a)).collect();
                            self.op(op, &args)
                        }
                        NodeKind::Phi { .. } => unreachable!("phis are defined by their region"),
                    };
                    map[v.index()] = Some(new);
                }
                Stmt::Node(_) => {}
                Stmt::Lazy(l) => {
                    let lazy = &src.lazies[l];
                    if !lazy.results.iter().any(|r| live[r.phi.index()]) {
                        continue;
                    }
                    self.begin_lazy(get(map, lazy.mask));
                    self.import_stmts(src, &lazy.body, inputs, uniforms, live, map);
                    for r in lazy.results.iter().filter(|r| live[r.phi.index()]) {
                        let phi = self.lazy_result(get(map, r.then), get(map, r.otherwise));
                        map[r.phi.index()] = Some(phi);
                    }
                    self.end_lazy();
                }
            }
        }
    }
}

impl Program {
    /// Which nodes the outputs need (a phi needs its region's mask and its own two values).
    pub(crate) fn liveness(&self) -> Vec<bool> {
        let mut live = vec![false; self.nodes.len()];
        for o in &self.outputs {
            for v in &o.values {
                live[v.index()] = true;
            }
        }
        for (v, node) in self.nodes.iter().collect::<Vec<_>>().into_iter().rev() {
            if !live[v.index()] {
                continue;
            }
            match node.kind {
                NodeKind::Op { .. } => {
                    for a in node.args() {
                        live[a.index()] = true;
                    }
                }
                NodeKind::Phi { lazy, index } => {
                    let l = &self.lazies[lazy];
                    let r = l.results[index as usize];
                    live[l.mask.index()] = true;
                    live[r.then.index()] = true;
                    live[r.otherwise.index()] = true;
                }
                _ => {}
            }
        }
        live
    }

    /// Rebuilds the program with only what its outputs need, renumbered in evaluation order.
    pub(crate) fn compacted(&self) -> Program {
        let live = self.liveness();
        self.rebuilt(&live)
    }

    /// Copies the live part of `self` into a fresh builder with the same inputs and uniforms,
    /// then carries the outputs over.
    fn rebuilt(&self, live: &[bool]) -> Program {
        let mut b = Builder::new(&self.name).expect("valid name");
        let inputs: Vec<Vec<Value>> =
            self.inputs.iter().map(|i| b.input(&i.name, i.ty, i.len).expect("valid port")).collect();
        let uniforms: Vec<Vec<Value>> =
            self.uniforms.iter().map(|u| b.uniform(u.clone()).expect("valid uniform")).collect();
        let map = b.import(self, &inputs, &uniforms, live);
        for o in &self.outputs {
            let values: Vec<Value> = o.values.iter().map(|v| map[v.index()].expect("live")).collect();
            b.output(&o.port.name, &values).expect("valid output");
        }
        b.into_raw().dropping_unused()
    }

    /// Drops nodes left unused by folding during a rebuild (one more pass, no imports).
    fn dropping_unused(self) -> Program {
        let live = self.liveness();
        if live.iter().all(|&l| l) || !self.has_dead_ops(&live) {
            return self;
        }
        self.rebuilt(&live)
    }

    fn has_dead_ops(&self, live: &[bool]) -> bool {
        self.nodes.iter().any(|(v, n)| {
            !live[v.index()] && !matches!(n.kind, NodeKind::Input { .. } | NodeKind::Uniform { .. })
        })
    }
}
