//! The IR: typed, scalarised SSA in arenas, with one structured construct.
//!
//! A [`Program`] owns an arena of [`Node`]s. Every node is one scalar value of one
//! [`ScalarType`]: a constant, a component of an input or uniform, an [`Op`] over earlier nodes,
//! or the result of a lazy region. Arguments always point to earlier nodes, so the arena order is
//! a valid evaluation order and the nodes form a DAG.
//!
//! Statements form a tree over that DAG (as in naga): the program body is a list of
//! [`Stmt`]s, each naming a node to compute or a [`Lazy`] region. A lazy region has a mask, a
//! body of its own statements and results; each result is `mask ? then : otherwise`, where
//! `then` is computed in the body and `otherwise` outside. Executors may skip the body when no
//! lane's mask is set, so a value computed in a body is used only inside it or as a `then`.
//!
//! Invariants kept by [`Builder`]: no two nodes are equal (hash-consing), no op has only
//! constant arguments (folding), and, in a finished program, every node is needed by an
//! output (dead code is dropped). Constants, inputs and uniforms live in the top-level body.

mod arena;
mod builder;
mod op;
mod print;

pub use arena::{Arena, Handle};
pub use builder::Builder;
pub(crate) use builder::check_name;
pub use op::{Op, ScalarType};
pub(crate) use op::{Splat, Word, run_lanes};

/// A node of the IR: one scalar value.
pub type Value = Handle<Node>;

/// How a node's value is made.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum NodeKind {
    /// A constant, as its 32-bit word (float bits; booleans all ones or zero).
    Const(u32),
    /// Component `component` of input port `port`.
    Input {
        /// Index into [`Program::inputs`].
        port: u32,
        /// Component.
        component: u32,
    },
    /// Component `component` of uniform `index`.
    Uniform {
        /// Index into [`Program::uniforms`].
        index: u32,
        /// Component.
        component: u32,
    },
    /// An operation; arguments past the op's arity repeat the first and are ignored.
    Op {
        /// The operation.
        op: Op,
        /// Its arguments.
        args: [Value; 3],
    },
    /// Result `index` of lazy region `lazy`.
    Phi {
        /// The region.
        lazy: Handle<Lazy>,
        /// Which result.
        index: u32,
    },
}

/// One scalar value of the IR.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Node {
    /// How it is made.
    pub kind: NodeKind,
    /// Its type.
    pub ty: ScalarType,
}

impl Node {
    /// The arguments of an op node (empty for other kinds).
    #[must_use]
    pub fn args(&self) -> &[Value] {
        match &self.kind {
            NodeKind::Op { op, args } => &args[..op.arity()],
            _ => &[],
        }
    }
}

/// A statement of a body.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stmt {
    /// Compute a node.
    Node(Value),
    /// Run a lazy region.
    Lazy(Handle<Lazy>),
}

/// A region evaluated only where its mask is set; see the module docs.
#[derive(Clone, Debug, PartialEq)]
pub struct Lazy {
    /// Where the region is needed.
    pub mask: Value,
    /// Its statements.
    pub body: Vec<Stmt>,
    /// Its results: `phi = mask ? then : otherwise`.
    pub results: Vec<LazyResult>,
}

/// One result of a [`Lazy`] region.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LazyResult {
    /// The node that holds the result.
    pub phi: Value,
    /// Its value where the mask is set, computed in the body.
    pub then: Value,
    /// Its value elsewhere, computed outside.
    pub otherwise: Value,
}

/// A named, typed input or output of a program: `len` components of type `ty`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Port {
    /// Its name (an identifier).
    pub name: String,
    /// Component type.
    pub ty: ScalarType,
    /// Number of components, 1 to 4 for WGSL vector types or more for long tuples.
    pub len: u32,
}

/// An output port and the nodes that give its components.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Output {
    /// Name and type.
    pub port: Port,
    /// One node per component.
    pub values: Vec<Value>,
}

/// What kind of parameter a uniform is: its type, default and range, for sliders and checks.
#[derive(Clone, Debug, PartialEq)]
pub enum UniformKind {
    /// A float in `[min, max]`.
    Float {
        /// Default value.
        default: f32,
        /// Smallest sensible value.
        min: f32,
        /// Largest sensible value.
        max: f32,
    },
    /// An unsigned integer in `[min, max]`.
    Int {
        /// Default value.
        default: u32,
        /// Smallest sensible value.
        min: u32,
        /// Largest sensible value.
        max: u32,
    },
    /// An on/off switch.
    Toggle {
        /// Default value.
        default: bool,
    },
    /// A linear RGB colour, each channel in `[0, 1]`.
    Color {
        /// Default value.
        default: [f32; 3],
    },
}

/// A named parameter of a program, set per frame without recompiling.
#[derive(Clone, Debug, PartialEq)]
pub struct Uniform {
    /// Its name (an identifier).
    pub name: String,
    /// One line saying what it does (a tooltip in the viewer).
    pub doc: String,
    /// Type, default and range.
    pub kind: UniformKind,
}

impl Uniform {
    /// Component type.
    #[must_use]
    pub fn ty(&self) -> ScalarType {
        match self.kind {
            UniformKind::Float { .. } | UniformKind::Color { .. } => ScalarType::F32,
            UniformKind::Int { .. } => ScalarType::U32,
            UniformKind::Toggle { .. } => ScalarType::Bool,
        }
    }
    /// Number of components.
    #[must_use]
    pub fn components(&self) -> u32 {
        match self.kind {
            UniformKind::Color { .. } => 3,
            _ => 1,
        }
    }
    /// The default, as words.
    #[must_use]
    pub fn default_words(&self) -> Vec<u32> {
        match self.kind {
            UniformKind::Float { default, .. } => vec![default.to_bits()],
            UniformKind::Int { default, .. } => vec![default],
            UniformKind::Toggle { default } => vec![default.to_word()],
            UniformKind::Color { default } => default.iter().map(|c| c.to_bits()).collect(),
        }
    }
}

/// A recorded program: inputs, uniforms, outputs and the IR that computes them.
///
/// Made by [`Program::record`](crate::Program::record) or a [`Builder`], combined by the
/// shader algebra, printed by `Display`, emitted by [`crate::wgsl`], run by [`crate::eval`].
#[derive(Clone, Debug)]
pub struct Program {
    pub(crate) name: String,
    pub(crate) inputs: Vec<Port>,
    pub(crate) uniforms: Vec<Uniform>,
    pub(crate) outputs: Vec<Output>,
    pub(crate) nodes: Arena<Node>,
    pub(crate) lazies: Arena<Lazy>,
    pub(crate) body: Vec<Stmt>,
}

impl Program {
    /// Its name (the WGSL function name).
    #[must_use]
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Input ports, in order.
    #[must_use]
    pub fn inputs(&self) -> &[Port] {
        &self.inputs
    }
    /// Uniforms, in order.
    #[must_use]
    pub fn uniforms(&self) -> &[Uniform] {
        &self.uniforms
    }
    /// Outputs, in order.
    #[must_use]
    pub fn outputs(&self) -> &[Output] {
        &self.outputs
    }
    /// The node arena.
    #[must_use]
    pub fn nodes(&self) -> &Arena<Node> {
        &self.nodes
    }
    /// The lazy regions.
    #[must_use]
    pub fn lazies(&self) -> &Arena<Lazy> {
        &self.lazies
    }
    /// The top-level statements.
    #[must_use]
    pub fn body(&self) -> &[Stmt] {
        &self.body
    }
    /// Number of op nodes (the work per sample, before lazy regions are skipped).
    #[must_use]
    pub fn op_count(&self) -> usize {
        self.nodes.iter().filter(|(_, n)| matches!(n.kind, NodeKind::Op { .. })).count()
    }
    /// The same program under another name.
    pub fn renamed(&self, name: &str) -> Result<Program, crate::ShadeError> {
        builder::check_name(crate::NameKind::Program, name)?;
        Ok(Program { name: name.to_string(), ..self.clone() })
    }
    pub(crate) fn input_index(&self, name: &str) -> Result<usize, crate::ShadeError> {
        self.inputs.iter().position(|p| p.name == name).ok_or_else(|| crate::ShadeError::UnknownName {
            kind: crate::NameKind::Input,
            name: name.to_string(),
            program: self.name.clone(),
            available: self.inputs.iter().map(|p| p.name.clone()).collect(),
        })
    }
    pub(crate) fn uniform_index(&self, name: &str) -> Result<usize, crate::ShadeError> {
        self.uniforms.iter().position(|u| u.name == name).ok_or_else(|| crate::ShadeError::UnknownName {
            kind: crate::NameKind::Uniform,
            name: name.to_string(),
            program: self.name.clone(),
            available: self.uniforms.iter().map(|u| u.name.clone()).collect(),
        })
    }
    pub(crate) fn output_index(&self, name: &str) -> Result<usize, crate::ShadeError> {
        self.outputs.iter().position(|o| o.port.name == name).ok_or_else(|| crate::ShadeError::UnknownName {
            kind: crate::NameKind::Output,
            name: name.to_string(),
            program: self.name.clone(),
            available: self.outputs.iter().map(|o| o.port.name.clone()).collect(),
        })
    }
    /// The input `position` that takes a grid's points, checked: f32 with 1 to 4 components,
    /// and the only input (every other one must have been bound).
    pub(crate) fn position_port(&self, position: &str) -> Result<&Port, crate::ShadeError> {
        let port = &self.inputs[self.input_index(position)?];
        if port.ty != ScalarType::F32 || !(1..=4).contains(&port.len) {
            return Err(crate::ShadeError::BadPosition {
                program: self.name.clone(),
                name: port.name.clone(),
                ty: type_name(port.ty, port.len),
            });
        }
        if let Some(other) = self.inputs.iter().find(|q| q.name != position) {
            return Err(crate::ShadeError::UnboundInput {
                program: self.name.clone(),
                name: other.name.clone(),
            });
        }
        Ok(port)
    }

    pub(crate) fn port_desc(&self, p: &Port) -> crate::PortDesc {
        crate::PortDesc { program: self.name.clone(), name: p.name.clone(), ty: p.ty, len: p.len }
    }
}

/// The WGSL type of `len` components of `ty` (`f32`, `vec3<u32>`); longer tuples print as
/// `f32x8` (they never reach WGSL as one value).
#[must_use]
pub fn type_name(ty: ScalarType, len: u32) -> String {
    match len {
        1 => ty.name().to_string(),
        2..=4 => format!("vec{len}<{}>", ty.name()),
        _ => format!("{}x{len}", ty.name()),
    }
}
