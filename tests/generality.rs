//! The symbolic derivation holds for any serial chain, not just the bundled
//! robots: random robots (both conventions, revolute and prismatic joints,
//! general twists, off-axis centres of mass, non-diagonal inertias, tool
//! frames) are derived, their graphs evaluated, and every output compared
//! with the numeric reference.

use nalgebra::{DMatrix, DVector};
use projdyn_codegen::derive::{derive, dh::chain_from_dh};
use projdyn_codegen::reference;
use projdyn_tests::chains::random_robot;
use projdyn_tests::{relative_error, Rng};

fn check(seed: u64, n: usize) {
    let robot = random_robot(seed, n);
    let derivation = derive(&chain_from_dh(&robot));
    let out = &derivation.outputs;
    let mut rng = Rng::new(seed ^ 0xabcdef);
    for state in 0..20 {
        let q = DVector::from_fn(n, |_, _| rng.uniform(-3.0, 3.0));
        let qd = DVector::from_fn(n, |_, _| rng.uniform(-2.0, 2.0));
        let qdd = DVector::from_fn(n, |_, _| rng.uniform(-2.0, 2.0));
        let symbols: Vec<f64> = q
            .iter()
            .chain(qd.iter())
            .chain(qdd.iter())
            .copied()
            .collect();
        let values = derivation.graph.evaluate(&symbols);
        let at = |ids: &[projdyn_codegen::graph::Id]| {
            ids.iter()
                .map(|id| values[id.index()])
                .collect::<Vec<f64>>()
        };
        let row_major = |m: &DMatrix<f64>| m.transpose().as_slice().to_vec();
        let fk = reference::forward_kinematics(&robot, &q);
        let tau = reference::inverse_dynamics(&robot, &q, &qd, &qdd, true);
        let cases: [(&str, Vec<f64>, Vec<f64>); 7] = [
            (
                "forward_kinematics",
                at(&out.forward_kinematics.concat()),
                fk.transpose().as_slice().to_vec(),
            ),
            (
                "jacobian",
                at(&out.jacobian.concat()),
                reference::jacobian(&robot, &q).as_slice().to_vec(),
            ),
            (
                "jacobian_dot_qd",
                at(&out.jacobian_dot_qd),
                reference::jacobian_dot_qd(&robot, &q, &qd)
                    .as_slice()
                    .to_vec(),
            ),
            (
                "mass_matrix",
                at(&out.mass_matrix.concat()),
                row_major(&reference::mass_matrix(&robot, &q)),
            ),
            (
                "coriolis",
                at(&out.coriolis),
                reference::coriolis(&robot, &q, &qd).as_slice().to_vec(),
            ),
            (
                "gravity",
                at(&out.gravity),
                reference::gravity(&robot, &q).as_slice().to_vec(),
            ),
            (
                "inverse_dynamics",
                at(&out.inverse_dynamics),
                tau.as_slice().to_vec(),
            ),
        ];
        for (function, got, want) in cases {
            let (error, entry) = relative_error(&got, &want);
            assert!(
                error < 1e-10,
                "random robot seed {seed} ({n} joints, {:?}): {function}: state {state}: entry {entry} off by {error:.2e}\n got  {got:?}\n want {want:?}",
                robot.convention
            );
        }
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig { cases: 96, failure_persistence: None, ..Default::default() })]
    #[test]
    fn random_chains_agree_with_the_reference(seed in proptest::prelude::any::<u64>(), n in 1usize..=7) {
        check(seed, n);
    }
}

#[test]
fn a_twelve_joint_chain_agrees_with_the_reference() {
    check(12, 12);
}
