//! WGSL back end: a program as a plain WGSL function, or as a compute shader over a grid.
//!
//! Every node becomes one `let`; constants, inputs and uniforms are spelled inline; a lazy
//! region becomes `var`s for its results and an `if`. Long tuples never reach WGSL as values:
//! the IR is scalar, so a swizzle in the recorded code is just a choice of names here.
//!
//! [`function`] gives `fn name(inputs..., uniforms...) -> NameOutput` to paste into (or
//! `#import` from) a shader of one's own. [`compute`] wraps it in a compute entry point that
//! evaluates it at every point of a [`Grid`] and writes the outputs, as 32-bit words, sample
//! after sample, to a storage buffer; [`ComputeShader::params_bytes`] fills its uniform buffer.

use std::fmt::Write;

use crate::error::ShadeError;
use crate::ir::{NodeKind, Program, ScalarType, Stmt, Value, type_name};
use crate::values::{Grid, UniformValues};

/// The WGSL spelling of a constant word.
fn literal(ty: ScalarType, w: u32) -> String {
    match ty {
        ScalarType::F32 => {
            let v = f32::from_bits(w);
            if !v.is_finite() {
                format!("bitcast<f32>({w:#010x}u)")
            } else if v.is_sign_negative() {
                format!("({v:?}f)")
            } else {
                format!("{v:?}f")
            }
        }
        ScalarType::U32 => format!("{w}u"),
        ScalarType::Bool => (w != 0).to_string(),
    }
}

/// A WGSL type for a port: scalar, vector, or array for long tuples.
fn port_type(ty: ScalarType, len: u32) -> String {
    if len > 4 { format!("array<{}, {len}>", ty.name()) } else { type_name(ty, len) }
}

/// Component `c` of a `len`-component value named `name`.
fn component(name: &str, len: u32, c: u32) -> String {
    match len {
        1 => name.to_string(),
        2..=4 => format!("{name}.{}", ["x", "y", "z", "w"][c as usize]),
        _ => format!("{name}[{c}]"),
    }
}

/// `ring_tile` -> `RingTile`.
fn pascal(name: &str) -> String {
    name.split('_')
        .filter(|s| !s.is_empty())
        .map(|s| {
            let mut c = s.chars();
            c.next().map(|f| f.to_ascii_uppercase().to_string() + c.as_str()).unwrap_or_default()
        })
        .collect()
}

/// The name of the struct [`function`] returns.
#[must_use]
pub fn output_struct_name(program: &Program) -> String {
    format!("{}Output", pascal(program.name()))
}

struct Emitter<'a> {
    p: &'a Program,
    out: String,
}

impl Emitter<'_> {
    fn arg(&self, v: Value) -> String {
        let n = self.p.nodes()[v];
        match n.kind {
            NodeKind::Const(w) => literal(n.ty, w),
            NodeKind::Input { port, component: c } => {
                let port = &self.p.inputs()[port as usize];
                component(&port.name, port.len, c)
            }
            NodeKind::Uniform { index, component: c } => {
                let u = &self.p.uniforms()[index as usize];
                component(&u.name, u.components(), c)
            }
            _ => format!("_v{}", v.index()),
        }
    }

    fn stmts(&mut self, stmts: &[Stmt], depth: usize) {
        let pad = "    ".repeat(depth);
        for stmt in stmts {
            match *stmt {
                Stmt::Node(v) => {
                    let n = self.p.nodes()[v];
                    if let NodeKind::Op { op, args } = n.kind {
                        let mut e = op.wgsl().to_string();
                        for (i, key) in ["{a}", "{b}", "{c}"].iter().enumerate().take(op.arity()) {
                            let mut a = self.arg(args[i]);
                            let shift = matches!(op, crate::Op::Shl | crate::Op::Shr) && i == 1;
                            if shift && !matches!(self.p.nodes()[args[1]].kind, NodeKind::Const(_)) {
                                a = format!("({a} & 31u)");
                            }
                            e = e.replace(key, &a);
                        }
                        let _ = writeln!(self.out, "{pad}let _v{} = {e};", v.index());
                    }
                }
                Stmt::Lazy(l) => {
                    let lazy = &self.p.lazies()[l];
                    for r in &lazy.results {
                        let ty = self.p.nodes()[r.phi].ty.name();
                        let _ = writeln!(
                            self.out,
                            "{pad}var _v{}: {ty} = {};",
                            r.phi.index(),
                            self.arg(r.otherwise)
                        );
                    }
                    let _ = writeln!(self.out, "{pad}if ({}) {{", self.arg(lazy.mask));
                    self.stmts(&lazy.body, depth + 1);
                    for r in &lazy.results {
                        let _ = writeln!(self.out, "{pad}    _v{} = {};", r.phi.index(), self.arg(r.then));
                    }
                    let _ = writeln!(self.out, "{pad}}}");
                }
            }
        }
    }
}

/// The program as a WGSL function `fn name(inputs..., uniforms...) -> NameOutput`, preceded by
/// the output struct.
#[must_use]
pub fn function(program: &Program) -> String {
    let mut e = Emitter { p: program, out: String::new() };
    let sname = output_struct_name(program);
    let _ = writeln!(e.out, "struct {sname} {{");
    for o in program.outputs() {
        let _ = writeln!(e.out, "    {}: {},", o.port.name, port_type(o.port.ty, o.port.len));
    }
    let _ = writeln!(e.out, "}}\n");
    let params: Vec<String> = program
        .inputs()
        .iter()
        .map(|p| format!("{}: {}", p.name, port_type(p.ty, p.len)))
        .chain(
            program.uniforms().iter().map(|u| format!("{}: {}", u.name, port_type(u.ty(), u.components()))),
        )
        .collect();
    let _ = writeln!(e.out, "fn {}({}) -> {sname} {{", program.name(), params.join(", "));
    e.stmts(program.body(), 1);
    let fields: Vec<String> = program
        .outputs()
        .iter()
        .map(|o| {
            let vals: Vec<String> = o.values.iter().map(|&v| e.arg(v)).collect();
            if o.port.len == 1 {
                vals[0].clone()
            } else {
                format!("{}({})", port_type(o.port.ty, o.port.len), vals.join(", "))
            }
        })
        .collect();
    let _ = writeln!(e.out, "    return {sname}({});\n}}", fields.join(", "));
    e.out
}

/// Size in bytes of the fixed part of the compute shader's uniform block: `origin`,
/// `step_x`, `step_y`, `step_z` (vec4<f32>), `size` (the tile's size) and `base` (the tile's
/// first grid index) (vec4<u32>).
const HEADER_BYTES: u32 = 96;

/// A compute shader made by [`compute`], with what a runtime needs to drive it.
#[derive(Clone, Debug, PartialEq)]
pub struct ComputeShader {
    /// WGSL source: the function, the bindings and the entry point `main`.
    pub source: String,
    /// `@workgroup_size` of `main`.
    pub workgroup_size: [u32; 3],
    /// 32-bit words written per sample (all output components, in order).
    pub words_per_sample: u32,
    /// Size in bytes of the uniform buffer at `@binding(0)`.
    pub params_size: u32,
    /// Number of uniform words after the header.
    pub uniform_words: u32,
}

impl ComputeShader {
    /// The uniform buffer contents for all of `grid` and `uniforms` (booleans as `0`/`1`).
    #[must_use]
    pub fn params_bytes(&self, grid: &Grid, uniforms: &UniformValues) -> Vec<u8> {
        self.tile_params_bytes(grid, [0; 3], grid.size, uniforms)
    }

    /// The uniform buffer contents for the tile of `grid` of `size` points starting at grid
    /// index `base`: point `(x, y, z)` of the tile is point `base + (x, y, z)` of the grid, so a
    /// tiled render computes exactly the untiled one's positions.
    #[must_use]
    pub fn tile_params_bytes(
        &self,
        grid: &Grid,
        base: [u32; 3],
        size: [u32; 3],
        uniforms: &UniformValues,
    ) -> Vec<u8> {
        let mut words: Vec<u32> = Vec::with_capacity(self.params_size as usize / 4);
        words.extend(grid.origin.iter().map(|f| f.to_bits()));
        for s in &grid.step {
            words.extend(s.iter().map(|f| f.to_bits()));
        }
        words.extend(size);
        words.push(0);
        words.extend(base);
        words.push(0);
        words.extend(uniforms.words().iter().copied());
        words.resize(self.params_size as usize / 4, 0);
        words.iter().flat_map(|w| w.to_le_bytes()).collect()
    }
}

/// The program as a compute shader over a grid of `dims` (1 to 3) dimensions, the input
/// `position` taking the grid point. Every other input must have been bound first.
pub fn compute(program: &Program, position: &str, dims: u32) -> Result<ComputeShader, ShadeError> {
    let port = program.position_port(position)?;
    let dims = dims.clamp(1, 3);
    let workgroup_size = match dims {
        1 => [64, 1, 1],
        2 => [8, 8, 1],
        _ => [4, 4, 4],
    };
    let mut src = function(program);
    src.push_str("\nstruct Params {\n    origin: vec4<f32>,\n    step_x: vec4<f32>,\n    step_y: vec4<f32>,\n    step_z: vec4<f32>,\n    size: vec4<u32>,\n    base: vec4<u32>,\n");
    let mut uniform_words = 0;
    let mut uniform_args = Vec::new();
    for u in program.uniforms() {
        let host_ty = if u.ty() == ScalarType::Bool { "u32" } else { u.ty().name() };
        let fields: Vec<String> = (0..u.components())
            .map(|c| if u.components() == 1 { format!("u_{}", u.name) } else { format!("u_{}_{c}", u.name) })
            .collect();
        for f in &fields {
            let _ = writeln!(src, "    {f}: {host_ty},");
        }
        uniform_words += u.components();
        let reads: Vec<String> = fields
            .iter()
            .map(|f| {
                if u.ty() == ScalarType::Bool { format!("(params.{f} != 0u)") } else { format!("params.{f}") }
            })
            .collect();
        uniform_args.push(if u.components() == 1 {
            reads[0].clone()
        } else {
            format!("{}({})", port_type(u.ty(), u.components()), reads.join(", "))
        });
    }
    src.push_str("}\n\n@group(0) @binding(0) var<uniform> params: Params;\n@group(0) @binding(1) var<storage, read_write> out_data: array<u32>;\n\n");
    let [wx, wy, wz] = workgroup_size;
    let _ = writeln!(
        src,
        "@compute @workgroup_size({wx}, {wy}, {wz})\nfn main(@builtin(global_invocation_id) gid: vec3<u32>) {{"
    );
    src.push_str("    if (gid.x >= params.size.x || gid.y >= params.size.y || gid.z >= params.size.z) {\n        return;\n    }\n");
    src.push_str("    let g = gid + params.base.xyz;\n");
    src.push_str("    let pos = params.origin + f32(g.x) * params.step_x + f32(g.y) * params.step_y + f32(g.z) * params.step_z;\n");
    let pos_arg = match port.len {
        1 => "pos.x",
        2 => "pos.xy",
        3 => "pos.xyz",
        _ => "pos",
    };
    let args: Vec<String> = std::iter::once(pos_arg.to_string()).chain(uniform_args).collect();
    let _ = writeln!(src, "    let r = {}({});", program.name(), args.join(", "));
    let words_per_sample: u32 = program.outputs().iter().map(|o| o.port.len).sum();
    let _ = writeln!(
        src,
        "    let first = (gid.x + params.size.x * (gid.y + params.size.y * gid.z)) * {words_per_sample}u;"
    );
    let mut k = 0;
    for o in program.outputs() {
        for c in 0..o.port.len {
            let v = component(&format!("r.{}", o.port.name), o.port.len, c);
            let word = match o.port.ty {
                ScalarType::F32 => format!("bitcast<u32>({v})"),
                ScalarType::U32 => v,
                ScalarType::Bool => format!("select(0u, 1u, {v})"),
            };
            let _ = writeln!(src, "    out_data[first + {k}u] = {word};");
            k += 1;
        }
    }
    src.push_str("}\n");
    let params_size = (HEADER_BYTES + 4 * uniform_words).div_ceil(16) * 16;
    Ok(ComputeShader { source: src, workgroup_size, words_per_sample, params_size, uniform_words })
}

/// Parses and validates WGSL with naga, returning the module and its analysis.
pub fn validate(source: &str) -> Result<(naga::Module, naga::valid::ModuleInfo), ShadeError> {
    let module = naga::front::wgsl::parse_str(source)
        .map_err(|e| ShadeError::Naga { stage: "WGSL (parse)".into(), message: e.emit_to_string(source) })?;
    let info =
        naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::all())
            .validate(&module)
            .map_err(|e| ShadeError::Naga {
                stage: "WGSL (validate)".into(),
                message: e.emit_to_string(source),
            })?;
    Ok((module, info))
}
