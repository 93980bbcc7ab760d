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

/// The operation counts of the derivatives on random DH chains of 2 to 12
/// joints (the same seed each length): forward mode is one pass per joint
/// coordinate, each at most as long as inverse dynamics, so d tau grows as
/// n times inverse dynamics; the derivatives of forward dynamics add M^-1
/// and, at run time, the 4 n^3 operations of -M^-1 d tau.
/// `cargo test -p projdyn-tests --test main growth -- --nocapture` prints
/// the table in BENCHMARKS.md.
#[ignore = "slow tier: cargo test --workspace -- --ignored"]
#[test]
fn derivative_operations_grow_no_faster_than_their_algorithms() {
    use projdyn_codegen::{derive::derive, emit::module_source};
    use projdyn_tests::chains::random_dh_chain;
    let functions = [
        "inverse_dynamics",
        "mass_matrix_inverse",
        "forward_dynamics",
        "inverse_dynamics_derivatives",
        "forward_dynamics_derivatives",
    ];
    println!("| joints | {} |", functions.join(" | "));
    let mut totals = Vec::new();
    for n in 2..=12 {
        let chain = random_dh_chain(7, n);
        let (_, counts) = module_source(&chain, &derive(&chain)).unwrap();
        let row: Vec<usize> = functions
            .iter()
            .map(|f| counts.iter().find(|(name, _)| name == f).unwrap().1.total())
            .collect();
        let cells: Vec<String> = row.iter().map(ToString::to_string).collect();
        println!("| {n} | {} |", cells.join(" | "));
        totals.push(row);
    }
    for (i, row) in totals.iter().enumerate() {
        let n = i + 2;
        let [id, m_inverse, fd, dtau, dqdd] = [row[0], row[1], row[2], row[3], row[4]];
        // Forward mode: 2n passes, none longer than inverse dynamics.
        assert!(dtau <= 2 * n * id, "{n} joints: d tau {dtau} > 2n x {id}");
        // One closed form (d tau at qdd = forward dynamics, and M^-1; the
        // products -M^-1 d tau follow at run time) costs less than its
        // parts as separate functions: forward dynamics, M^-1 and d tau.
        let composed = fd + m_inverse + dtau;
        assert!(dqdd < composed, "{n} joints: d qdd {dqdd} >= {composed}");
    }
}
