//! projdyn-codegen: closed-form robot dynamics from a robot description (a DH
//! table or a URDF file).
//!
//! The stages, one module each:
//!
//! ```text
//! robots/arm.yaml | arm.urdf --parse (dh | urdf)--> Chain --derive--> Graph + outputs --emit--> arm.rs
//! ```
//!
//! [`reference`](mod@reference) is an independent numeric Newton-Euler on the
//! chain, used to check the generated code.
//!
//! The robot file formats (the DH form, the URDF form, `.urdf` files) are
//! described in the repository's `docs/robot-format.md`.
//!
//! # Three ways in
//!
//! - **A build script** ([`build::generate_dir`]): every robot file of a
//!   folder becomes `OUT_DIR/<name>.rs`, rebuilt when a file changes.
//! - **The command line**: `projdyn-codegen generate robot.yaml -o robot.rs`,
//!   `projdyn-codegen check robot.yaml`.
//! - **This library**, as below: parse, derive, emit.
//!
//! ```
//! use projdyn_codegen::parse::{dh::chain_from_dh, parse_robot};
//!
//! let yaml = "
//! name: pendulum
//! convention: modified
//! joints:
//!   - name: swing
//!     type: revolute
//!     a: 0
//!     alpha: pi/2
//!     d: 0
//!     theta: 0
//!     link: {mass: 1.5, com: [0.4, 0, 0], inertia: [0.001, 0.02, 0.02, 0, 0, 0]}
//! ";
//! let (robot, warnings) = parse_robot(yaml, "pendulum.yaml")?;
//! assert!(warnings.is_empty());
//! let generated = projdyn_codegen::generate_chain(chain_from_dh(&robot, "pendulum.yaml"))?;
//! assert!(generated.source.contains("pub struct Pendulum;"));
//! let (_, gravity) = generated.counts.iter().find(|(f, _)| *f == "gravity").unwrap();
//! assert!(gravity.total() < 10, "g(q) = m g l cos(q): {gravity}");
//! # Ok::<(), projdyn_codegen::Error>(())
//! ```

#[cfg(feature = "emit")]
pub mod build;
pub mod chain;
pub mod derive;
#[cfg(feature = "emit")]
pub mod emit;
pub mod functions;
pub mod graph;
pub mod parse;
pub mod reference;

#[cfg(feature = "emit")]
use std::path::{Path, PathBuf};

pub use chain::Chain;
#[cfg(feature = "emit")]
pub use emit::FunctionCounts;
pub use parse::{Error, ErrorKind, Robot, Warning};

/// A generated module and what the generator noticed on the way.
#[cfg(feature = "emit")]
#[derive(Debug)]
pub struct Generated {
    /// The chain it was generated from.
    pub chain: Chain,
    /// The module body, formatted.
    pub source: String,
    /// Operation count of each function.
    pub counts: FunctionCounts,
    /// Allowed but suspicious input.
    pub warnings: Vec<Warning>,
    /// Every file read (the robot file, and the URDF it names).
    pub inputs: Vec<PathBuf>,
}

/// Options of a generator run.
#[derive(Clone, Debug, Default)]
pub struct Options {
    /// Treat warnings (triangle-inequality violations) as errors.
    pub strict: bool,
    /// The tip link of a `.urdf` file given directly (robot YAML names its own).
    pub tip: Option<String>,
}

/// Generates the module of a chain.
///
/// # Errors
/// A chain [`chain::check::check`] refuses (a chain built in code gets the
/// front ends' refusals, and any chain one with a joint that moves nothing);
/// a constant of the generated code that is not finite (the last line of
/// defence).
#[cfg(feature = "emit")]
pub fn generate_chain(chain: Chain) -> Result<Generated, Error> {
    chain::check::check(&chain)?;
    let derivation = derive::derive(&chain);
    if let Some(function) = emit::non_finite_function(&derivation) {
        return Err(Error {
            location: parse::Location {
                file: chain.source.clone(),
                ..parse::Location::default()
            },
            kind: ErrorKind::Overflow { function },
        });
    }
    let (source, counts) = match emit::module_source(&chain, &derivation) {
        Ok(ok) => ok,
        // The emitter writes only what it can parse back; failing here is a generator bug.
        Err(e) => unreachable!(
            "projdyn-codegen emitted invalid Rust for {}: {e}",
            chain.source
        ),
    };
    Ok(Generated {
        chain,
        source,
        counts,
        warnings: Vec::new(),
        inputs: Vec::new(),
    })
}

/// Reads, validates and generates a robot file (robot YAML of either form, or
/// a `.urdf` file). `display` names it in messages and docs.
///
/// # Errors
/// Any problem with the file; with `strict`, the first warning too.
#[cfg(feature = "emit")]
pub fn generate_file(path: &Path, display: &str, options: &Options) -> Result<Generated, Error> {
    let loaded = parse::load_chain(path, display, options.tip.as_deref())?;
    if options.strict {
        if let Some(warning) = loaded.warnings.first() {
            return Err(warning.clone().into());
        }
    }
    let mut generated = generate_chain(loaded.chain)?;
    generated.warnings = loaded.warnings;
    generated.inputs = loaded.inputs;
    Ok(generated)
}

pub use projdyn_input::{write_atomically, AtomicFile};
