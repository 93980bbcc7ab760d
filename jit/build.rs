//! With the `chain-12` feature (benchmarks only), generates
//! `benches/chain_12.yaml` into `OUT_DIR`, so that the `loaded` benchmark
//! compares a 12-joint chain's generated module with the same file loaded
//! at run time. Without it, nothing: no build of the library or its tests
//! pays for a 12-joint module or for the emitter.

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
}
