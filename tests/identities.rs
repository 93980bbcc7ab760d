//! Identities every rigid-body model satisfies, on the generated code
//! (finite differences where derivatives are involved; M's symmetry against
//! the reference, which builds M column by column).

use crate::assert_close;
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};
use projdyn::RobotModel;
use projdyn_codegen::reference;
use projdyn_tests::{dynamic, load, Rng};

const STATES: u64 = 1000;
/// Central-difference step; truncation error ~h^2, rounding ~eps/h.
const STEP: f64 = 1e-6;
const FD_TOLERANCE: f64 = 1e-6;

fn check_identities<const N: usize, R: RobotModel<N>>(model: R, file: &str) {
    let robot = load(file);
    let name = model.name();
    let mut rng = Rng::new(0x1de5);
    for state in 0..STATES {
        let q: SVector<f64, N> = rng.joint_vector(&robot, 1.0);
        let qd: SVector<f64, N> = rng.joint_vector(&robot, 0.7);
        let qdd: SVector<f64, N> = rng.joint_vector(&robot, 1.5);
        let m = model.mass_matrix(&q);
        let g = model.gravity(&q);

        // M is symmetric: the reference builds it column by column, as
        // tau(q, 0, e_i), so its symmetry is a property of the dynamics, not of
        // the construction; the generated upper triangle (CRBA fills it and
        // mirrors it) equals the reference's lower one.
        let reference_m = reference::mass_matrix(&robot, &dynamic(&q));
        let lower = SMatrix::<f64, N, N>::from_fn(|r, c| reference_m[(r.max(c), r.min(c))]);
        assert_close!(
            name,
            "M upper = reference M lower",
            state,
            m.as_slice(),
            lower.as_slice(),
            1e-12
        );
        // M is positive definite.
        assert!(
            m.cholesky().is_some(),
            "{name}: state {state}: M is not positive definite: {m}"
        );

        // Forward dynamics undoes inverse dynamics; M^-1 is M's inverse.
        let tau = model.inverse_dynamics(&q, &qd, &qdd);
        assert_close!(
            name,
            "forward_dynamics(q, qd, inverse_dynamics(q, qd, qdd)) = qdd",
            state,
            model.forward_dynamics(&q, &qd, &tau).as_slice(),
            qdd.as_slice(),
            1e-10
        );
        let m_inverse = model.mass_matrix_inverse(&q);
        assert_close!(
            name,
            "M^-1 M = I",
            state,
            (m_inverse * m).as_slice(),
            SMatrix::<f64, N, N>::identity().as_slice(),
            1e-10
        );
        assert_eq!(m_inverse, m_inverse.transpose(), "{name}: M^-1 symmetric");

        // J-dot: J-dot qd is the generated J-dot qd; J-dot against J's
        // central difference along the motion.
        let j_dot = model.jacobian_derivative(&q, &qd);
        assert_close!(
            name,
            "J-dot qd",
            state,
            (j_dot * qd).as_slice(),
            model.jacobian_dot_qd(&q, &qd).as_slice(),
            1e-10
        );
        let along =
            (model.jacobian(&(q + qd * STEP)) - model.jacobian(&(q - qd * STEP))) / (2.0 * STEP);
        assert_close!(
            name,
            "J-dot = dJ/dt",
            state,
            j_dot.as_slice(),
            along.as_slice(),
            FD_TOLERANCE
        );

        // Forward dynamics' derivatives against its central differences.
        let (fq, fqd, ftau) = model.forward_dynamics_derivatives(&q, &qd, &tau);
        assert_eq!(
            ftau,
            model.mass_matrix_inverse(&q),
            "{name}: d qdd / d tau = M^-1"
        );
        // d qdd / d x = -M^-1 d tau / d x at the qdd forward dynamics gives.
        let (dq_at, dqd_at) =
            model.inverse_dynamics_derivatives(&q, &qd, &model.forward_dynamics(&q, &qd, &tau));
        for (what, got, dtau) in [("d qdd / d q", fq, dq_at), ("d qdd / d qd", fqd, dqd_at)] {
            assert_close!(
                name,
                what,
                state,
                got.as_slice(),
                (-(ftau * dtau)).as_slice(),
                1e-10
            );
        }
        for j in 0..N {
            let unit = SVector::<f64, N>::from_fn(|k, _| if k == j { STEP } else { 0.0 });
            let by_q = (model.forward_dynamics(&(q + unit), &qd, &tau)
                - model.forward_dynamics(&(q - unit), &qd, &tau))
                / (2.0 * STEP);
            let by_qd = (model.forward_dynamics(&q, &(qd + unit), &tau)
                - model.forward_dynamics(&q, &(qd - unit), &tau))
                / (2.0 * STEP);
            // M^-1 amplifies the differences' rounding by cond(M).
            assert_close!(
                name,
                "d qdd / d q",
                state,
                fq.column(j).as_slice(),
                by_q.as_slice(),
                1e-5
            );
            assert_close!(
                name,
                "d qdd / d qd",
                state,
                fqd.column(j).as_slice(),
                by_qd.as_slice(),
                1e-5
            );
        }

        // d tau / d q and d tau / d qd against central differences of tau.
        let (dq, dqd) = model.inverse_dynamics_derivatives(&q, &qd, &qdd);
        for j in 0..N {
            let unit = SVector::<f64, N>::from_fn(|k, _| if k == j { STEP } else { 0.0 });
            let by_q = (model.inverse_dynamics(&(q + unit), &qd, &qdd)
                - model.inverse_dynamics(&(q - unit), &qd, &qdd))
                / (2.0 * STEP);
            let by_qd = (model.inverse_dynamics(&q, &(qd + unit), &qdd)
                - model.inverse_dynamics(&q, &(qd - unit), &qdd))
                / (2.0 * STEP);
            assert_close!(
                name,
                "d tau / d q",
                state,
                dq.column(j).as_slice(),
                by_q.as_slice(),
                FD_TOLERANCE
            );
            assert_close!(
                name,
                "d tau / d qd",
                state,
                dqd.column(j).as_slice(),
                by_qd.as_slice(),
                FD_TOLERANCE
            );
        }

        // Column i of M is tau(q, 0, e_i) without gravity and the friction at rest.
        let at_rest = model.friction(&SVector::zeros());
        for i in 0..N {
            let unit = SVector::<f64, N>::from_fn(|k, _| if k == i { 1.0 } else { 0.0 });
            let column = model.inverse_dynamics(&q, &SVector::zeros(), &unit) - g - at_rest;
            assert_close!(
                name,
                "M column = tau(q, 0, e_i) - g - friction(0)",
                state,
                column.as_slice(),
                m.column(i).as_slice(),
                1e-12
            );
        }

        // tau = M qdd + b + g + friction.
        let split = m * qdd + model.coriolis(&q, &qd) + g + model.friction(&qd);
        assert_close!(
            name,
            "tau = M qdd + b + g + friction",
            state,
            model.inverse_dynamics(&q, &qd, &qdd).as_slice(),
            split.as_slice(),
            1e-12
        );

        // qd . b = 1/2 qd . (dM/dt) qd (the energy balance of C qd).
        let m_dot = (model.mass_matrix(&(q + qd * STEP)) - model.mass_matrix(&(q - qd * STEP)))
            / (2.0 * STEP);
        let power = qd.dot(&model.coriolis(&q, &qd));
        let half = 0.5 * qd.dot(&(m_dot * qd));
        assert_close!(
            name,
            "qd.b = qd.dM/dt.qd / 2",
            state,
            &[power],
            &[half],
            FD_TOLERANCE
        );

        // Friction dissipates: what it takes beyond its value at rest opposes the motion.
        let dissipated = qd.dot(&(model.friction(&qd) - model.friction(&SVector::zeros())));
        assert!(
            dissipated >= 0.0,
            "{name}: state {state}: friction feeds power in: qd . (F(qd) - F(0)) = {dissipated}"
        );

        check_jacobian(&model, &q, &qd, name, state);
    }
}

/// The vector of a skew-symmetric matrix.
fn vee(w: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(
        w[(2, 1)] - w[(1, 2)],
        w[(0, 2)] - w[(2, 0)],
        w[(1, 0)] - w[(0, 1)],
    ) * 0.5
}

fn check_jacobian<const N: usize, R: RobotModel<N>>(
    model: &R,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
    name: &str,
    state: u64,
) {
    let j = model.jacobian(q);
    let pose = model.forward_kinematics(q);
    let rotation = pose.fixed_view::<3, 3>(0, 0).into_owned();
    let mut numeric = SMatrix::<f64, 6, N>::zeros();
    for i in 0..N {
        let mut dq = SVector::<f64, N>::zeros();
        dq[i] = STEP;
        let (plus, minus) = (
            model.forward_kinematics(&(q + dq)),
            model.forward_kinematics(&(q - dq)),
        );
        let d_pose = (plus - minus) / (2.0 * STEP);
        let linear = d_pose.fixed_view::<3, 1>(0, 3).into_owned();
        let angular = vee(&(d_pose.fixed_view::<3, 3>(0, 0) * rotation.transpose()));
        numeric.fixed_view_mut::<3, 1>(0, i).copy_from(&linear);
        numeric.fixed_view_mut::<3, 1>(3, i).copy_from(&angular);
    }
    assert_close!(
        name,
        "J = d FK / dq",
        state,
        j.as_slice(),
        numeric.as_slice(),
        FD_TOLERANCE
    );
    // d/dt (J qd) along q(t) = q + t qd, qd constant, is J-dot qd.
    let jd_qd = (model.jacobian(&(q + qd * STEP)) * qd - model.jacobian(&(q - qd * STEP)) * qd)
        / (2.0 * STEP);
    assert_close!(
        name,
        "J-dot qd = d(J qd)/dt",
        state,
        model.jacobian_dot_qd(q, qd).as_slice(),
        jd_qd.as_slice(),
        FD_TOLERANCE
    );
}

macro_rules! identity_tests {
    ($robot:ident, $ty:ident, $file:literal) => {
        #[test]
        fn $robot() {
            use projdyn_robots::$robot as generated;
            check_identities::<{ generated::DOF }, _>(generated::$ty, $file);
        }
    };
}

projdyn_robots::for_each_robot!(identity_tests);

/// A model behind `&dyn RobotModel<N>` (how the scenario runner holds a
/// generated or a loaded robot) is the model: the blanket `impl RobotModel
/// for &R` forwards every function the generated robot overrides, so each
/// answers bit for bit instead of falling back to the trait's defaults
/// (M^-1 by LU, derivatives by differences), which would differ in the
/// last bits or more.
fn check_borrowed<const N: usize, R: RobotModel<N>>(model: &R, file: &str) {
    let borrowed: &dyn RobotModel<N> = model;
    check_forwarding(borrowed, model, file);
}

/// `through` is called through its own `RobotModel` impl (for
/// `&dyn RobotModel<N>`, the blanket one), `model` directly.
fn check_forwarding<const N: usize, B: RobotModel<N>, R: RobotModel<N>>(
    through: B,
    model: &R,
    file: &str,
) {
    let robot = load(file);
    fn bits<'a>(parts: impl IntoIterator<Item = &'a [f64]>) -> Vec<u64> {
        parts.into_iter().flatten().map(|x| x.to_bits()).collect()
    }
    let same = |a: Vec<u64>, b: Vec<u64>, what: &str| {
        assert!(a == b, "{file}: {what} through &dyn differs");
    };
    let mut rng = Rng::new(0xd1);
    for _ in 0..20 {
        let q: SVector<f64, N> = rng.joint_vector(&robot, 1.0);
        let qd: SVector<f64, N> = rng.joint_vector(&robot, 0.7);
        let tau: SVector<f64, N> = rng.joint_vector(&robot, 3.0);
        same(
            bits([through.mass_matrix_inverse(&q).as_slice()]),
            bits([model.mass_matrix_inverse(&q).as_slice()]),
            "M^-1",
        );
        same(
            bits([through.forward_dynamics(&q, &qd, &tau).as_slice()]),
            bits([model.forward_dynamics(&q, &qd, &tau).as_slice()]),
            "forward dynamics",
        );
        let (a, b, c) = through.forward_dynamics_derivatives(&q, &qd, &tau);
        let (x, y, z) = model.forward_dynamics_derivatives(&q, &qd, &tau);
        same(
            bits([a.as_slice(), b.as_slice(), c.as_slice()]),
            bits([x.as_slice(), y.as_slice(), z.as_slice()]),
            "forward dynamics derivatives",
        );
        let (a, b) = through.inverse_dynamics_derivatives(&q, &qd, &tau);
        let (x, y) = model.inverse_dynamics_derivatives(&q, &qd, &tau);
        same(
            bits([a.as_slice(), b.as_slice()]),
            bits([x.as_slice(), y.as_slice()]),
            "inverse dynamics derivatives",
        );
        same(
            bits([through.jacobian_derivative(&q, &qd).as_slice()]),
            bits([model.jacobian_derivative(&q, &qd).as_slice()]),
            "J-dot",
        );
        let (d, e) = (through.dynamics(&q, &qd), model.dynamics(&q, &qd));
        same(
            bits([
                d.mass_matrix.as_slice(),
                d.coriolis.as_slice(),
                d.gravity.as_slice(),
            ]),
            bits([
                e.mass_matrix.as_slice(),
                e.coriolis.as_slice(),
                e.gravity.as_slice(),
            ]),
            "dynamics",
        );
        let (k, l) = (through.kinematics(&q, &qd), model.kinematics(&q, &qd));
        same(
            bits([k.jacobian.as_slice(), k.jacobian_dot_qd.as_slice()]),
            bits([l.jacobian.as_slice(), l.jacobian_dot_qd.as_slice()]),
            "kinematics",
        );
        same(
            bits([through.inverse_dynamics(&q, &qd, &tau).as_slice()]),
            bits([model.inverse_dynamics(&q, &qd, &tau).as_slice()]),
            "inverse dynamics",
        );
        same(
            bits([through.friction(&qd).as_slice()]),
            bits([model.friction(&qd).as_slice()]),
            "friction",
        );
    }
}

#[test]
fn a_borrowed_model_forwards_every_closed_form() {
    macro_rules! each {
        ($robot:ident, $ty:ident, $file:literal) => {
            check_borrowed(&projdyn_robots::$robot::$ty, $file);
        };
    }
    projdyn_robots::for_each_robot!(each);
}
