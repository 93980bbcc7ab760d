//! The documented limits hold: a chain of `MAX_JOINTS` joints of the most
//! general form generates code that rustc compiles (its long bodies cut into
//! blocks) and that computes what the reference computes; one joint more is
//! refused with a message. Robots named like the module's own items
//! (`self_`, `f`, `d_o_f`, `mul_add`) compile beside it.

use projdyn_codegen::chain::MAX_JOINTS;
use projdyn_codegen::{generate_chain, reference};
use projdyn_tests::chains::random_chain;
use projdyn_tests::workspace;
use std::process::Command;

/// The state the compiled program evaluates, and the reference uses.
fn state(i: usize) -> (f64, f64, f64) {
    let x = i as f64;
    ((0.37 * x).sin(), (0.21 * x).cos(), (0.13 * x + 1.0).sin())
}

#[ignore = "slow tier: cargo test --workspace -- --ignored"]
#[test]
fn a_chain_of_the_most_joints_compiles_and_agrees_with_the_reference() {
    let chain = random_chain(0x3a7, MAX_JOINTS);
    let generated = generate_chain(chain.clone()).unwrap();
    let root = workspace().join("target/max-joints");
    let src = root.join("src");
    std::fs::create_dir_all(&src).unwrap();
    let runtime = workspace().join("runtime");
    let manifest = format!(
        "[package]\nname = \"max-joints\"\nversion = \"0.0.0\"\nedition = \"2021\"\npublish = false\n\n\
         [dependencies]\nprojdyn = {{ path = {:?} }}\n\n[workspace]\n",
        runtime.display().to_string()
    );
    std::fs::write(root.join("Cargo.toml"), manifest).unwrap();
    std::fs::copy(workspace().join("Cargo.lock"), root.join("Cargo.lock")).unwrap();
    std::fs::write(src.join("big.rs"), &generated.source).unwrap();
    // Names whose struct would collide with the module's own items or Rust's.
    let mut colliding = String::new();
    for name in ["self_", "f", "d_o_f", "mul_add"] {
        let mut small = random_chain(7, 2);
        small.name = name.to_string();
        let module = generate_chain(small).unwrap();
        std::fs::write(src.join(format!("{name}.rs")), &module.source).unwrap();
        colliding.push_str(&format!(
            "#[allow(dead_code)] mod {name} {{ include!(\"{name}.rs\"); }}\n"
        ));
    }
    let main = format!(
        "{colliding}mod big {{ include!(\"big.rs\"); }}\n\
         fn main() {{\n\
             type V = projdyn::nalgebra::SVector<f64, {MAX_JOINTS}>;\n\
             let q = V::from_fn(|i, _| (0.37 * i as f64).sin());\n\
             let qd = V::from_fn(|i, _| (0.21 * i as f64).cos());\n\
             let qdd = V::from_fn(|i, _| (0.13 * i as f64 + 1.0).sin());\n\
             for x in big::inverse_dynamics(&q, &qd, &qdd).iter() {{ println!(\"{{x:e}}\"); }}\n\
             for x in big::mass_matrix(&q).iter() {{ println!(\"{{x:e}}\"); }}\n\
         }}\n"
    );
    std::fs::write(src.join("main.rs"), main).unwrap();
    let output = Command::new(env!("CARGO"))
        .args(["run", "--quiet", "--offline"])
        .current_dir(&root)
        .env("CARGO_TARGET_DIR", root.join("target"))
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "the {MAX_JOINTS}-joint module does not build or run:\n{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let values: Vec<f64> = String::from_utf8_lossy(&output.stdout)
        .lines()
        .map(|l| l.parse().unwrap())
        .collect();
    let n = MAX_JOINTS;
    let q = nalgebra::DVector::from_fn(n, |i, _| state(i).0);
    let qd = nalgebra::DVector::from_fn(n, |i, _| state(i).1);
    let qdd = nalgebra::DVector::from_fn(n, |i, _| state(i).2);
    let tau = reference::inverse_dynamics(&chain, &q, &qd, &qdd);
    let m = reference::mass_matrix(&chain, &q);
    let want: Vec<f64> = tau.iter().chain(m.iter()).copied().collect();
    assert_eq!(values.len(), want.len());
    let (error, entry) = projdyn_tests::relative_error(&values, &want);
    assert!(error < 1e-9, "entry {entry} differs by {error:e}");
}

#[test]
fn one_joint_more_than_the_most_is_refused() {
    let mut yaml = String::from("name: long\nconvention: modified\njoints:\n");
    for i in 0..=MAX_JOINTS {
        yaml.push_str(&format!(
            "  - {{name: j{i}, type: revolute, a: 0.1, alpha: 0, d: 0, theta: 0, link: {{mass: 1, com: [0, 0, 0], inertia: [0.01, 0.01, 0.01, 0, 0, 0]}}}}\n"
        ));
    }
    let error = projdyn_codegen::parse::parse_robot(&yaml, "long.yaml").unwrap_err();
    assert_eq!(
        error.to_string(),
        format!("long.yaml: joints: has {} joints; projdyn generates chains of at most {MAX_JOINTS} joints (beyond that the generated code grows too large to compile and call at control rates)", MAX_JOINTS + 1)
    );
}
