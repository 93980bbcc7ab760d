//! Regenerates every `robots/*.yaml` into `OUT_DIR` and writes the index
//! `robots.rs` that `src/lib.rs` includes: one module per robot, plus the
//! `for_each_robot!` macro the tests use to cover every robot.

use projdyn_codegen::{generate_file, write_atomically, Options};
use std::fmt::Write;
use std::path::{Path, PathBuf};

fn main() {
    if let Err(message) = run() {
        eprintln!("error: {message}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), String> {
    let manifest = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").map_err(|e| e.to_string())?);
    let out_dir = PathBuf::from(std::env::var("OUT_DIR").map_err(|e| e.to_string())?);
    let workspace = manifest.parent().ok_or("generated/ has no parent folder")?;
    let robots_dir = workspace.join("robots");
    println!("cargo:rerun-if-changed={}", robots_dir.display());
    let mut files: Vec<PathBuf> = std::fs::read_dir(&robots_dir)
        .map_err(|e| format!("{}: {e}", robots_dir.display()))?
        .filter_map(|entry| entry.ok().map(|e| e.path()))
        .filter(|path| {
            path.extension()
                .is_some_and(|ext| ext == "yaml" || ext == "yml")
        })
        .collect();
    files.sort();
    let mut index = String::new();
    let mut entries = String::new();
    let mut seen: Vec<(String, String)> = Vec::new();
    for path in &files {
        let display = relative(path, workspace);
        let generated =
            generate_file(path, &display, &Options::default()).map_err(|e| e.to_string())?;
        for input in &generated.inputs {
            println!("cargo:rerun-if-changed={}", input.display());
        }
        for warning in &generated.warnings {
            println!("cargo:warning={warning}");
        }
        let name = generated.chain.name.clone();
        if let Some((_, other)) = seen.iter().find(|(n, _)| *n == name) {
            return Err(format!(
                "{display}: name: robot name `{name}` is already used by {other}"
            ));
        }
        seen.push((name.clone(), display.clone()));
        let file = out_dir.join(format!("{name}.rs"));
        write_atomically(&file, &generated.source)
            .map_err(|e| format!("{}: {e}", file.display()))?;
        // `{:?}` writes a Rust string literal, escaping whatever the description holds.
        let doc = format!(
            "`{name}` ({}, {} DOF) from `{display}`: {}",
            generated.chain.origin.name(),
            generated.chain.dof(),
            generated.chain.description
        );
        let _ = writeln!(
            index,
            "#[doc = {doc:?}]\npub mod {name} {{ include!(concat!(env!(\"OUT_DIR\"), \"/{name}.rs\")); }}"
        );
        let _ = writeln!(
            entries,
            "        $callback!({name}, {}, {display:?});",
            projdyn_codegen::emit::names::type_name(&name)
        );
    }
    let names: Vec<String> = seen.iter().map(|(n, _)| format!("\"{n}\"")).collect();
    let _ = writeln!(
        index,
        "/// The name of every generated robot, in file order.\npub const ROBOTS: &[&str] = &[{}];",
        names.join(", ")
    );
    let _ = writeln!(
        index,
        "/// Calls `$callback!(module, Type, \"robots/file.yaml\")` once per generated robot.\n#[macro_export]\nmacro_rules! for_each_robot {{\n    ($callback:ident) => {{\n{entries}    }};\n}}"
    );
    write_atomically(&out_dir.join("robots.rs"), &index).map_err(|e| e.to_string())
}

/// `path` relative to the workspace, with `/`, for messages and docs.
fn relative(path: &Path, workspace: &Path) -> String {
    path.strip_prefix(workspace)
        .unwrap_or(path)
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect::<Vec<_>>()
        .join("/")
}
