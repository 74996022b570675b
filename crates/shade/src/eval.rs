//! `eval`: a CPU interpreter for recorded programs, in SIMD lanes, on all cores.
//!
//! For programs composed at run time (by the shader algebra, from a viewer) there is no
//! generic Rust function to call; [`Evaluator`] runs the IR instead. It compiles the program
//! once into a flat list of instructions over numbered slots (a slot is reused once its value
//! is dead, so the working set stays in L1), then runs the list over batches of [`BATCH`]
//! samples: each instruction is one loop over the batch, compiled for the widest instruction
//! set the CPU has (see [`crate::lanes::dispatch`]). Lazy regions are skipped for a batch when
//! no sample in it needs them. Batches are spread over cores with rayon.
//!
//! Every instruction runs the operation table's lane function, the same code constant folding
//! and the native executors use, so the results agree bit for bit with the generic code
//! instantiated for `f32`.

use rayon::prelude::*;

use crate::error::ShadeError;
use crate::ir::{NodeKind, Op, Program, ScalarType, Splat, Stmt, Value, run_lanes};
use crate::lanes::{LaneKernel, dispatch};
use crate::values::{Column, Grid, UniformValues};

/// Samples per batch: each instruction loops over this many lanes.
pub const BATCH: usize = 256;
/// Batches per parallel task.
const BATCHES_PER_TASK: usize = 8;

type Slot = u32;

#[derive(Clone, Debug)]
enum Instr {
    Op {
        op: Op,
        dst: Slot,
        args: [Slot; 3],
    },
    /// An op whose second argument is the constant `k` (read as an immediate, not a slot).
    OpK {
        op: Op,
        dst: Slot,
        a: Slot,
        k: u32,
        c: Slot,
    },
    Load {
        dst: Slot,
        column: u32,
    },
    /// Skip to instruction `end` when no lane of `mask` is set.
    LazyBegin {
        mask: Slot,
        end: u32,
    },
    /// `dst = mask ? then : otherwise` for each result.
    LazyEnd {
        mask: Slot,
        results: Vec<(Slot, Slot, Slot)>,
    },
}

/// A program compiled for the interpreter; see the module docs.
#[derive(Clone, Debug)]
pub struct Evaluator {
    program: Program,
    instrs: Vec<Instr>,
    slots: usize,
    /// Slots that hold a constant word for the whole run.
    constants: Vec<(Slot, u32)>,
    /// Slots that hold uniform word `index`.
    uniforms: Vec<(Slot, usize)>,
    /// Slot of each output component, in order.
    outputs: Vec<Slot>,
    /// Type of each input column (input components in port order).
    input_types: Vec<ScalarType>,
    output_types: Vec<ScalarType>,
}

/// For an op with a constant operand that can be the second: the op's other arguments (first
/// and third) and the constant's word. Commutative ops put a constant first argument second.
fn immediate(p: &Program, v: Value) -> Option<(Value, u32, Value)> {
    let node = p.nodes()[v];
    let NodeKind::Op { op, args } = node.kind else { return None };
    if op.arity() < 2 {
        return None;
    }
    let word = |x: Value| match p.nodes()[x].kind {
        NodeKind::Const(w) => Some(w),
        _ => None,
    };
    let c = if op.arity() == 3 { args[2] } else { args[0] };
    if let Some(k) = word(args[1]) {
        return Some((args[0], k, c));
    }
    if op.commutes() { word(args[0]).map(|k| (args[1], k, args[1])) } else { None }
}

/// Linear-scan slot assignment over the flattened statement list.
struct Alloc {
    slot_of: Vec<Option<Slot>>,
    last_use: Vec<usize>,
    free: Vec<Slot>,
    next: Slot,
}

impl Alloc {
    fn take(&mut self) -> Slot {
        self.free.pop().unwrap_or_else(|| {
            self.next += 1;
            self.next - 1
        })
    }
    fn define(&mut self, v: Value) -> Slot {
        let s = self.take();
        self.slot_of[v.index()] = Some(s);
        s
    }
    fn get(&self, v: Value) -> Slot {
        self.slot_of[v.index()].expect("defined before use")
    }
    /// Frees the slots of `vs` whose last use is position `pos`.
    fn release(&mut self, vs: &[Value], pos: usize) {
        for &v in vs {
            if self.last_use[v.index()] == pos {
                if let Some(s) = self.slot_of[v.index()] {
                    if !self.free.contains(&s) {
                        self.free.push(s);
                    }
                }
            }
        }
    }
}

impl Evaluator {
    /// Compiles `program` for the interpreter.
    #[must_use]
    pub fn new(program: &Program) -> Self {
        // Positions: one per statement in flattened order, plus one for each region's end.
        let n = program.nodes().len();
        let mut last_use = vec![0usize; n];
        let mut pos = 0usize;
        fn uses(p: &Program, stmts: &[Stmt], pos: &mut usize, last: &mut [usize]) {
            for s in stmts {
                *pos += 1;
                match *s {
                    Stmt::Node(v) => match immediate(p, v) {
                        Some((a, _, c)) => {
                            last[a.index()] = *pos;
                            last[c.index()] = *pos;
                        }
                        None => {
                            for a in p.nodes()[v].args() {
                                last[a.index()] = *pos;
                            }
                        }
                    },
                    Stmt::Lazy(l) => {
                        let lazy = &p.lazies()[l];
                        last[lazy.mask.index()] = *pos;
                        uses(p, &lazy.body, pos, last);
                        *pos += 1;
                        last[lazy.mask.index()] = *pos;
                        for r in &lazy.results {
                            last[r.then.index()] = *pos;
                            last[r.otherwise.index()] = *pos;
                        }
                    }
                }
            }
        }
        uses(program, program.body(), &mut pos, &mut last_use);
        // Constants and uniforms are filled once per task, so their slots are never reused.
        for (v, node) in program.nodes().iter() {
            if matches!(node.kind, NodeKind::Const(_) | NodeKind::Uniform { .. }) && last_use[v.index()] > 0 {
                last_use[v.index()] = usize::MAX;
            }
        }
        for o in program.outputs() {
            for v in &o.values {
                last_use[v.index()] = usize::MAX;
            }
        }
        let mut alloc = Alloc { slot_of: vec![None; n], last_use, free: Vec::new(), next: 0 };
        let mut uniform_base = Vec::new();
        let mut words = 0;
        for u in program.uniforms() {
            uniform_base.push(words);
            words += u.components() as usize;
        }
        // Constants and uniforms are filled once per task: their slots come first and are never
        // shared with another value.
        let mut constants = Vec::new();
        let mut uniforms = Vec::new();
        for (v, node) in program.nodes().iter() {
            if alloc.last_use[v.index()] == 0 {
                continue;
            }
            match node.kind {
                NodeKind::Const(w) => constants.push((alloc.define(v), w)),
                NodeKind::Uniform { index, component } => {
                    uniforms.push((alloc.define(v), uniform_base[index as usize] + component as usize));
                }
                _ => {}
            }
        }
        let mut ev = Evaluator {
            program: program.clone(),
            instrs: Vec::new(),
            slots: 0,
            constants,
            uniforms,
            outputs: Vec::new(),
            input_types: Vec::new(),
            output_types: Vec::new(),
        };
        let mut column_base = Vec::new();
        for p in program.inputs() {
            column_base.push(ev.input_types.len());
            ev.input_types.extend(std::iter::repeat_n(p.ty, p.len as usize));
        }
        let mut pos = 0usize;
        ev.compile(program, program.body(), &mut alloc, &mut pos, &column_base);
        for o in program.outputs() {
            for &v in &o.values {
                ev.outputs.push(alloc.get(v));
                ev.output_types.push(o.port.ty);
            }
        }
        ev.slots = alloc.next as usize;
        ev
    }

    fn compile(&mut self, p: &Program, stmts: &[Stmt], alloc: &mut Alloc, pos: &mut usize, cbase: &[usize]) {
        for s in stmts {
            *pos += 1;
            match *s {
                Stmt::Node(v) => {
                    let node = p.nodes()[v];
                    if alloc.last_use[v.index()] == 0 {
                        continue; // never used (an unused input component)
                    }
                    if matches!(node.kind, NodeKind::Const(_) | NodeKind::Uniform { .. }) {
                        continue; // in their own slots already
                    }
                    let dst = alloc.define(v);
                    match node.kind {
                        NodeKind::Const(_) | NodeKind::Uniform { .. } => unreachable!("skipped above"),
                        NodeKind::Input { port, component } => {
                            let column = (cbase[port as usize] + component as usize) as u32;
                            self.instrs.push(Instr::Load { dst, column });
                        }
                        NodeKind::Op { op, args } => {
                            match immediate(p, v) {
                                Some((a, k, c)) => {
                                    let (a, c) = (alloc.get(a), alloc.get(c));
                                    self.instrs.push(Instr::OpK { op, dst, a, k, c });
                                }
                                None => {
                                    let a = args.map(|a| alloc.get(a));
                                    self.instrs.push(Instr::Op { op, dst, args: a });
                                }
                            }
                            alloc.release(node.args(), *pos);
                        }
                        NodeKind::Phi { .. } => unreachable!("phis are defined by their region"),
                    }
                }
                Stmt::Lazy(l) => {
                    let lazy = &p.lazies()[l];
                    let mask = alloc.get(lazy.mask);
                    let begin = self.instrs.len();
                    self.instrs.push(Instr::LazyBegin { mask, end: 0 });
                    self.compile(p, &lazy.body, alloc, pos, cbase);
                    *pos += 1;
                    let results: Vec<(Slot, Slot, Slot)> = lazy
                        .results
                        .iter()
                        .map(|r| (alloc.define(r.phi), alloc.get(r.then), alloc.get(r.otherwise)))
                        .collect();
                    let end = self.instrs.len() as u32;
                    self.instrs[begin] = Instr::LazyBegin { mask, end };
                    self.instrs.push(Instr::LazyEnd { mask, results });
                    let used: Vec<Value> = std::iter::once(lazy.mask)
                        .chain(lazy.results.iter().flat_map(|r| [r.then, r.otherwise]))
                        .collect();
                    alloc.release(&used, *pos);
                }
            }
        }
    }

    /// The program this evaluator runs.
    #[must_use]
    pub fn program(&self) -> &Program {
        &self.program
    }

    /// Number of slots (registers of [`BATCH`] words) it needs.
    #[must_use]
    pub fn slot_count(&self) -> usize {
        self.slots
    }

    /// Evaluates the program at every sample: `inputs` holds one column per input component
    /// (ports in order, components in order), all of one length; returns one column per
    /// output component.
    pub fn run(&self, inputs: &[Column], uniforms: &UniformValues) -> Result<Vec<Column>, ShadeError> {
        if inputs.len() != self.input_types.len() {
            return Err(ShadeError::BadBatch(format!(
                "`{}` takes {} input columns, got {}",
                self.program.name(),
                self.input_types.len(),
                inputs.len()
            )));
        }
        let n = inputs.first().map_or(1, Column::len);
        for (i, (c, &t)) in inputs.iter().zip(&self.input_types).enumerate() {
            if c.ty != t || c.len() != n {
                return Err(ShadeError::BadBatch(format!(
                    "column {i} must hold {n} values of type {}, it holds {} of type {}",
                    t.name(),
                    c.len(),
                    c.ty.name()
                )));
            }
        }
        self.check_uniforms(uniforms)?;
        let cols: Vec<&[u32]> = inputs.iter().map(|c| c.words.as_slice()).collect();
        let task = BATCH * BATCHES_PER_TASK;
        let mut outs: Vec<Vec<u32>> = self.output_types.iter().map(|_| vec![0u32; n]).collect();
        let targets: Vec<Target> = outs.iter_mut().map(|o| Target(o.as_mut_ptr())).collect();
        // Each task on its own: rayon's adaptive splitting runs up to a quarter of them as one,
        // which an idle core cannot share.
        (0..n.div_ceil(task)).into_par_iter().with_max_len(1).for_each(|t| {
            let range = t * task..((t + 1) * task).min(n);
            dispatch(Chunk { ev: self, inputs: &cols, uniforms: uniforms.words(), outputs: &targets, range });
        });
        Ok(self.output_types.iter().zip(outs).map(|(&ty, words)| Column { ty, words }).collect())
    }

    /// Evaluates the program at every point of `grid`, the input `position` taking the point
    /// (every other input must be bound), and returns the outputs as words, sample after
    /// sample, booleans as `0`/`1`: the layout the WGSL compute shader writes.
    pub fn run_grid(
        &self,
        position: &str,
        grid: &Grid,
        uniforms: &UniformValues,
    ) -> Result<Vec<u32>, ShadeError> {
        let port = self.program.position_port(position)?;
        let mut cols = vec![Vec::with_capacity(grid.len()); port.len as usize];
        for z in 0..grid.size[2] {
            for y in 0..grid.size[1] {
                for x in 0..grid.size[0] {
                    let pt = grid.point(x, y, z);
                    for (c, col) in cols.iter_mut().enumerate() {
                        col.push(pt[c]);
                    }
                }
            }
        }
        let cols: Vec<Column> = cols.iter().map(|c| Column::from_f32(c)).collect();
        let outs = self.run(&cols, uniforms)?;
        let mut words = Vec::with_capacity(grid.len() * outs.len());
        for i in 0..grid.len() {
            for o in &outs {
                let w = o.words[i];
                words.push(if o.ty == ScalarType::Bool { u32::from(w != 0) } else { w });
            }
        }
        Ok(words)
    }

    fn check_uniforms(&self, uniforms: &UniformValues) -> Result<(), ShadeError> {
        let expected = UniformValues::defaults(&self.program);
        if expected.words().len() != uniforms.words().len() {
            return Err(ShadeError::BadBatch(format!(
                "uniform values are not those of `{}` ({} words, expected {})",
                self.program.name(),
                uniforms.words().len(),
                expected.words().len()
            )));
        }
        Ok(())
    }
}

/// Where a task writes one output column: the column's start. Tasks write disjoint ranges.
struct Target(*mut u32);
// SAFETY: the pointer is only written through in `Chunk::run`, by one task per sample range,
// while the column it points into outlives the parallel loop.
unsafe impl Send for Target {}
// SAFETY: as above: concurrent tasks write disjoint ranges.
unsafe impl Sync for Target {}

/// One task: a range of samples evaluated batch by batch under [`dispatch`].
struct Chunk<'a> {
    ev: &'a Evaluator,
    inputs: &'a [&'a [u32]],
    uniforms: &'a [u32],
    outputs: &'a [Target],
    range: std::ops::Range<usize>,
}

impl LaneKernel for Chunk<'_> {
    type Output = ();

    #[inline(always)]
    fn run(self) {
        let ev = self.ev;
        let mut regs = vec![[0u32; BATCH]; ev.slots.max(1)];
        for &(s, w) in &ev.constants {
            regs[s as usize] = [w; BATCH];
        }
        for &(s, i) in &ev.uniforms {
            regs[s as usize] = [self.uniforms[i]; BATCH];
        }
        let mut start = self.range.start;
        while start < self.range.end {
            let count = BATCH.min(self.range.end - start);
            run_batch(ev, &mut regs, self.inputs, start, count);
            for (o, &s) in self.outputs.iter().zip(&ev.outputs) {
                // SAFETY: `start + count <= n`, the column's length, and no other task writes
                // this range.
                let dst = unsafe { std::slice::from_raw_parts_mut(o.0.add(start), count) };
                dst.copy_from_slice(&regs[s as usize][..count]);
            }
            start += count;
        }
    }
}

/// Runs every instruction over one batch of `count` samples starting at `start`.
#[inline(always)]
fn run_batch(ev: &Evaluator, regs: &mut [[u32; BATCH]], inputs: &[&[u32]], start: usize, count: usize) {
    let mut pc = 0;
    let base = regs.as_mut_ptr();
    while pc < ev.instrs.len() {
        match &ev.instrs[pc] {
            Instr::Op { op, dst, args } => {
                debug_assert!(args[..op.arity()].iter().all(|a| a != dst));
                // SAFETY: every slot index is below `regs.len()` (the allocator's count), and
                // `dst` differs from every argument (a result slot is taken before the slots of
                // the arguments are freed), so the one mutable reference aliases nothing.
                unsafe {
                    let a = &*base.add(args[0] as usize);
                    let b = &*base.add(args[1] as usize);
                    let c = &*base.add(args[2] as usize);
                    let d = &mut *base.add(*dst as usize);
                    run_lanes(*op, d, a, b, c);
                }
            }
            Instr::OpK { op, dst, a, k, c } => {
                debug_assert!(a != dst && c != dst);
                // SAFETY: as for `Instr::Op`.
                unsafe {
                    let av = &*base.add(*a as usize);
                    let cv = &*base.add(*c as usize);
                    let d = &mut *base.add(*dst as usize);
                    run_lanes(*op, d, av, &Splat(*k), cv);
                }
            }
            Instr::Load { dst, column } => {
                let src = &inputs[*column as usize][start..start + count];
                let d = &mut regs[*dst as usize];
                d[..count].copy_from_slice(src);
                d[count..].fill(0);
            }
            Instr::LazyBegin { mask, end } => {
                if regs[*mask as usize].iter().fold(0, |a, &m| a | m) == 0 {
                    pc = *end as usize;
                    continue;
                }
            }
            Instr::LazyEnd { mask, results } => {
                for &(d, t, o) in results {
                    let m = regs[*mask as usize];
                    let (tv, ov) = (regs[t as usize], regs[o as usize]);
                    let dv = &mut regs[d as usize];
                    for i in 0..BATCH {
                        dv[i] = (m[i] & tv[i]) | (!m[i] & ov[i]);
                    }
                }
            }
        }
        pc += 1;
    }
}
