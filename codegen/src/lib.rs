//! projdyn-codegen: closed-form robot dynamics from a DH robot description.
//!
//! The stages, one module each:
//!
//! ```text
//! robots/arm.yaml --parse--> Robot --derive::dh--> Chain --derive--> Graph + outputs --emit--> arm.rs
//! ```
//!
//! [`reference`](mod@reference) is an independent numeric Newton-Euler on the parsed robot,
//! used to check the generated code.

pub mod chain;
pub mod derive;
#[cfg(feature = "emit")]
pub mod emit;
pub mod graph;
pub mod parse;
pub mod reference;

use std::io::Write;
use std::path::Path;

#[cfg(feature = "emit")]
pub use emit::FunctionCounts;
pub use parse::{Error, ErrorKind, Robot, Warning};

/// A generated module and what the generator noticed on the way.
#[cfg(feature = "emit")]
#[derive(Debug)]
pub struct Generated {
    /// The validated robot.
    pub robot: Robot,
    /// The module body, formatted.
    pub source: String,
    /// Operation count of each function.
    pub counts: FunctionCounts,
    /// Allowed but suspicious input.
    pub warnings: Vec<Warning>,
}

/// Options of a generator run.
#[derive(Clone, Copy, Debug, Default)]
pub struct Options {
    /// Treat warnings (triangle-inequality violations) as errors.
    pub strict: bool,
}

/// Generates the module of a parsed robot. `source_path` is named in the docs.
#[cfg(feature = "emit")]
pub fn generate_robot(robot: Robot, source_path: &str) -> Generated {
    let chain = derive::dh::chain_from_dh(&robot);
    let derivation = derive::derive(&chain);
    let (source, counts) = match emit::module_source(&robot, source_path, &derivation) {
        Ok(ok) => ok,
        // The emitter writes only what it can parse back; failing here is a generator bug.
        Err(e) => unreachable!("projdyn-codegen emitted invalid Rust for {source_path}: {e}"),
    };
    Generated {
        robot,
        source,
        counts,
        warnings: Vec::new(),
    }
}

/// Parses, validates and generates a robot file. `display` names it in messages and docs.
///
/// # Errors
/// Any problem with the file; with `strict`, the first warning too.
#[cfg(feature = "emit")]
pub fn generate_file(path: &Path, display: &str, options: Options) -> Result<Generated, Error> {
    let (robot, warnings) = parse::load_robot(path, display)?;
    if options.strict {
        if let Some(warning) = warnings.first() {
            return Err(warning.clone().into());
        }
    }
    let mut generated = generate_robot(robot, display);
    generated.warnings = warnings;
    Ok(generated)
}

/// Writes `contents` to `path` atomically: a temporary file beside it, then a rename.
///
/// # Errors
/// Any I/O failure; the target is then left as it was.
pub fn write_atomically(path: &Path, contents: impl AsRef<[u8]>) -> std::io::Result<()> {
    let directory = match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir,
        _ => Path::new("."),
    };
    let file_name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let temporary = directory.join(format!(".{file_name}.{}.tmp", std::process::id()));
    let result = (|| {
        let mut file = std::fs::File::create(&temporary)?;
        file.write_all(contents.as_ref())?;
        file.sync_all()?;
        std::fs::rename(&temporary, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&temporary);
    }
    result
}
