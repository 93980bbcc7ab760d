//! Spec 2 and 3 on every generated robot: the projector's identities, both
//! constraint-inertia variants, and the projected dynamics (2.13-2.15)
//! against the Lagrange-multiplier (KKT) plant on random admissible states,
//! for single, stacked, redundant and singular constraints.

use nalgebra::Const;
use nalgebra::{SMatrix, SVector, Vector3};
use projdyn::constraint::{Constraint, FixedJoint, ToolPlane, ToolPoint};
use projdyn::kinematics::ToolKinematics;
use projdyn::sim::plant::constrained_acceleration;
use projdyn::{ConstrainedDynamics, ConstraintInertia, Options, RobotModel};
use projdyn_tests::{load, Rng};

const STATES: u64 = 300;

/// Largest entry of `got - expected`, relative to `max(1, |expected|_max)`.
pub fn gap<const R: usize, const C: usize>(
    got: &SMatrix<f64, R, C>,
    expected: &SMatrix<f64, R, C>,
) -> f64 {
    (got - expected).amax() / expected.amax().max(1.0)
}

/// A random unit vector.
pub fn direction(rng: &mut Rng) -> Vector3<f64> {
    let v = Vector3::new(
        rng.uniform(-1.0, 1.0),
        rng.uniform(-1.0, 1.0),
        rng.uniform(-1.0, 1.0),
    );
    if v.norm() < 1e-3 {
        Vector3::z()
    } else {
        v.normalize()
    }
}

/// A random state of `robot`: q, and a velocity made admissible for `constraint`.
pub fn admissible_state<
    R: RobotModel<N>,
    C: Constraint<N, Rows = Const<K>>,
    const N: usize,
    const K: usize,
>(
    model: &R,
    constraint: &C,
    q: SVector<f64, N>,
    qd_raw: SVector<f64, N>,
) -> ConstrainedDynamics<N, K> {
    let options = Options::default();
    let raw =
        ConstrainedDynamics::<N, K>::evaluate(model, constraint, &q, &qd_raw, &options).unwrap();
    ConstrainedDynamics::evaluate(model, constraint, &q, &(raw.P * qd_raw), &options).unwrap()
}

/// Checks every control.md §2-3 identity for the constraint `make(tool at q)`.
fn check<R, C, const N: usize, const K: usize>(
    model: &R,
    file: &str,
    label: &str,
    make: impl Fn(&ToolKinematics<N>, &mut Rng) -> C,
) where
    R: RobotModel<N>,
    C: Constraint<N, Rows = Const<K>>,
{
    let robot = load(file);
    let mut rng = Rng::new(0x9_2013);
    let identity = SMatrix::<f64, N, N>::identity();
    for state in 0..STATES {
        let q: SVector<f64, N> = rng.joint_vector(&robot, 1.0);
        let qd_raw: SVector<f64, N> = rng.joint_vector(&robot, 0.7);
        let gamma: SVector<f64, N> = rng.joint_vector(&robot, 3.0);
        let constraint = make(&ToolKinematics::evaluate(model, &q, &qd_raw), &mut rng);
        let d = admissible_state::<R, C, N, K>(model, &constraint, q, qd_raw);
        let at = |what: &str| format!("{} / {label}: state {state}: {what}", model.name());
        let (p, jc) = (d.P, d.constraint.Jc);

        // Spec 2: P = P^T, P P = P, Jc P = 0, rank P = n - r, the split.
        assert!(gap(&p, &p.transpose()) < 1e-15, "{}", at("P symmetric"));
        assert!(gap(&(p * p), &p) < 1e-14, "{}", at("P idempotent"));
        assert!(
            (jc * p).amax() < 1e-13 * jc.amax().max(1.0),
            "{}",
            at("Jc P = 0")
        );
        assert!(
            (p.trace() - (N - d.projection.rank) as f64).abs() < 1e-12,
            "{}",
            at("trace P = n - r")
        );
        let x: SVector<f64, N> = rng.joint_vector(&robot, 1.0);
        assert!(
            gap(&(p * x + d.I_minus_P * x), &x) < 1e-15,
            "{}",
            at("x = P x + (I - P) x")
        );

        // Admissible velocity: P qd = qd <=> Jc qd = 0.
        assert!(gap(&(p * d.qd()), d.qd()) < 1e-13, "{}", at("P qd = qd"));
        assert!(
            (jc * d.qd()).amax() < 1e-12 * jc.amax().max(1.0),
            "{}",
            at("Jc qd = 0")
        );

        // Spec 3: Mp invertible, and qdd, Gamma_c equal the KKT plant's.
        assert!(
            gap(&(d.Mp * d.Mp_inv), &identity) < 1e-9,
            "{}",
            at("Mp inv(Mp) = I")
        );
        let kkt = constrained_acceleration::<R, C, N, K>(
            model,
            &constraint,
            d.q(),
            d.qd(),
            &gamma,
            0.0,
            &Options::default().tolerance,
        )
        .unwrap();
        let qdd = d.acceleration(&gamma);
        assert!(
            gap(&qdd, &kkt.qdd) < 1e-8,
            "{}: {qdd} vs {}",
            at("qdd (2.13) = KKT"),
            kkt.qdd
        );
        let gamma_c = d.constraint_force(&gamma);
        assert!(
            gap(&gamma_c, &kkt.Gamma_c) < 1e-8,
            "{}",
            at("Gamma_c (2.15) = Jc^T lambda")
        );
        let from_qdd = d.constraint_force_from_acceleration(&gamma, &kkt.qdd);
        assert!(
            gap(&from_qdd, &kkt.Gamma_c) < 1e-8,
            "{}",
            at("Gamma_c (2.14) = Jc^T lambda")
        );
        assert!(
            (p * gamma_c).amax() < 1e-9 * gamma_c.amax().max(1.0),
            "{}",
            at("P Gamma_c = 0")
        );
        let lambda = d.multiplier(&gamma_c);
        assert!(
            gap(&(jc.transpose() * lambda), &gamma_c) < 1e-8,
            "{}",
            at("Jc^T pinv(Jc^T) Gamma_c = Gamma_c")
        );

        // (2.7): along the constrained motion (I - P) qdd = D qd.
        assert!(
            gap(&(d.I_minus_P * kkt.qdd), &d.D_qd) < 1e-8,
            "{}",
            at("(I - P) qdd = D qd")
        );

        // Both variants of Mp, any gamma: the same motion and force.
        for inertia in [
            ConstraintInertia::MistryRighetti { gamma: -3.0 },
            ConstraintInertia::MistryRighetti { gamma: 0.25 },
            ConstraintInertia::Aghili,
        ] {
            let options = Options {
                inertia,
                ..Options::default()
            };
            let other =
                ConstrainedDynamics::<N, K>::evaluate(model, &constraint, d.q(), d.qd(), &options)
                    .unwrap();
            assert!(
                gap(&other.acceleration(&gamma), &qdd) < 1e-8,
                "{}",
                at(&format!("{inertia:?}: qdd"))
            );
            assert!(
                gap(&other.constraint_force(&gamma), &gamma_c) < 1e-8,
                "{}",
                at(&format!("{inertia:?}: Gamma_c"))
            );
            assert!(
                gap(&(other.Mp_inv * other.P), &(d.Mp_inv * d.P)) < 1e-8,
                "{}",
                at("inv(Mp) P variant-free")
            );
        }
    }
}

fn plane<const N: usize>(tool: &ToolKinematics<N>, rng: &mut Rng) -> ToolPlane {
    let n = direction(rng);
    ToolPlane::new(n, n.dot(&tool.position())).unwrap()
}

macro_rules! projection_tests {
    ($module:ident, $type:ident, $file:literal) => {
        mod $module {
            use super::*;
            use projdyn_robots::$module::{$type, DOF};

            #[test]
            fn plane_through_the_tool() {
                check::<_, _, DOF, 1>(&$type, $file, "plane", plane);
            }

            #[test]
            fn tool_point_fixed() {
                check::<_, _, DOF, 3>(&$type, $file, "point", |tool, _| {
                    ToolPoint::new(tool.position())
                });
            }

            #[test]
            fn plane_and_fixed_joint_stacked() {
                check::<_, _, DOF, 2>(&$type, $file, "plane + joint", |tool, rng| {
                    (
                        plane(tool, rng),
                        FixedJoint::<DOF>::new(0, tool.q[0]).unwrap(),
                    )
                });
            }

            #[test]
            fn two_parallel_planes_are_redundant() {
                check::<_, _, DOF, 2>(&$type, $file, "parallel planes", |tool, rng| {
                    let first = plane(tool, rng);
                    let n = first.normal() * -2.0;
                    (first, ToolPlane::new(n, n.dot(&tool.position())).unwrap())
                });
            }
        }
    };
}

projdyn_robots::for_each_robot!(projection_tests);

/// Spec 2: the z-plane Jacobian vanishes with the PHANTOM's arm vertical
/// (q2 = -pi/2, q3 = 0): rank 0, P = I, D = 0, and the dynamics stay finite.
#[test]
fn vertical_phantom_on_a_plane_has_an_inactive_constraint() {
    use projdyn_robots::phantom_omni::PhantomOmni;
    let q = Vector3::new(0.3, -std::f64::consts::FRAC_PI_2, 0.0);
    let qd = Vector3::new(0.5, 0.0, 0.0);
    let d = ConstrainedDynamics::<3, 1>::evaluate(
        &PhantomOmni,
        &ToolPlane::z(0.264),
        &q,
        &qd,
        &Options::default(),
    )
    .unwrap();
    assert_eq!(d.projection.rank, 0);
    assert!(gap(&d.P, &SMatrix::identity()) < 1e-15);
    assert!(d.D_qd.amax() < 1e-15);
    assert!(d
        .acceleration(&Vector3::zeros())
        .iter()
        .all(|x| x.is_finite()));
}

/// Spec 3: with phi = z_tip - z0 the unpowered arm pushes down, lambda < 0.
#[test]
fn unpowered_phantom_presses_on_the_floor() {
    use projdyn_robots::phantom_omni::PhantomOmni;
    let q = Vector3::new(
        0.0,
        -std::f64::consts::FRAC_PI_4,
        std::f64::consts::FRAC_PI_2,
    );
    let d = ConstrainedDynamics::<3, 1>::evaluate(
        &PhantomOmni,
        &ToolPlane::z(0.0),
        &q,
        &Vector3::zeros(),
        &Options::default(),
    )
    .unwrap();
    let lambda = d.multiplier(&d.constraint_force(&Vector3::zeros()));
    assert!(lambda[0] < -0.1, "lambda = {lambda}");
}

/// Spec 7.1: the z-plane and x-plane Jacobians of the PHANTOM in closed form.
#[test]
fn phantom_plane_jacobians_match_spec_7_1() {
    use projdyn_robots::phantom_omni::PhantomOmni;
    let (l1, l2) = (0.132, 0.132);
    let mut rng = Rng::new(71);
    for _ in 0..100 {
        let q = Vector3::new(
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.5, 0.0),
            rng.uniform(0.3, 2.5),
        );
        let qd = Vector3::new(
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
        );
        let (s1, c1) = q[0].sin_cos();
        let (s2, c2) = q[1].sin_cos();
        let (s23, c23) = (q[1] + q[2]).sin_cos();
        let (r, rs, w) = (l1 * c2 + l2 * c23, l1 * s2 + l2 * s23, qd[1] + qd[2]);
        let z = ConstrainedDynamics::<3, 1>::evaluate(
            &PhantomOmni,
            &ToolPlane::z(0.0),
            &q,
            &qd,
            &Options::default(),
        )
        .unwrap();
        let jc = nalgebra::RowVector3::new(0.0, -r, -l2 * c23);
        let jcd = nalgebra::RowVector3::new(0.0, l1 * s2 * qd[1] + l2 * s23 * w, l2 * s23 * w);
        assert!((z.constraint.Jc - jc).amax() < 1e-15);
        assert!((z.constraint.Jcd_qd[0] - jcd.dot(&qd.transpose())).abs() < 1e-14);
        let x = ConstrainedDynamics::<3, 1>::evaluate(
            &PhantomOmni,
            &ToolPlane::x(0.132),
            &q,
            &qd,
            &Options::default(),
        )
        .unwrap();
        let jc = nalgebra::RowVector3::new(-s1 * r, -c1 * rs, -l2 * c1 * s23);
        let jcd = nalgebra::RowVector3::new(
            -c1 * qd[0] * r + s1 * (l2 * s23 * w + l1 * s2 * qd[1]),
            s1 * qd[0] * rs - c1 * (l2 * c23 * w + l1 * c2 * qd[1]),
            l2 * s1 * qd[0] * s23 - l2 * c1 * c23 * w,
        );
        assert!((x.constraint.Jc - jc).amax() < 1e-15);
        assert!((x.constraint.Jcd_qd[0] - jcd.dot(&qd.transpose())).abs() < 1e-14);
    }
}

/// Spec 2: D is not dP/dt, but along admissible motion (dP/dt) qd = D qd
/// (central differences of P along qd, away from rank changes).
#[test]
fn p_dot_times_an_admissible_velocity_is_d_qd() {
    use projdyn_robots::phantom_omni::PhantomOmni;
    let mut rng = Rng::new(29);
    let robot = load("robots/phantom_omni.yaml");
    let step = 1e-6;
    for state in 0..200 {
        let q: Vector3<f64> = rng.joint_vector(&robot, 1.0);
        let qd_raw: Vector3<f64> = rng.joint_vector(&robot, 0.7);
        let floor = ToolPlane::z(PhantomOmni.forward_kinematics(&q)[(2, 3)]);
        let d = admissible_state::<_, _, 3, 1>(&PhantomOmni, &floor, q, qd_raw);
        if d.constraint.Jc.norm() < 1e-2 {
            continue; // near the rank drop P is not differentiable
        }
        let p_at = |q: Vector3<f64>| {
            ConstrainedDynamics::<3, 1>::evaluate(
                &PhantomOmni,
                &floor,
                &q,
                d.qd(),
                &Options::default(),
            )
            .unwrap()
            .P
        };
        let p_dot = (p_at(q + d.qd() * step) - p_at(q - d.qd() * step)) / (2.0 * step);
        assert!(
            gap(&(p_dot * d.qd()), &d.D_qd) < 1e-6,
            "state {state}: {} vs {}",
            p_dot * d.qd(),
            d.D_qd
        );
    }
}

/// Spec 3 (2.16): when P M = M P the force decouples from the motion,
/// Gamma_c = (I - P)(Gamma - h) - mu Dp qd. On the PHANTOM m12 = m13 = 0, so
/// holding joint 1 gives that case.
#[test]
fn decoupled_constraint_force_when_p_and_m_commute() {
    use projdyn_robots::phantom_omni::PhantomOmni;
    let mut rng = Rng::new(216);
    let robot = load("robots/phantom_omni.yaml");
    for _ in 0..100 {
        let q: Vector3<f64> = rng.joint_vector(&robot, 1.0);
        let gamma: Vector3<f64> = rng.joint_vector(&robot, 2.0);
        let brake = FixedJoint::<3>::new(0, q[0]).unwrap();
        let d =
            admissible_state::<_, _, 3, 1>(&PhantomOmni, &brake, q, rng.joint_vector(&robot, 0.7));
        assert!(gap(&(d.P * d.M), &(d.M * d.P)) < 1e-15, "P M = M P");
        assert!((d.mu * d.P).amax() < 1e-15, "mu P = 0");
        let decoupled = d.I_minus_P * (gamma - d.h) - d.mu * d.Dp_qd;
        assert!(gap(&d.constraint_force(&gamma), &decoupled) < 1e-12);
    }
}
