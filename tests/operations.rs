//! Operation counts of the generated code (the targets of BENCHMARKS.md, deterministic,
//! so asserted here; the timings live in the benchmarks).

use projdyn_codegen::{generate_file, Options};
use projdyn_tests::workspace;

/// Total operations of each function of a bundled robot.
fn operations(file: &str, function: &str) -> usize {
    let generated = generate_file(&workspace().join(file), file, &Options::default()).unwrap();
    generated
        .counts
        .iter()
        .find(|(name, _)| *name == function)
        .map(|(_, c)| c.total())
        .unwrap()
}

#[test]
fn puma560_mass_matrix_and_gravity_take_at_most_600_operations() {
    // SymPy's Jacobian-method M + g after cse: 1,395.
    let total = operations("robots/puma560.yaml", "mass_matrix")
        + operations("robots/puma560.yaml", "gravity");
    assert!(total <= 600, "{total}");
}

#[test]
fn planar_6r_inverse_dynamics_takes_at_most_symoros_346_operations() {
    let total = operations("robots/planar_6r.yaml", "inverse_dynamics");
    assert!(total <= 346, "{total}");
}

#[test]
fn puma560_inverse_dynamics_takes_at_most_450_operations() {
    // The Robotics Toolbox's symbolic Newton-Euler after CSE: 866.
    let total = operations("robots/puma560.yaml", "inverse_dynamics");
    assert!(total <= 450, "{total}");
}

#[test]
fn the_combined_functions_share_their_subexpressions() {
    for file in [
        "robots/panda.yaml",
        "robots/puma560.yaml",
        "robots/phantom_omni.yaml",
    ] {
        let separate = ["mass_matrix", "coriolis", "gravity"]
            .map(|f| operations(file, f))
            .iter()
            .sum::<usize>();
        assert!(operations(file, "dynamics") < separate, "{file}: dynamics");
        let separate = ["forward_kinematics", "jacobian", "jacobian_dot_qd"]
            .map(|f| operations(file, f))
            .iter()
            .sum::<usize>();
        assert!(
            operations(file, "kinematics") < separate,
            "{file}: kinematics"
        );
    }
}
