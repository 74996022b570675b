//! The IR as readable text (`Display` for [`Program`]), used by snapshots and for debugging.

use std::fmt::{self, Write};

use super::{NodeKind, Program, ScalarType, Stmt, UniformKind, Value, type_name};

/// A constant word in the IR text: floats by their shortest round-trip decimal.
pub(crate) fn const_text(ty: ScalarType, w: u32) -> String {
    match ty {
        ScalarType::F32 => format!("{:?}", f32::from_bits(w)),
        ScalarType::U32 => format!("{w}u"),
        ScalarType::Bool => (w != 0).to_string(),
    }
}

impl Program {
    fn arg_text(&self, v: Value) -> String {
        match self.nodes[v].kind {
            NodeKind::Const(w) => const_text(self.nodes[v].ty, w),
            NodeKind::Input { port, component } => {
                component_text(&self.inputs[port as usize].name, self.inputs[port as usize].len, component)
            }
            NodeKind::Uniform { index, component } => {
                let u = &self.uniforms[index as usize];
                format!("${}", component_text(&u.name, u.components(), component))
            }
            _ => format!("v{}", v.index()),
        }
    }

    fn write_stmts(&self, out: &mut String, stmts: &[Stmt], depth: usize) -> fmt::Result {
        let pad = "  ".repeat(depth);
        for stmt in stmts {
            match *stmt {
                Stmt::Node(v) => {
                    let n = self.nodes[v];
                    if let NodeKind::Op { op, .. } = n.kind {
                        let args: Vec<String> = n.args().iter().map(|&a| self.arg_text(a)).collect();
                        writeln!(
                            out,
                            "{pad}v{}: {} = {} {}",
                            v.index(),
                            n.ty.name(),
                            op.name(),
                            args.join(", ")
                        )?;
                    }
                }
                Stmt::Lazy(l) => {
                    let lazy = &self.lazies[l];
                    writeln!(out, "{pad}lazy if {} {{", self.arg_text(lazy.mask))?;
                    self.write_stmts(out, &lazy.body, depth + 1)?;
                    write!(out, "{pad}}} ->")?;
                    for r in &lazy.results {
                        write!(
                            out,
                            " v{} = {} | {};",
                            r.phi.index(),
                            self.arg_text(r.then),
                            self.arg_text(r.otherwise)
                        )?;
                    }
                    out.push('\n');
                }
            }
        }
        Ok(())
    }
}

fn component_text(name: &str, len: u32, component: u32) -> String {
    if len == 1 { name.to_string() } else { format!("{name}[{component}]") }
}

impl fmt::Display for Program {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut out = String::new();
        writeln!(out, "program {} ({} ops)", self.name, self.op_count())?;
        for p in &self.inputs {
            writeln!(out, "input {}: {}", p.name, type_name(p.ty, p.len))?;
        }
        for u in &self.uniforms {
            let range = match &u.kind {
                UniformKind::Float { default, min, max } => format!("= {default:?} in [{min:?}, {max:?}]"),
                UniformKind::Int { default, min, max } => format!("= {default} in [{min}, {max}]"),
                UniformKind::Toggle { default } => format!("= {default}"),
                UniformKind::Color { default } => format!("= {default:?}"),
            };
            writeln!(out, "uniform ${}: {} {range}  # {}", u.name, type_name(u.ty(), u.components()), u.doc)?;
        }
        self.write_stmts(&mut out, &self.body, 0)?;
        for o in &self.outputs {
            let vals: Vec<String> = o.values.iter().map(|&v| self.arg_text(v)).collect();
            writeln!(
                out,
                "output {}: {} = {}",
                o.port.name,
                type_name(o.port.ty, o.port.len),
                vals.join(", ")
            )?;
        }
        f.write_str(&out)
    }
}
