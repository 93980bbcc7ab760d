//! What can go wrong loading a robot or calling one of its functions.

/// A robot that cannot be loaded, or a call with arguments of the wrong shape.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The robot file, as the generator reports it: file, line:col, joint, field.
    #[error("{0}")]
    Robot(#[from] projdyn_codegen::Error),
    /// A function's constant overflows f64: the chain's numbers are too large.
    #[error("{function}: a constant of the compiled code is {value}; the robot's numbers are too large for f64 arithmetic")]
    Overflow {
        /// The function.
        function: &'static str,
        /// The constant.
        value: f64,
    },
    /// Parameters that make no chain (a count, a value, a massless first moment).
    #[error("{0}")]
    Parameters(String),
    /// Cranelift could not compile a function (a bug, or an unsupported host).
    #[error("compiling {function}: {message}")]
    Compile {
        /// The function, or `(module)`.
        function: &'static str,
        /// Cranelift's message.
        message: String,
    },
    /// A function the robot was loaded without.
    #[error("{function} was not compiled (LoadOptions::functions left it out)")]
    NotCompiled {
        /// The function.
        function: &'static str,
    },
    /// A batch call of a function without a batch form.
    #[error("{function} has no batch form (inverse_dynamics and forward_dynamics have one, with LoadOptions::batches)")]
    NoBatch {
        /// The function.
        function: &'static str,
    },
    /// A call with another number of argument vectors than the function takes.
    #[error("{function} takes {expected} argument vectors, got {got}")]
    Arguments {
        /// The function.
        function: &'static str,
        /// Its argument count.
        expected: usize,
        /// The count given.
        got: usize,
    },
    /// An argument or output of the wrong length.
    #[error("{what} has {got} entries; {expected} expected")]
    Length {
        /// `q`, `qd`, `qdd`, `tau` or `out`.
        what: &'static str,
        /// The length expected.
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// A robot with another joint count than the static type asked for.
    #[error("the robot has {dof} joints, not {expected}")]
    Dof {
        /// The joint count asked for.
        expected: usize,
        /// The robot's.
        dof: usize,
    },
    /// The compiled code refused its own lengths (a bug).
    #[error("internal error: a compiled function's lengths disagree with its table")]
    Internal,
}
