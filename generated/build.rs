//! Regenerates every robot file of `robots/` into `OUT_DIR` through the
//! codegen's build-script API, and writes the index (`projdyn_codegen::build::INDEX_FILE`) that
//! `src/lib.rs` includes: one module per robot, the `ROBOTS` list, and the
//! `for_each_robot!` macro the tests use to cover every robot.

use projdyn_codegen::build::{generate_dir, Module};
use projdyn_codegen::write_atomically;
use std::fmt::Write;
use std::path::PathBuf;

fn main() {
    let manifest = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").unwrap_or_default());
    let Ok(modules) = generate_dir(manifest.join("../robots")) else {
        // Every bad file has been reported to cargo (`cargo::error=`).
        std::process::exit(1);
    };
    let out_dir = PathBuf::from(std::env::var("OUT_DIR").unwrap_or_default());
    let index = out_dir.join(projdyn_codegen::build::INDEX_FILE);
    if let Err(e) = write_atomically(&index, index_source(&modules)) {
        println!("cargo::error={}: {e}", index.display());
        std::process::exit(1);
    }
}

/// The modules, their names, and the macro that visits each.
fn index_source(modules: &[Module]) -> String {
    let mut index: String = modules.iter().map(Module::declaration).collect();
    let names: Vec<String> = modules.iter().map(|m| format!("\"{}\"", m.name)).collect();
    let _ = writeln!(
        index,
        "/// The name of every generated robot, in file order.\npub const ROBOTS: &[&str] = &[{}];",
        names.join(", ")
    );
    let dofs: Vec<String> = modules
        .iter()
        .map(|m| format!("(\"{}\", {})", m.name, m.dof))
        .collect();
    let _ = writeln!(
        index,
        "/// Each generated robot's name and joint count, in file order.\npub const ROBOT_DOFS: &[(&str, usize)] = &[{}];",
        dofs.join(", ")
    );
    // Absolute: a controller's model rebuilt from a bundled robot's file
    // (other parameters, projdyn-scenario) finds it from any folder.
    let manifest = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let root = manifest.parent().unwrap_or(manifest);
    let files: Vec<String> = modules
        .iter()
        .map(|m| {
            format!(
                "({:?}, {:?})",
                m.name,
                root.join(&m.source).display().to_string()
            )
        })
        .collect();
    let _ = writeln!(
        index,
        "/// Each generated robot's name and its robot file, an absolute path on the machine that built it.\npub const ROBOT_FILES: &[(&str, &str)] = &[{}];",
        files.join(", ")
    );
    let entries: String = modules
        .iter()
        .map(|m| {
            format!(
                "        $callback!({}, {}, {:?});\n",
                m.name, m.type_name, m.source
            )
        })
        .collect();
    let _ = writeln!(
        index,
        "/// Calls `$callback!(module, Type, \"robots/file.yaml\")` once per generated robot.\n#[macro_export]\nmacro_rules! for_each_robot {{\n    ($callback:ident) => {{\n{entries}    }};\n}}"
    );
    index
}
