//! With the `chain-12` feature (benchmarks only), generates
//! `benches/chain_12.yaml` into `OUT_DIR`, so that the `loaded` benchmark
//! compares a 12-joint chain's generated module with the same file loaded
//! at run time. With the `columns` feature (benchmarks only), generates the
//! Panda and the PUMA 560 with their derivatives and regressors in the per-coordinate
//! columns generated modules had before the lanes (`derive::Stages::lanes`
//! and `regressor_lanes` off), so the benchmark times both forms in one run. Without either,
//! nothing: no build of the library or its tests pays for the emitter.

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    #[cfg(feature = "chain-12")]
    {
        let manifest =
            std::path::PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").unwrap_or_default());
        let file = manifest.join("benches/chain_12.yaml");
        if projdyn_codegen::build::generate_files(&[file]).is_err() {
            // The bad file has been reported to cargo (`cargo::error=`).
            std::process::exit(1);
        }
    }
    #[cfg(feature = "columns")]
    columns();
}

/// `robots/{panda,puma560}.yaml` as `{name}_columns.rs` in `OUT_DIR`, the
/// derivatives and regressors in columns.
#[cfg(feature = "columns")]
fn columns() {
    use projdyn_codegen::derive::{derive_only, Stages};
    let manifest =
        std::path::PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").unwrap_or_default());
    let out = std::path::PathBuf::from(std::env::var("OUT_DIR").unwrap_or_default());
    for name in ["panda", "puma560"] {
        let file = manifest.join(format!("../robots/{name}.yaml"));
        println!("cargo:rerun-if-changed={}", file.display());
        let written = projdyn_codegen::parse::load_chain(&file, name, None)
            .map_err(|e| e.to_string())
            .and_then(|loaded| {
                let stages = Stages {
                    lanes: false,
                    regressor_lanes: false,
                    ..Stages::ALL
                };
                let derivation = derive_only(&loaded.chain, stages);
                projdyn_codegen::emit::module_source(&loaded.chain, &derivation)
                    .map_err(|e| e.to_string())
            })
            .and_then(|(source, _)| {
                std::fs::write(out.join(format!("{name}_columns.rs")), source)
                    .map_err(|e| e.to_string())
            });
        if let Err(message) = written {
            println!("cargo::error={name}: {message}");
            std::process::exit(1);
        }
    }
}
