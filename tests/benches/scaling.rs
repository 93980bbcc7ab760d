//! How generation scales with the joint count, on random general serial
//! chains (both conventions, prismatic joints, general twists, non-diagonal
//! inertias, tool frames), and how long rustc takes over the generated code.
//!
//! Run: `cargo bench -p projdyn-tests --bench scaling`. Each chain is
//! generated in a child process of this binary, so its peak memory (the
//! kernel's VmHWM) is its own. The compile times build a scratch crate under
//! `target/compile-time/` holding one generated module, in release.
//! `-- --chains` builds the chains of 2 to 12 joints so, one crate each, for
//! `tests/benches/code_size.py --chains` (their machine code's sizes).

// A benchmark without the harness; a failed set-up should stop it.
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used)]

use projdyn_codegen::chain::{Actuator, Chain};
use projdyn_codegen::generate_chain;
use projdyn_codegen::parse::dh::chain_from_dh;
use projdyn_tests::chains::random_robot;
use projdyn_tests::workspace;
use std::process::Command;
use std::time::Instant;

const FUNCTIONS: [&str; 7] = [
    "forward_kinematics",
    "jacobian",
    "jacobian_dot_qd",
    "mass_matrix",
    "coriolis",
    "gravity",
    "inverse_dynamics",
];

/// The chain of `n` joints every run uses: rigid bodies, as in every run
/// before actuators existed.
fn chain(n: usize) -> Chain {
    let mut robot = random_robot(0x5ca1e + n as u64, n);
    for joint in &mut robot.joints {
        joint.actuator = Actuator::default();
    }
    chain_from_dh(&robot, "random.yaml")
}

/// Peak resident memory of this process so far (KiB), from /proc.
fn peak_kib() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1)?.parse().ok())
        })
        .unwrap_or(0)
}

/// Child mode: generate one chain, print `n seconds peak_kib source_bytes ops...`.
fn one(n: usize) {
    let robot = chain(n);
    let start = Instant::now();
    let generated = generate_chain(robot).unwrap();
    let seconds = start.elapsed().as_secs_f64();
    let ops: Vec<String> = FUNCTIONS
        .iter()
        .map(|f| {
            generated
                .counts
                .iter()
                .find(|(name, _)| name == f)
                .map_or(0, |(_, c)| c.total())
                .to_string()
        })
        .collect();
    println!(
        "{n} {seconds} {} {} {}",
        peak_kib(),
        generated.source.len(),
        ops.join(" ")
    );
}

/// Least-squares slope of log(y) against log(n): the exponent of the growth.
fn exponent(points: &[(f64, f64)]) -> f64 {
    let logs: Vec<(f64, f64)> = points
        .iter()
        .filter(|(_, y)| *y > 0.0)
        .map(|(x, y)| (x.ln(), y.ln()))
        .collect();
    let k = logs.len() as f64;
    let (mx, my) = (
        logs.iter().map(|p| p.0).sum::<f64>() / k,
        logs.iter().map(|p| p.1).sum::<f64>() / k,
    );
    let cov: f64 = logs.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    let var: f64 = logs.iter().map(|(x, _)| (x - mx).powi(2)).sum();
    cov / var
}

fn scaling() {
    let me = std::env::current_exe().unwrap();
    println!("| n | generation | peak memory | source | FK | J | Jd qd | M | b | g | ID |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    let mut rows: Vec<Vec<f64>> = vec![];
    for n in (2..=16).step_by(2) {
        let out = Command::new(&me)
            .args(["--one", &n.to_string()])
            .output()
            .unwrap();
        let line = String::from_utf8_lossy(&out.stdout);
        let v: Vec<f64> = line
            .split_whitespace()
            .map(|x| x.parse().unwrap())
            .collect();
        println!(
            "| {n} | {:.3} s | {:.0} MiB | {:.0} KiB | {} |",
            v[1],
            v[2] / 1024.0,
            v[3] / 1024.0,
            v[4..]
                .iter()
                .map(|x| format!("{x:.0}"))
                .collect::<Vec<_>>()
                .join(" | ")
        );
        rows.push(v);
    }
    let fit = |column: usize| exponent(&rows.iter().map(|r| (r[0], r[column])).collect::<Vec<_>>());
    println!();
    println!("fitted growth (least squares of log y on log n, n = 2..16):");
    println!(
        "  generation time n^{:.2}, peak memory n^{:.2}, source n^{:.2}",
        fit(1),
        fit(2),
        fit(3)
    );
    for (i, f) in FUNCTIONS.iter().enumerate() {
        println!("  {f:18} ops n^{:.2}", fit(4 + i));
    }
}

/// The scratch crate `label` under `target/compile-time/` holding one
/// generated module, `arm`, and the command that builds it in release.
fn scratch_crate(label: &str, source: &str, lib: &str) -> (std::path::PathBuf, Command) {
    let root = workspace();
    let dir = root.join("target/compile-time").join(label);
    std::fs::create_dir_all(dir.join("src")).unwrap();
    let manifest = format!(
        "[package]\nname = \"compile-time-{label}\"\nversion = \"0.0.0\"\nedition = \"2021\"\npublish = false\n\n[workspace]\n\n[dependencies]\nnalgebra = \"0.33\"\nprojdyn = {{ path = {:?} }}\n",
        root.join("runtime").display().to_string()
    );
    std::fs::write(dir.join("Cargo.toml"), manifest).unwrap();
    std::fs::write(dir.join("src/arm.rs"), source).unwrap();
    std::fs::write(dir.join("src/lib.rs"), lib).unwrap();
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut build = Command::new(cargo);
    build
        .args(["build", "--release", "--quiet", "--offline"])
        .env("CARGO_TARGET_DIR", root.join("target/compile-time/target"))
        .current_dir(&dir);
    (dir, build)
}

const SCRATCH_LIB: &str =
    "//! One generated module.\n#![allow(missing_docs)]\npub mod arm {\n    include!(\"arm.rs\");\n}\n";

/// What follows [`SCRATCH_LIB`] for `--chains`: the address of each
/// `#[inline]` form (batch and `f32`) taken, so that the crate compiles them as a caller would and
/// `code_size.py --chains` finds them in its rlib. The taking function is
/// `#[inline(never)]`: short and without calls, rustc would otherwise make
/// it inlinable across crates and compile it, and so the forms, nowhere.
const TAKES_INLINE_FORMS: &str = "\n#[inline(never)]\npub fn inline_forms() {\n    use std::hint::black_box;\n    black_box(arm::inverse_dynamics_batch as fn(_, _, _, _) -> _);\n    black_box(arm::forward_dynamics_batch as fn(_, _, _, _) -> _);\n    black_box(arm::dynamics_batch as fn(_, _, _) -> _);\n    black_box(arm::inverse_dynamics_f32 as fn(_, _, _) -> _);\n    black_box(arm::forward_dynamics_f32 as fn(_, _, _) -> _);\n}\n";

/// Release build time of a crate holding one generated module (seconds),
/// measured on a rebuild of that crate alone, its dependencies already built;
/// as a crate that calls no batch or `f32` form (those are compiled where
/// they are called).
fn compile_time(label: &str, source: &str) -> f64 {
    let (dir, mut build) = scratch_crate(label, source, SCRATCH_LIB);
    let mut run = || assert!(build.status().unwrap().success(), "building {label} failed");
    run(); // dependencies
    std::fs::write(dir.join("src/lib.rs"), format!("{SCRATCH_LIB}// rebuild\n")).unwrap();
    let start = Instant::now();
    run();
    start.elapsed().as_secs_f64()
}

/// The chains of 2 to 12 joints, each built in release in its scratch
/// crate `chain_<n>` for `tests/benches/code_size.py --chains`, which
/// reads each function's machine code from the rlibs.
fn scratch_chains() {
    for n in 2..=12 {
        let source = generate_chain(chain(n)).unwrap().source;
        let label = format!("chain_{n}");
        let (_, mut build) = scratch_crate(
            &label,
            &source,
            &format!("{SCRATCH_LIB}{TAKES_INLINE_FORMS}"),
        );
        assert!(build.status().unwrap().success(), "building {label} failed");
        println!("{label}");
    }
}

fn compile_times() {
    let panda = projdyn_codegen::generate_file(
        &workspace().join("robots/panda.yaml"),
        "robots/panda.yaml",
        &Default::default(),
    )
    .unwrap();
    let twelve = generate_chain(chain(12)).unwrap();
    println!();
    println!("| module | source | release compile |");
    println!("|---|---|---|");
    for (label, source) in [("panda_7", &panda.source), ("random_12", &twelve.source)] {
        let seconds = compile_time(label, source);
        println!(
            "| {label} | {:.0} KiB | {seconds:.1} s |",
            source.len() as f64 / 1024.0
        );
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if let Some(i) = args.iter().position(|a| a == "--one") {
        return one(args[i + 1].parse().unwrap());
    }
    if args.iter().any(|a| a == "--chains") {
        return scratch_chains();
    }
    scaling();
    compile_times();
}
