//! The loaded robot against the generated module of the same file: every
//! bundled robot, every function, 1,000 random states, to 1e-13 relative
//! (same graph, same arithmetic: the differences come only from fused
//! multiply-adds and the last bits of the sines). And the loaded path on
//! random chains (both DH conventions, prismatic joints, general placements
//! as URDF gives them) against the numeric reference; the batch forms
//! against the functions state by state, bit for bit.

// A failed set-up is a failed test.
#![allow(clippy::unwrap_used, clippy::panic)]

use nalgebra::{DVector, SMatrix, SVector};
use projdyn::parameters::LinearInParameters;
use projdyn::payload::CarriesPayload;
use projdyn_codegen::reference;
use projdyn_jit::{Function, LoadOptions, Robot};
use projdyn_tests::chains::{random_chain, random_dh_chain};
use projdyn_tests::{workspace, Rng};

fn columns<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> Vec<f64> {
    m.as_slice().to_vec()
}

/// The generated function's result, laid out as `Function::parts` says.
fn generated<M, const N: usize, const P: usize, const B: usize>(
    model: &M,
    function: Function,
    [q, qd, qdd, tau]: [&SVector<f64, N>; 4],
) -> Vec<f64>
where
    M: LinearInParameters<N, P, B> + CarriesPayload<N>,
{
    let pose = |m: nalgebra::Matrix4<f64>| m.transpose().as_slice().to_vec();
    match function {
        Function::ForwardKinematics => pose(model.forward_kinematics(q)),
        Function::Jacobian => columns(&model.jacobian(q)),
        Function::JacobianDotQd => columns(&model.jacobian_dot_qd(q, qd)),
        Function::MassMatrix => columns(&model.mass_matrix(q)),
        Function::Coriolis => columns(&model.coriolis(q, qd)),
        Function::Gravity => columns(&model.gravity(q)),
        Function::Friction => columns(&model.friction(qd)),
        Function::Dynamics => {
            let d = model.dynamics(q, qd);
            [
                columns(&d.mass_matrix),
                columns(&d.coriolis),
                columns(&d.gravity),
                columns(&d.friction),
            ]
            .concat()
        }
        Function::Kinematics => {
            let k = model.kinematics(q, qd);
            [
                pose(k.pose),
                columns(&k.jacobian),
                columns(&k.jacobian_dot_qd),
            ]
            .concat()
        }
        Function::InverseDynamics => columns(&model.inverse_dynamics(q, qd, qdd)),
        Function::MassMatrixInverse => columns(&model.mass_matrix_inverse(q)),
        Function::ForwardDynamics => columns(&model.forward_dynamics(q, qd, tau)),
        Function::JacobianDerivative => columns(&model.jacobian_derivative(q, qd)),
        Function::InverseDynamicsDerivatives => {
            let (a, b) = model.inverse_dynamics_derivatives(q, qd, qdd);
            [columns(&a), columns(&b)].concat()
        }
        Function::ForwardDynamicsDerivatives => {
            let (a, b, c) = model.forward_dynamics_derivatives(q, qd, tau);
            [columns(&a), columns(&b), columns(&c)].concat()
        }
        Function::Regressor => columns(&model.regressor(q, qd, qdd)),
        Function::BaseRegressor => columns(&model.base_regressor(q, qd, qdd)),
        Function::PayloadRegressor => columns(&model.payload_regressor(q, qd, qdd)),
        _ => unreachable!("a function the test does not know"),
    }
}

/// The largest difference relative to the larger entry of the result (floor 1e-300).
fn relative(a: &[f64], b: &[f64]) -> f64 {
    let scale = a.iter().chain(b).fold(1e-300f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

fn check<M, const N: usize, const P: usize, const B: usize>(model: M, file: &str)
where
    M: LinearInParameters<N, P, B> + CarriesPayload<N>,
{
    let robot = Robot::load(&workspace().join(file), file, &LoadOptions::default()).unwrap();
    assert_eq!(robot.dof(), N);
    assert_eq!(
        robot.standard_parameters(),
        &model.standard_parameters()[..]
    );
    assert_eq!(robot.base_parameters(), &model.base_parameters()[..]);
    assert_eq!(robot.effort_limits(), model.effort_limits().to_vec());
    let chain = robot.chain().clone();
    let mut rng = Rng::new(0x11_7e57);
    for state in 0..1000 {
        let q: SVector<f64, N> = rng.joint_vector(&chain, 1.0);
        let qd: SVector<f64, N> = rng.joint_vector(&chain, 0.7);
        let qdd: SVector<f64, N> = rng.joint_vector(&chain, 1.5);
        let tau = model.inverse_dynamics(&q, &qd, &qdd);
        for function in Function::ALL {
            let want = generated(&model, function, [&q, &qd, &qdd, &tau]);
            let arguments: Vec<&[f64]> = function
                .arguments()
                .iter()
                .map(|a| match *a {
                    "q" => q.as_slice(),
                    "qd" => qd.as_slice(),
                    "qdd" => qdd.as_slice(),
                    _ => tau.as_slice(),
                })
                .collect();
            let mut got = vec![0.0; robot.output_len(function)];
            robot.evaluate(function, &arguments, &mut got).unwrap();
            // Through M^-1 rounding grows with cond(M), as between the
            // generated module's own two CPU paths.
            let bound = match function {
                Function::ForwardDynamics
                | Function::MassMatrixInverse
                | Function::ForwardDynamicsDerivatives => 1e-10,
                _ => 1e-13,
            };
            let error = relative(&got, &want);
            assert!(
                error <= bound,
                "{}: {}: state {state}: loaded and generated differ by {error:.1e}",
                model.name(),
                function.name()
            );
        }
    }
}

#[test]
fn every_bundled_robot_loads_to_the_functions_of_its_generated_module() {
    macro_rules! each {
        ($module:ident, $type:ident, $file:literal) => {
            check(projdyn_robots::$module::$type, $file);
        };
    }
    projdyn_robots::for_each_robot!(each);
}

fn check_chain(chain: projdyn_codegen::chain::Chain, seed: u64) {
    let n = chain.dof();
    let options = LoadOptions {
        batches: true,
        ..LoadOptions::default()
    };
    let robot = Robot::from_chain(chain.clone(), &options).unwrap();
    batch_equals_one_by_one(
        &robot,
        13,
        &format!("random chain seed {seed} ({n} joints)"),
    );
    let mut rng = Rng::new(seed ^ 0x5a5a);
    for state in 0..20 {
        let q = DVector::from_fn(n, |_, _| rng.uniform(-3.0, 3.0));
        let qd = DVector::from_fn(n, |_, _| rng.uniform(-2.0, 2.0));
        let qdd = DVector::from_fn(n, |_, _| rng.uniform(-2.0, 2.0));
        let tau = reference::inverse_dynamics(&chain, &q, &qd, &qdd);
        let at = |f: Function, args: &[&[f64]]| {
            let mut out = vec![0.0; robot.output_len(f)];
            robot.evaluate(f, args, &mut out).unwrap();
            out
        };
        let cases = [
            (
                "inverse_dynamics",
                at(
                    Function::InverseDynamics,
                    &[q.as_slice(), qd.as_slice(), qdd.as_slice()],
                ),
                tau.as_slice().to_vec(),
            ),
            (
                "forward_dynamics",
                at(
                    Function::ForwardDynamics,
                    &[q.as_slice(), qd.as_slice(), tau.as_slice()],
                ),
                qdd.as_slice().to_vec(),
            ),
            (
                "mass_matrix",
                at(Function::MassMatrix, &[q.as_slice()]),
                reference::mass_matrix(&chain, &q).as_slice().to_vec(),
            ),
            (
                "jacobian",
                at(Function::Jacobian, &[q.as_slice()]),
                reference::jacobian(&chain, &q).as_slice().to_vec(),
            ),
            (
                "forward_kinematics",
                at(Function::ForwardKinematics, &[q.as_slice()]),
                reference::forward_kinematics(&chain, &q)
                    .transpose()
                    .as_slice()
                    .to_vec(),
            ),
        ];
        for (name, got, want) in cases {
            let error = relative(&got, &want);
            assert!(
                error < 1e-8,
                "random chain seed {seed} ({n} joints): {name}: state {state}: {error:.1e}"
            );
        }
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig { cases: 24, failure_persistence: None, ..Default::default() })]
    #[test]
    fn random_dh_chains_load_and_agree_with_the_reference(seed in proptest::prelude::any::<u64>(), n in 1usize..=7) {
        check_chain(random_dh_chain(seed, n), seed);
    }

    #[test]
    fn random_general_chains_load_and_agree_with_the_reference(seed in proptest::prelude::any::<u64>(), n in 1usize..=7) {
        check_chain(random_chain(seed, n), seed);
    }
}

#[test]
fn wrong_shapes_are_errors_that_say_what_was_expected() {
    let file = "robots/planar_2r.yaml";
    let robot = Robot::load(&workspace().join(file), file, &LoadOptions::default()).unwrap();
    let mut out = [0.0; 2];
    let error = robot
        .evaluate(Function::Gravity, &[&[0.0; 3]], &mut out)
        .unwrap_err();
    assert_eq!(error.to_string(), "q has 3 entries; 2 expected");
    let error = robot
        .evaluate(Function::Gravity, &[&[0.0; 2]], &mut [0.0; 3])
        .unwrap_err();
    assert_eq!(error.to_string(), "out has 3 entries; 2 expected");
    let error = robot
        .evaluate(Function::InverseDynamics, &[&[0.0; 2]], &mut out)
        .unwrap_err();
    assert_eq!(
        error.to_string(),
        "inverse_dynamics takes 3 argument vectors, got 1"
    );
    let bad = Robot::load(
        &workspace().join("tests/bad_robots/indefinite_inertia.yaml"),
        "tests/bad_robots/indefinite_inertia.yaml",
        &LoadOptions::default(),
    )
    .unwrap_err();
    assert!(bad.to_string().starts_with("tests/bad_robots/indefinite_inertia.yaml: joint 2 (elbow): link.inertia: is not positive semi-definite"), "{bad}");
}

/// The compiled code takes its sines and cosines inline, two angles per
/// vector; an angle past `projdyn::trig::LIMIT`, or NaN, takes the
/// runtime's function instead (libm there). Both paths give the generated
/// module's values: every quadrant over many turns, the boundary itself,
/// huge and non-finite angles, one odd angle among ordinary ones.
#[test]
fn sines_and_cosines_agree_inline_and_past_the_limit() {
    use projdyn::RobotModel;
    let file = "robots/panda.yaml";
    let robot = Robot::load(&workspace().join(file), file, &LoadOptions::default()).unwrap();
    let loaded = robot.into_typed::<7>().unwrap();
    let generated = projdyn_robots::panda::Panda;
    let limit = projdyn::trig::LIMIT;
    let odd = [
        limit,
        -limit,
        limit * (1.0 + f64::EPSILON),
        3.0e5 + 0.25,
        -1.0e300,
        f64::INFINITY,
        f64::NAN,
    ];
    let mut rng = Rng::new(0x7_219);
    for case in 0..2000 {
        let mut q = SVector::<f64, 7>::from_fn(|_, _| rng.uniform(-60.0, 60.0));
        if case % 4 == 1 {
            q[case % 7] = odd[(case / 4) % odd.len()];
        }
        let (a, b) = (
            loaded.forward_kinematics(&q),
            generated.forward_kinematics(&q),
        );
        for (x, y) in a.iter().zip(b.iter()) {
            let same = (x.is_nan() && y.is_nan()) || (x - y).abs() <= 1e-13 * y.abs().max(1.0);
            assert!(same, "q = {q:?}: {x} against {y}");
        }
    }
}

/// The batch forms (four states a call, one a lane) against the function
/// one state at a time, to the last bit, on every bundled robot: random
/// states, a count that leaves a last chunk short, and angles past the
/// inline sines' limit in some states (their chunk takes the runtime's).
#[test]
fn the_batch_forms_equal_the_function_state_by_state() {
    for file in [
        "robots/panda.yaml",
        "robots/puma560.yaml",
        "robots/phantom_omni.yaml",
        "robots/planar_2r.yaml",
        "robots/planar_6r.yaml",
        "robots/scara.yaml",
        "robots/panda.urdf",
    ] {
        let options = LoadOptions {
            tip: file.ends_with(".urdf").then(|| "panda_link8".to_string()),
            batches: true,
            ..LoadOptions::default()
        };
        let robot = Robot::load(&workspace().join(file), file, &options).unwrap();
        batch_equals_one_by_one(&robot, 1001, file);
        // What has no batch form, and lengths that are not whole states, are errors.
        let n = robot.dof();
        let q = vec![0.0; 4 * n];
        let mut out = vec![0.0; 4 * n * n];
        let error = robot.evaluate_batch(Function::MassMatrix, &[&q], &mut out);
        assert!(
            matches!(error, Err(projdyn_jit::Error::NoBatch { .. })),
            "{error:?}"
        );
        let mut out = vec![0.0; 4 * n];
        let short = vec![0.0; 4 * n - 1];
        let error = robot.evaluate_batch(Function::InverseDynamics, &[&q, &q, &short], &mut out);
        assert!(
            matches!(error, Err(projdyn_jit::Error::Length { what: "qdd", .. })),
            "{error:?}"
        );
    }
}

/// `robot`'s batches of `count` random states, some angles past the trig
/// limit, equal its functions state by state, bit for bit.
fn batch_equals_one_by_one(robot: &Robot, count: usize, label: &str) {
    let odd = [
        projdyn::trig::LIMIT * 3.0,
        -1.0e300,
        f64::INFINITY,
        f64::NAN,
    ];
    let n = robot.dof();
    let mut rng = Rng::new(0xba7c4 ^ count as u64);
    let mut states: Vec<Vec<f64>> = (0..3)
        .map(|_| (0..count * n).map(|_| rng.uniform(-3.0, 3.0)).collect())
        .collect();
    for s in (7..count).step_by(97) {
        states[0][s * n + s % n] = odd[s % odd.len()];
    }
    for function in [
        Function::InverseDynamics,
        Function::ForwardDynamics,
        Function::Dynamics,
    ] {
        let given = function.arguments().len();
        let arguments: Vec<&[f64]> = states[..given].iter().map(Vec::as_slice).collect();
        let len = robot.output_len(function);
        let mut batch = vec![0.0; count * len];
        robot
            .evaluate_batch(function, &arguments, &mut batch)
            .unwrap();
        let mut one = vec![0.0; len];
        for s in 0..count {
            let state: Vec<&[f64]> = arguments.iter().map(|a| &a[s * n..(s + 1) * n]).collect();
            robot.evaluate(function, &state, &mut one).unwrap();
            for (x, y) in batch[s * len..(s + 1) * len].iter().zip(&one) {
                assert!(
                    x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan()),
                    "{label}: {}: state {s}: batch {x}, alone {y}",
                    function.name()
                );
            }
        }
    }
}
