//! The build-script route: generate robots into `OUT_DIR` from a crate's
//! `build.rs`.
//!
//! ```no_run
//! // build.rs of a crate with `projdyn-codegen` in [build-dependencies]
//! // and `projdyn` in [dependencies], inside its `fn main`:
//! if projdyn_codegen::build::generate_dir("robots").is_err() {
//!     std::process::exit(1); // the reasons are already printed for cargo
//! }
//! ```
//!
//! ```text
//! // src/lib.rs: one module per robot file, named after its `name`
//! mod arm {
//!     include!(concat!(env!("OUT_DIR"), "/arm.rs"));
//! }
//! ```
//!
//! Every robot file of the folder (`*.yaml`, `*.yml`: the DH form or the URDF
//! form, whose URDF file is read too) becomes `OUT_DIR/<name>.rs`, written
//! atomically. The script tells cargo to rerun when any of them, the folder
//! or a URDF they name changes, forwards each warning as `cargo:warning=`, and
//! reports every bad file, not only the first, as `cargo::error=` with its
//! one-line message.

use crate::{generate_file, write_atomically, Generated, Options};
use std::path::{Path, PathBuf};

/// The file name for an index of the generated modules in `OUT_DIR` (what
/// `projdyn-robots` includes): no robot's module can take it, since a
/// robot's name is an identifier and this has a hyphen (a robot named
/// `robots` once replaced an index named `robots.rs`).
pub const INDEX_FILE: &str = "robot-index.rs";

/// One generated robot module.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Module {
    /// The module name (the robot's `name`), e.g. `arm`.
    pub name: String,
    /// The struct implementing `projdyn::RobotModel`, e.g. `Arm`.
    pub type_name: String,
    /// The robot file as named in messages and docs (`robots/arm.yaml`).
    pub source: String,
    /// The written module, `OUT_DIR/<name>.rs`.
    pub file: PathBuf,
    /// Degrees of freedom.
    pub dof: usize,
    /// `modified`, `standard` or `urdf`.
    pub origin: &'static str,
    /// The robot file's description.
    pub description: String,
}

impl Module {
    /// `pub mod <name> { include!(...); }` for an index file in `OUT_DIR`,
    /// with the robot's summary as its doc.
    pub fn declaration(&self) -> String {
        // `{:?}` writes a Rust string literal, escaping whatever the description holds.
        let doc = format!(
            "`{}` ({}, {} DOF) from `{}`: {}",
            self.name, self.origin, self.dof, self.source, self.description
        );
        format!(
            "#[doc = {doc:?}]\npub mod {} {{ include!(concat!(env!(\"OUT_DIR\"), \"/{}.rs\")); }}\n",
            self.name, self.name
        )
    }
}

/// Why a build script could not generate every robot. Each reason has been
/// printed for cargo (`cargo::error=`) already.
#[derive(Debug, thiserror::Error)]
#[error("{} robot file(s) could not be generated: {}", .messages.len(), .messages.join("; "))]
pub struct BuildError {
    /// One line per failure, as printed.
    pub messages: Vec<String>,
}

/// Generates every robot file of `dir` into `OUT_DIR`, sorted by file name.
///
/// # Errors
/// A [`BuildError`] listing every file that failed (the others are written).
pub fn generate_dir(dir: impl AsRef<Path>) -> Result<Vec<Module>, BuildError> {
    let dir = dir.as_ref();
    println!("cargo:rerun-if-changed={}", dir.display());
    let entries = std::fs::read_dir(dir).map_err(|e| fail(format!("{}: {e}", dir.display())))?;
    let mut files: Vec<PathBuf> = entries
        .filter_map(|entry| entry.ok().map(|e| e.path()))
        .filter(|path| {
            path.extension()
                .is_some_and(|ext| ext == "yaml" || ext == "yml")
        })
        .collect();
    files.sort();
    generate_files(&files)
}

/// Generates the given robot files into `OUT_DIR`.
///
/// # Errors
/// A [`BuildError`] listing every file that failed (the others are written).
pub fn generate_files(files: &[PathBuf]) -> Result<Vec<Module>, BuildError> {
    let out_dir = std::env::var_os("OUT_DIR")
        .map(PathBuf::from)
        .ok_or_else(|| fail("OUT_DIR is not set: call this from a build script".to_string()))?;
    let mut modules: Vec<Module> = Vec::new();
    let mut messages = Vec::new();
    for path in files {
        println!("cargo:rerun-if-changed={}", path.display());
        match module(path, &out_dir, &modules) {
            Ok(module) => modules.push(module),
            Err(message) => {
                report_error(&message);
                messages.push(message);
            }
        }
    }
    if messages.is_empty() {
        Ok(modules)
    } else {
        Err(BuildError { messages })
    }
}

/// Generates and writes one robot, refusing a name another file already has.
fn module(path: &Path, out_dir: &Path, earlier: &[Module]) -> Result<Module, String> {
    let display = display_name(path);
    let generated: Generated =
        generate_file(path, &display, &Options::default()).map_err(|e| e.to_string())?;
    for input in generated.inputs.iter().skip(1) {
        println!("cargo:rerun-if-changed={}", input.display());
    }
    for warning in &generated.warnings {
        println!("cargo:warning={warning}");
    }
    let chain = &generated.chain;
    if let Some(other) = earlier.iter().find(|m| m.name == chain.name) {
        return Err(format!(
            "{display}: name: robot name `{}` is already used by {}",
            chain.name, other.source
        ));
    }
    let file = out_dir.join(format!("{}.rs", chain.name));
    write_atomically(&file, &generated.source).map_err(|e| format!("{}: {e}", file.display()))?;
    Ok(Module {
        name: chain.name.clone(),
        type_name: crate::emit::names::type_name(&chain.name),
        source: display,
        file,
        dof: chain.dof(),
        origin: chain.origin.name(),
        description: chain.description.clone(),
    })
}

/// `robots/arm.yaml`: the file under its folder's name, with `/`, as messages
/// and generated docs name it (never an absolute path).
fn display_name(path: &Path) -> String {
    let file = path
        .file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .unwrap_or_default();
    match path.parent().and_then(Path::file_name) {
        Some(folder) => format!("{}/{file}", folder.to_string_lossy()),
        None => file,
    }
}

fn report_error(message: &str) {
    // One line per error: cargo shows each, and fails the build after the script.
    println!("cargo::error={}", message.replace('\n', " "));
}

fn fail(message: String) -> BuildError {
    report_error(&message);
    BuildError {
        messages: vec![message],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn files_are_named_under_their_folder() {
        assert_eq!(
            display_name(Path::new("/abs/ws/robots/arm.yaml")),
            "robots/arm.yaml"
        );
        assert_eq!(display_name(Path::new("arm.yaml")), "arm.yaml");
    }

    #[test]
    fn a_declaration_includes_the_module_from_out_dir() {
        let module = Module {
            name: "arm".into(),
            type_name: "Arm".into(),
            source: "robots/arm.yaml".into(),
            file: PathBuf::from("out/arm.rs"),
            dof: 2,
            origin: "modified",
            description: "a \"quoted\" arm".into(),
        };
        let text = module.declaration();
        assert!(text.contains("pub mod arm { include!(concat!(env!(\"OUT_DIR\"), \"/arm.rs\")); }"));
        assert!(text.contains(r#"a \"quoted\" arm"#), "{text}");
    }
}
