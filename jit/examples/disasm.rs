//! Prints a loaded robot's function's machine code:
//! `PROJDYN_JIT_DISASM=gravity cargo run --release -p projdyn-jit --example disasm -- robots/panda.yaml`.

// A failed set-up is a failed run.
#![allow(clippy::unwrap_used, missing_docs)]

fn main() {
    let file = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "robots/panda.yaml".into());
    let options = projdyn_jit::LoadOptions {
        batches: true,
        ..Default::default()
    };
    let robot = projdyn_jit::Robot::load(file.as_ref(), &file, &options).unwrap();
    let compilation = robot.compilation();
    for (function, lowered, size) in &compilation.functions {
        println!("{}: {lowered:?}, {size} bytes", function.name());
    }
    for (function, lowered, size) in &compilation.batches {
        println!("{}_batch: {lowered:?}, {size} bytes", function.name());
    }
}
