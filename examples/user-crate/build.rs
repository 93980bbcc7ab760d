//! Generates every robot in `robots/` into OUT_DIR (one module each).

fn main() {
    if projdyn_codegen::build::generate_dir("robots").is_err() {
        // Each bad file has been reported to cargo already.
        std::process::exit(1);
    }
}
