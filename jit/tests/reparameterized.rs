//! A robot rebuilt from other parameters is the model those parameters
//! describe: with base parameters beta' (as identification gives them) its
//! inverse dynamics is the base regressor times beta', on random states,
//! and its own base parameters are beta'. With the file's own values it is
//! the file's robot.

// A failed set-up is a failed test.
#![allow(clippy::unwrap_used, clippy::panic)]

use projdyn_jit::{Function, LoadOptions, Robot};
use projdyn_tests::{workspace, Rng};

fn load(file: &str) -> Robot {
    let options = LoadOptions {
        functions: vec![Function::InverseDynamics, Function::BaseRegressor],
        ..LoadOptions::default()
    };
    Robot::load(&workspace().join(file), file, &options).unwrap()
}

fn inverse_dynamics(robot: &Robot, q: &[f64], qd: &[f64], qdd: &[f64]) -> Vec<f64> {
    let mut tau = vec![0.0; robot.dof()];
    robot
        .evaluate(Function::InverseDynamics, &[q, qd, qdd], &mut tau)
        .unwrap();
    tau
}

/// Y_b(q, qd, qdd) beta, the base regressor column-major.
fn regressor_times(robot: &Robot, beta: &[f64], q: &[f64], qd: &[f64], qdd: &[f64]) -> Vec<f64> {
    let n = robot.dof();
    let mut y = vec![0.0; robot.output_len(Function::BaseRegressor)];
    robot
        .evaluate(Function::BaseRegressor, &[q, qd, qdd], &mut y)
        .unwrap();
    (0..n)
        .map(|row| {
            beta.iter()
                .enumerate()
                .map(|(k, b)| y[k * n + row] * b)
                .sum()
        })
        .collect()
}

fn largest_difference(a: &[f64], b: &[f64]) -> f64 {
    let scale = a.iter().chain(b).fold(1.0f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

fn check(file: &str, seed: u64) {
    let robot = load(file);
    let n = robot.dof();
    let mut rng = Rng::new(seed);
    let nominal = robot.base_parameters().to_vec();
    let same = robot.with_base_parameters(&nominal).unwrap();
    // Up to 20 % off each, the way an identification misses.
    let beta: Vec<f64> = nominal
        .iter()
        .map(|b| b * (1.0 + rng.uniform(-0.2, 0.2)))
        .collect();
    let identified = robot.with_base_parameters(&beta).unwrap();
    assert_eq!(
        identified.base_parameter_names(),
        robot.base_parameter_names()
    );
    let own = largest_difference(identified.base_parameters(), &beta);
    assert!(
        own < 1e-9,
        "{file}: rebuilt base parameters off by {own:.1e}"
    );
    for state in 0..200 {
        let mut vector =
            |scale: f64| -> Vec<f64> { (0..n).map(|_| rng.uniform(-scale, scale)).collect() };
        let (q, qd, qdd) = (vector(2.5), vector(1.5), vector(3.0));
        let error = largest_difference(
            &inverse_dynamics(&identified, &q, &qd, &qdd),
            &regressor_times(&robot, &beta, &q, &qd, &qdd),
        );
        assert!(
            error < 1e-9,
            "{file}: state {state}: tau != Y_b beta' by {error:.1e}"
        );
        let error = largest_difference(
            &inverse_dynamics(&same, &q, &qd, &qdd),
            &inverse_dynamics(&robot, &q, &qd, &qdd),
        );
        assert!(
            error < 1e-11,
            "{file}: state {state}: the file's own values differ by {error:.1e}"
        );
    }
}

#[test]
fn a_robot_rebuilt_from_base_parameters_has_exactly_their_dynamics() {
    for (seed, file) in [
        "robots/planar_2r.yaml",
        "robots/phantom_omni.yaml",
        "robots/scara.yaml",
        "robots/puma560.yaml",
        "robots/panda.yaml",
    ]
    .into_iter()
    .enumerate()
    {
        check(file, 0xba5e + seed as u64);
    }
}

#[test]
fn parameters_that_make_no_robot_are_errors_that_say_why() {
    let robot = load("robots/planar_2r.yaml");
    let error = robot.with_base_parameters(&[1.0]).unwrap_err();
    assert_eq!(
        error.to_string(),
        format!(
            "base parameters has 1 entries; {} expected",
            robot.base_parameters().len()
        )
    );
    let mut standard = robot.standard_parameters().to_vec();
    standard[9] = f64::NAN;
    let error = robot.reparameterized(&standard).unwrap_err();
    assert_eq!(error.to_string(), "joint 1 (shoulder): M1 is NaN");
    standard[9] = 0.0;
    standard[6] = 0.5;
    let error = robot.reparameterized(&standard).unwrap_err();
    assert!(
        error.to_string().contains("a first moment (0.5, "),
        "{error}"
    );
}

/// A fit's friction may come out a little negative (noise around a zero
/// coefficient): an identified model is checked for its numbers, not for
/// physics, and loads.
#[test]
fn an_identified_model_with_slightly_negative_friction_loads() {
    let robot = load("robots/phantom_omni.yaml");
    let mut base = robot.base_parameters().to_vec();
    let names = robot.base_parameter_names();
    let friction = names.iter().position(|n| n.starts_with("Fc")).unwrap();
    base[friction] = -7.7e-7;
    let identified = robot.with_base_parameters(&base).unwrap();
    assert_eq!(identified.base_parameters()[friction], -7.7e-7);
}
