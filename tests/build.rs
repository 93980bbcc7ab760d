//! Generates the test fixtures of `fixtures/` (robots the tests need that
//! no user should compile: the Panda a second time, read from its URDF)
//! into `OUT_DIR`, with the index `fixtures.rs` that `src/lib.rs` includes.

use projdyn_codegen::build::generate_dir;
use projdyn_codegen::write_atomically;
use std::path::PathBuf;

fn main() {
    let manifest = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").unwrap_or_default());
    let Ok(modules) = generate_dir(manifest.join("fixtures")) else {
        std::process::exit(1);
    };
    let out_dir = PathBuf::from(std::env::var("OUT_DIR").unwrap_or_default());
    let index: String = modules.iter().map(|m| m.declaration()).collect();
    let path = out_dir.join("fixtures.rs");
    if let Err(e) = write_atomically(&path, index) {
        println!("cargo::error={}: {e}", path.display());
        std::process::exit(1);
    }
}
