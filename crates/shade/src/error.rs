//! The error type of this crate.

use crate::ir::ScalarType;

/// What kind of named thing an error is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NameKind {
    /// A program.
    Program,
    /// An input port.
    Input,
    /// An output port.
    Output,
    /// A uniform.
    Uniform,
}

impl std::fmt::Display for NameKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            NameKind::Program => "program",
            NameKind::Input => "input",
            NameKind::Output => "output",
            NameKind::Uniform => "uniform",
        })
    }
}

/// A port's name and type, as errors print it: `p: vec2<f32>`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PortDesc {
    /// The program it belongs to.
    pub program: String,
    /// The port's name.
    pub name: String,
    /// Its scalar type.
    pub ty: ScalarType,
    /// Its number of components.
    pub len: u32,
}

impl std::fmt::Display for PortDesc {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "`{}.{}: {}`", self.program, self.name, crate::ir::type_name(self.ty, self.len))
    }
}

/// Everything that can go wrong when recording, composing, emitting or evaluating a program.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum ShadeError {
    /// A name that is not a valid identifier.
    #[error(
        "invalid {kind} name `{name}`: use letters, digits and `_`, start with a letter, and avoid WGSL keywords"
    )]
    InvalidName {
        /// What was being named.
        kind: NameKind,
        /// The name.
        name: String,
    },
    /// Two things of one kind with the same name.
    #[error("program `{program}` already has an {kind} named `{name}`")]
    DuplicateName {
        /// What was being named.
        kind: NameKind,
        /// The name.
        name: String,
        /// The program.
        program: String,
    },
    /// A name that does not exist.
    #[error("program `{program}` has no {kind} named `{name}`{}", suggest(.available))]
    UnknownName {
        /// What was looked up.
        kind: NameKind,
        /// The name.
        name: String,
        /// The program searched.
        program: String,
        /// The names that do exist.
        available: Vec<String>,
    },
    /// Two programs with different numbers of ports where they are joined.
    #[error(
        "cannot connect `{left}` to `{right}`: {left} has {left_count} output(s) but {right} has {right_count} input(s)"
    )]
    ArityMismatch {
        /// The program whose outputs feed.
        left: String,
        /// Its output count.
        left_count: usize,
        /// The program whose inputs are fed.
        right: String,
        /// Its input count.
        right_count: usize,
    },
    /// Two ports of different types where they are joined.
    #[error("type mismatch: {left} does not match {right}")]
    TypeMismatch {
        /// One side.
        left: PortDesc,
        /// The other side.
        right: PortDesc,
    },
    /// A connection by name where no name matches.
    #[error(
        "no output of `{left}` has the name of an input of `{right}` (outputs: {outputs:?}; inputs: {inputs:?})"
    )]
    NothingToConnect {
        /// The program whose outputs feed.
        left: String,
        /// The program whose inputs are fed.
        right: String,
        /// `left`'s outputs.
        outputs: Vec<String>,
        /// `right`'s inputs.
        inputs: Vec<String>,
    },
    /// A value of the wrong type or length for a port or uniform.
    #[error("`{name}` takes {expected}, not {given}")]
    WrongValue {
        /// The port or uniform.
        name: String,
        /// What it takes.
        expected: String,
        /// What was given.
        given: String,
    },
    /// An input left unbound where the program must be closed (a compute shader or grid).
    #[error(
        "input `{name}` of `{program}` is not the sample position and is not bound: bind it to a constant or a uniform first"
    )]
    UnboundInput {
        /// The program.
        program: String,
        /// The input.
        name: String,
    },
    /// The sample position input is of the wrong type.
    #[error("the position input `{name}` of `{program}` must be f32 with 1 to 4 components, not {ty}")]
    BadPosition {
        /// The program.
        program: String,
        /// The input.
        name: String,
        /// Its type.
        ty: String,
    },
    /// Input data of the wrong shape for `eval`.
    #[error("evaluation input: {0}")]
    BadBatch(String),
    /// naga rejected the generated shader (a bug in this crate: please report it).
    #[error("naga rejected the generated {stage}:\n{message}")]
    Naga {
        /// What was being parsed, validated or written.
        stage: String,
        /// naga's report.
        message: String,
    },
}

fn suggest(available: &[String]) -> String {
    if available.is_empty() { String::new() } else { format!(" (it has: {})", available.join(", ")) }
}
