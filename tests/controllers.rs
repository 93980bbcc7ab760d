//! Spec 4 and 5 on every generated robot: each law's defining property,
//! checked on the KKT plant (independent of the projection the laws use)
//! at random admissible states, fully actuated and with passive joints.

use crate::projection::{admissible_state, direction, gap};
use nalgebra::{SMatrix, SVector, Vector1, Vector2, Vector3};
use projdyn::constraint::ToolPlane;
use projdyn::control::*;
use projdyn::kinematics::ToolKinematics;
use projdyn::sim::plant::{constrained_acceleration, PlantAcceleration};
use projdyn::{ConstrainedDynamics, Error, Options, RobotModel};
use projdyn_tests::{load, Rng};

const STATES: u64 = 200;

/// The robot, a random plane through its tool and everything the checks need.
struct Case<'a, R, const N: usize> {
    model: &'a R,
    plane: ToolPlane,
    d: ConstrainedDynamics<N, 1>,
    reference: JointReference<N>,
    label: String,
}

impl<R: RobotModel<N>, const N: usize> Case<'_, R, N> {
    fn plant(&self, gamma: &SVector<f64, N>) -> PlantAcceleration<N, 1> {
        constrained_acceleration(
            self.model,
            &self.plane,
            self.d.q(),
            self.d.qd(),
            gamma,
            0.0,
            &Options::default().tolerance,
        )
        .unwrap()
    }

    /// Two directions in the plane: the task coordinates free of the constraint.
    fn task(&self) -> TaskSpace<2> {
        let n = self.plane.normal();
        let a = n
            .cross(&if n.x.abs() < 0.9 {
                Vector3::x()
            } else {
                Vector3::y()
            })
            .normalize();
        TaskSpace::new([a, n.cross(&a)]).unwrap()
    }

    /// Two directions in the plane and rotation about both: the tool moves
    /// on the plane and keeps its orientation but for a turn about the normal.
    fn pose_task(&self) -> TaskSpace<4> {
        let [a, b] = self
            .task()
            .selection()
            .row_iter()
            .map(|r| Vector3::new(r[0], r[1], r[2]))
            .collect::<Vec<_>>()
            .try_into()
            .unwrap();
        TaskSpace::rows([
            TaskAxis::Linear(a),
            TaskAxis::Linear(b),
            TaskAxis::Angular(a),
            TaskAxis::Angular(b),
        ])
        .unwrap()
    }

    fn task_acceleration<const M: usize>(
        &self,
        task: &TaskSpace<M>,
        qdd: &SVector<f64, N>,
    ) -> SVector<f64, M> {
        task.J(&self.d) * qdd + task.Jd_qd(&self.d)
    }
}

fn cases<R: RobotModel<N>, const N: usize>(
    model: &R,
    file: &str,
    mut each: impl FnMut(&Case<R, N>, &mut Rng),
) {
    let robot = load(file);
    let mut rng = Rng::new(0x4_2005);
    for state in 0..STATES {
        let q: SVector<f64, N> = rng.joint_vector(&robot, 1.0);
        let qd: SVector<f64, N> = rng.joint_vector(&robot, 0.7);
        let n = direction(&mut rng);
        let tool = ToolKinematics::evaluate(model, &q, &qd);
        let plane = ToolPlane::new(n, n.dot(&tool.position())).unwrap();
        let d = admissible_state::<R, ToolPlane, N, 1>(model, &plane, q, qd);
        let reference = JointReference {
            q: q + rng.joint_vector::<N>(&robot, 0.2),
            qd: rng.joint_vector(&robot, 0.5),
            qdd: rng.joint_vector(&robot, 1.0),
        };
        let label = format!("{}: state {state}", model.name());
        each(
            &Case {
                model,
                plane,
                d,
                reference,
                label,
            },
            &mut rng,
        );
    }
}

fn motion<const N: usize>(actuation: Actuation<N>) -> JointMotion<N> {
    JointMotion {
        gains: JointGains::uniform(15.0, 10.0),
        actuation,
    }
}

/// Spec 4.1: qdd = u_p; adding (I - P) w changes only Gamma_c, by (I - P) w.
fn joint_motion<R: RobotModel<N>, const N: usize>(model: &R, file: &str) {
    cases(model, file, |c, rng| {
        let law = motion(Actuation::full());
        let u_p = law.acceleration_command(&c.d, &c.reference);
        let gamma = law.compute(&c.d, &c.reference).unwrap();
        let plant = c.plant(&gamma);
        assert!(gap(&plant.qdd, &u_p) < 1e-8, "{}: qdd = u_p", c.label);
        let w = c.d.I_minus_P * SVector::<f64, N>::from_fn(|_, _| rng.uniform(-1.0, 1.0));
        let pushed = c.plant(&(gamma + w));
        assert!(
            gap(&pushed.qdd, &plant.qdd) < 1e-8,
            "{}: (I - P) w moves nothing",
            c.label
        );
        assert!(
            gap(&(pushed.Gamma_c - plant.Gamma_c), &w) < 1e-8,
            "{}: Gamma_c += (I - P) w",
            c.label
        );
    });
}

/// Spec 4.2 and 4.3: Gamma_c = u_F exactly, qdd = u_p unchanged.
fn joint_force_and_hybrid<R: RobotModel<N>, const N: usize>(model: &R, file: &str) {
    cases(model, file, |c, rng| {
        let lambda_d = Vector1::new(rng.uniform(-2.0, 2.0));
        let gamma_d = c.d.constraint.Jc.transpose() * lambda_d;
        let gamma_c_hat =
            gamma_d + c.d.I_minus_P * SVector::<f64, N>::from_fn(|_, _| rng.uniform(-0.3, 0.3));
        let g_f = 0.7;
        let u_f = force_command(&c.d, &gamma_d, &gamma_c_hat, g_f);
        let law = motion(Actuation::full());
        let u_p = law.acceleration_command(&c.d, &c.reference);
        let gamma_par = JointMotion::motion_torque(&c.d, &u_p);

        let force = JointForce { G_f: g_f }
            .compute(
                &c.d,
                &JointForceReference {
                    Gamma_d: gamma_d,
                    Gamma_c_hat: gamma_c_hat,
                    Gamma_par: gamma_par,
                },
            )
            .unwrap();
        let plant = c.plant(&force);
        assert!(
            gap(&plant.Gamma_c, &u_f) < 1e-8,
            "{}: force law Gamma_c = u_F",
            c.label
        );
        assert!(
            gap(&plant.qdd, &u_p) < 1e-8,
            "{}: force law keeps qdd",
            c.label
        );

        let hybrid = JointHybrid {
            motion: law,
            G_f: g_f,
        }
        .compute(
            &c.d,
            &JointHybridReference {
                motion: c.reference,
                Gamma_d: gamma_d,
                Gamma_c_hat: gamma_c_hat,
            },
        )
        .unwrap();
        let plant = c.plant(&hybrid);
        assert!(
            gap(&plant.qdd, &u_p) < 1e-8,
            "{}: hybrid qdd = u_p",
            c.label
        );
        assert!(
            gap(&plant.Gamma_c, &u_f) < 1e-8,
            "{}: hybrid Gamma_c = u_F",
            c.label
        );
        // 4.3: with a consistent u_p the law is M u_p + h + u_F.
        assert!(
            gap(&hybrid, &(c.d.M * u_p + c.d.h + u_f)) < 1e-8,
            "{}: hybrid = M u_p + h + u_F",
            c.label
        );
    });
}

/// Spec 4.4 and 4.5 with one random passive joint: exact zero torque there,
/// P Gamma = Gamma_par so qdd = u_p, and Pi Gamma_c = Pi u_F. Returns how
/// many states were solvable.
fn underactuated_joint_space<R: RobotModel<N>, const N: usize>(model: &R, file: &str) -> usize {
    let mut solvable = 0;
    cases(model, file, |c, rng| {
        let passive = (rng.unit() * N as f64) as usize % N;
        let actuation = Actuation::<N>::with_passive(&[passive]).unwrap();
        let law = motion(actuation);
        let u_p = law.acceleration_command(&c.d, &c.reference);
        let gamma_par = JointMotion::motion_torque(&c.d, &u_p);
        // One plane: X = (I - B)(I - P) vanishes iff the passive joint does not move the tool
        // across the plane, (Jc)_i = 0 (control.md §4.4); e.g. a wrist joint whose axis holds the tool.
        let jc = c.d.constraint.Jc;
        let result = law.compute(&c.d, &c.reference);
        let reach = jc[passive].abs() / jc.amax();
        if !(1e-12..=1e-6).contains(&reach) {
            assert_eq!(
                result.is_ok(),
                reach > 1e-6,
                "{}: passive joint {passive}, Jc = {jc}: {result:?}",
                c.label
            );
        }
        match result {
            Ok(gamma) => {
                solvable += 1;
                assert_eq!(
                    gamma[passive], 0.0,
                    "{}: passive joint {passive} torque",
                    c.label
                );
                assert!(
                    gap(&(c.d.P * gamma), &gamma_par) < 1e-8,
                    "{}: P Gamma = Gamma_par",
                    c.label
                );
                assert!(
                    gap(&c.plant(&gamma).qdd, &u_p) < 1e-7,
                    "{}: underactuated qdd = u_p",
                    c.label
                );
            }
            Err(Error::Unsolvable { residual, .. }) => assert!(residual > 0.0),
            Err(e) => panic!("{}: {e}", c.label),
        }
        let gamma_d = c.d.constraint.Jc.transpose() * Vector1::new(rng.uniform(-2.0, 2.0));
        let hybrid = JointHybrid {
            motion: law,
            G_f: 0.5,
        };
        let reference = JointHybridReference {
            motion: c.reference,
            Gamma_d: gamma_d,
            Gamma_c_hat: gamma_d * 0.9,
        };
        if let Ok(gamma) = hybrid.compute(&c.d, &reference) {
            assert_eq!(gamma[passive], 0.0, "{}: hybrid passive torque", c.label);
            let pi = (SMatrix::<f64, N, N>::identity() + actuation.H(&c.d)) * c.d.I_minus_P;
            let u_f = force_command(&c.d, &gamma_d, &(gamma_d * 0.9), 0.5);
            assert!(
                gap(&(pi * c.plant(&gamma).Gamma_c), &(pi * u_f)) < 1e-7,
                "{}: Pi Gamma_c = Pi u_F",
                c.label
            );
        }
    });
    solvable
}

/// Spec 5.1-5.4: the plant's task acceleration is xdd_des for the motion
/// law (fully and under-actuated) and the hybrid law, whose force is Jc^T
/// zeta; a posture changes neither the task acceleration nor Gamma_c.
fn operational_space<R: RobotModel<N>, const N: usize, const M: usize>(
    model: &R,
    file: &str,
    task_of: impl Fn(&Case<R, N>) -> TaskSpace<M>,
) -> u64 {
    let mut checked = 0;
    cases(model, file, |c, rng| {
        let task = task_of(c);
        let random = |rng: &mut Rng, scale: f64| {
            SVector::<f64, M>::from_fn(|_, _| rng.uniform(-scale, scale))
        };
        let tilt =
            nalgebra::Rotation3::from_scaled_axis(Vector3::from_fn(|_, _| rng.uniform(-0.3, 0.3)));
        let linear = SVector::<f64, M>::from_fn(|i, _| if task.is_angular(i) { 0.0 } else { 1.0 });
        let reference = TaskReference {
            x: task.position(&c.d) + random(rng, 0.05).component_mul(&linear),
            xd: random(rng, 0.1),
            xdd: random(rng, 0.5),
            orientation: tilt.matrix() * c.d.tool.rotation(),
        };
        let law = TaskMotion {
            task,
            gains: TaskGains::uniform(25.0, 10.0),
            actuation: Actuation::full(),
            posture: None,
        };
        let xdd_des = law.acceleration_command(&c.d, &reference);
        // Near kinematic singularities Lambda_c is ill-conditioned; skip those states.
        let Ok(gamma) = law.compute(&c.d, &reference) else {
            return;
        };
        let svd = projdyn::linalg::Svd::new(&task.J(&c.d), &Default::default());
        if svd.smallest_kept() < 1e-2 * svd.singular_values().amax() {
            return;
        }
        checked += 1;
        let scale = xdd_des.amax().max(1.0);
        let plant = c.plant(&gamma);
        let xdd = c.task_acceleration(&task, &plant.qdd);
        assert!(
            (xdd - xdd_des).amax() < 1e-7 * scale,
            "{}: task xdd = xdd_des",
            c.label
        );
        let posture = Posture {
            q: c.reference.q,
            kp: SVector::from_fn(|_, _| rng.uniform(0.0, 50.0)),
            kd: SVector::from_fn(|_, _| rng.uniform(0.0, 10.0)),
            torque: SVector::from_fn(|_, _| rng.uniform(-1.0, 1.0)),
        };
        let postured = |law: TaskMotion<N, M>| TaskMotion {
            posture: Some(posture),
            ..law
        };
        // The posture neither moves the task nor loads the contact (control.md §5.4).
        let unmoved = |label: &str, without: &SVector<f64, N>, with: &SVector<f64, N>| {
            let (a, b) = (c.plant(without), c.plant(with));
            let size = without.amax().max(with.amax()).max(1.0);
            let task_gap =
                (c.task_acceleration(&task, &a.qdd) - c.task_acceleration(&task, &b.qdd)).amax();
            let force_gap = (a.Gamma_c - b.Gamma_c).amax();
            assert!(
                task_gap < 1e-12 * size * scale,
                "{}: {label}: posture moved the task by {task_gap:e}",
                c.label
            );
            assert!(
                force_gap < 1e-12 * size,
                "{}: {label}: posture changed Gamma_c by {force_gap:e}",
                c.label
            );
            // n - r - m spare directions (r = 1) are where it acts.
            assert!(
                label != "motion" || N < M + 2 || gap(&a.qdd, &b.qdd) > 1e-9,
                "{}: {label}: the posture does nothing",
                c.label
            );
        };
        unmoved(
            "motion",
            &gamma,
            &postured(law).compute(&c.d, &reference).unwrap(),
        );

        // Each choice among the torques that zero a passive joint
        // (control.md §5.2 and §5.5) keeps the task and the contact.
        let passive = (rng.unit() * N as f64) as usize % N;
        for compensation in [
            Compensation::MinimumNorm,
            Compensation::InertiaWeighted,
            Compensation::Acceleration,
        ] {
            let mut actuation = Actuation::with_passive(&[passive]).unwrap();
            actuation.compensation = compensation;
            let under = TaskMotion { actuation, ..law };
            let Ok(gamma) = under.compute(&c.d, &reference) else {
                continue;
            };
            let label = format!("{}: {compensation:?}", c.label);
            assert_eq!(gamma[passive], 0.0, "{label}: OS passive torque");
            let xdd = c.task_acceleration(&task, &c.plant(&gamma).qdd);
            assert!(
                (xdd - xdd_des).amax() < 1e-6 * scale,
                "{label}: underactuated task xdd"
            );
            let with = postured(under).compute(&c.d, &reference).unwrap();
            assert_eq!(with[passive], 0.0, "{label}: posture passive torque");
            unmoved("passive", &gamma, &with);
        }

        let f_d = Vector1::new(rng.uniform(-1.0, 1.0));
        let gamma_c_hat = c.d.constraint.Jc.transpose() * Vector1::new(rng.uniform(-1.0, 1.0));
        let hybrid = |motion| TaskHybrid { motion, K_f: 0.8 };
        let hybrid_reference = TaskHybridReference {
            motion: reference,
            F_d: f_d,
            Gamma_c_hat: gamma_c_hat,
        };
        let gamma = hybrid(law).compute(&c.d, &hybrid_reference).unwrap();
        let plant = c.plant(&gamma);
        let xdd = c.task_acceleration(&task, &plant.qdd);
        assert!(
            (xdd - xdd_des).amax() < 1e-7 * scale,
            "{}: hybrid task xdd",
            c.label
        );
        let zeta = f_d + (f_d - c.d.multiplier(&gamma_c_hat)) * 0.8;
        assert!(
            gap(&plant.Gamma_c, &(c.d.constraint.Jc.transpose() * zeta)) < 1e-7,
            "{}: Gamma_c = Jc^T zeta",
            c.label
        );
        let with = hybrid(postured(law))
            .compute(&c.d, &hybrid_reference)
            .unwrap();
        unmoved("hybrid", &gamma, &with);
    });
    checked
}

/// Spec 4.6: zero passive torque and Gamma_c = u_F whenever solvable.
fn force_priority<R: RobotModel<N>, const N: usize>(model: &R, file: &str) -> usize {
    let mut solvable = 0;
    cases(model, file, |c, rng| {
        let passive = (rng.unit() * N as f64) as usize % N;
        let law = ForcePriority::new(0.7, Actuation::<N>::with_passive(&[passive]).unwrap());
        let gamma_d = c.d.constraint.Jc.transpose() * Vector1::new(rng.uniform(-2.0, 2.0));
        let reference = ForcePriorityReference {
            Gamma_d: gamma_d,
            Gamma_c_hat: gamma_d * 1.1,
            Gamma_free: SVector::from_fn(|_, _| rng.uniform(-1.0, 1.0)),
        };
        if let Ok(gamma) = law.compute(&c.d, &reference) {
            solvable += 1;
            assert_eq!(
                gamma[passive], 0.0,
                "{}: force-priority passive torque",
                c.label
            );
            let u_f = force_command(&c.d, &gamma_d, &(gamma_d * 1.1), 0.7);
            assert!(
                gap(&c.plant(&gamma).Gamma_c, &u_f) < 1e-7,
                "{}: force-priority Gamma_c = u_F",
                c.label
            );
        }
    });
    solvable
}

/// Whether the tool's linear velocity spans 3-D (not a planar arm) at a random state.
fn spatial_reach<R: RobotModel<N>, const N: usize>(model: &R, file: &str) -> bool {
    let q: SVector<f64, N> = Rng::new(3).joint_vector(&load(file), 1.0);
    let j = ToolKinematics::evaluate(model, &q, &SVector::zeros()).linear_jacobian();
    projdyn::linalg::Svd::new(&j, &Default::default()).rank() == 3
}

macro_rules! controller_tests {
    ($module:ident, $type:ident, $file:literal) => {
        mod $module {
            use super::*;
            use projdyn_robots::$module::$type;

            #[test]
            fn joint_motion_achieves_u_p() {
                joint_motion(&$type, $file);
            }

            #[test]
            fn joint_force_and_hybrid_achieve_u_f() {
                joint_force_and_hybrid(&$type, $file);
            }

            #[test]
            fn passive_joints_get_zero_torque_and_keep_the_motion() {
                let solvable = underactuated_joint_space(&$type, $file);
                assert!(
                    solvable as u64 > STATES / 3,
                    "only {solvable} solvable states"
                );
            }

            #[test]
            fn operational_space_laws_achieve_the_task_acceleration() {
                // The task is two directions in a random plane: the tool must move in 3-D.
                if spatial_reach(&$type, $file) {
                    let checked = operational_space(&$type, $file, |c| c.task());
                    assert!(
                        checked > STATES / 2,
                        "only {checked} well-conditioned states"
                    );
                }
            }

            #[test]
            fn orientation_tasks_achieve_the_task_acceleration() {
                // Two linear and two angular axes on a plane: five joints at least.
                if spatial_reach(&$type, $file) && $type.joint_names().len() >= 5 {
                    let checked = operational_space(&$type, $file, |c| c.pose_task());
                    assert!(
                        checked > STATES / 3,
                        "only {checked} well-conditioned states"
                    );
                }
            }

            #[test]
            fn force_priority_achieves_u_f() {
                let solvable = force_priority(&$type, $file);
                assert!(
                    solvable as u64 > STATES / 3,
                    "only {solvable} solvable states"
                );
            }
        }
    };
}

projdyn_robots::for_each_robot!(controller_tests);

mod phantom {
    //! Spec 4.4's solvability table for the PHANTOM on the z-plane.
    use super::*;
    use projdyn_robots::phantom_omni::PhantomOmni;

    fn on_floor(q: Vector3<f64>) -> ConstrainedDynamics<3, 1> {
        let z = ToolKinematics::evaluate(&PhantomOmni, &q, &Vector3::zeros())
            .position()
            .z;
        ConstrainedDynamics::evaluate(
            &PhantomOmni,
            &ToolPlane::z(z),
            &q,
            &Vector3::zeros(),
            &Options::default(),
        )
        .unwrap()
    }

    fn law(passive: &[usize]) -> JointMotion<3> {
        motion(Actuation::with_passive(passive).unwrap())
    }

    const Q: [f64; 3] = [0.2, 0.9, -0.4];

    #[test]
    fn joint_1_passive_is_never_solvable() {
        let d = on_floor(Vector3::from(Q));
        let r = law(&[0]).compute(&d, &JointReference::hold(Vector3::new(0.5, 0.9, -0.4)));
        assert!(
            matches!(r, Err(Error::Unsolvable { residual, .. }) if residual > 1e-4),
            "{r:?}"
        );
    }

    #[test]
    fn two_passive_joints_are_not_solvable() {
        let d = on_floor(Vector3::from(Q));
        let r = law(&[1, 2]).compute(&d, &JointReference::hold(Vector3::new(0.5, 1.0, -0.3)));
        assert!(matches!(r, Err(Error::Unsolvable { .. })), "{r:?}");
    }

    #[test]
    fn joint_2_or_3_passive_is_solvable_off_the_singular_sets() {
        let d = on_floor(Vector3::from(Q));
        for passive in [1, 2] {
            let r =
                law(&[passive]).compute(&d, &JointReference::hold(Vector3::new(0.5, 1.0, -0.3)));
            assert!(r.is_ok(), "joint {} passive: {r:?}", passive + 1);
        }
    }

    #[test]
    fn joint_3_passive_is_unsolvable_where_c23_vanishes() {
        // q2 + q3 = pi/2: the plane's Jacobian has no joint-3 entry.
        let d = on_floor(Vector3::new(0.0, 1.2, std::f64::consts::FRAC_PI_2 - 1.2));
        let r = law(&[2]).compute(&d, &JointReference::hold(Vector3::new(0.3, 1.0, 0.5)));
        assert!(matches!(r, Err(Error::Unsolvable { .. })), "{r:?}");
    }

    #[test]
    fn a_3_d_task_on_a_plane_has_no_task_inertia() {
        let d = on_floor(Vector3::from(Q));
        let law = TaskMotion {
            task: TaskSpace::axes([0, 1, 2]).unwrap(),
            gains: TaskGains::uniform(1.0, 1.0),
            actuation: Actuation::full(),
            posture: None,
        };
        let r = law.compute(&d, &TaskReference::hold(Vector3::new(0.1, 0.0, 0.0)));
        assert!(matches!(r, Err(Error::Unsolvable { .. })), "{r:?}");
    }

    #[test]
    fn nan_anywhere_gives_non_finite_never_a_torque() {
        let nan = f64::NAN;
        let q = Vector3::new(0.0, nan, 0.0);
        let r = ConstrainedDynamics::<3, 1>::evaluate(
            &PhantomOmni,
            &ToolPlane::z(0.0),
            &q,
            &Vector3::zeros(),
            &Options::default(),
        );
        assert!(
            matches!(r, Err(Error::NonFinite { quantity: "q", .. })),
            "{r:?}"
        );
        let d = on_floor(Vector3::from(Q));
        let bad = JointReference::hold(Vector3::new(nan, 0.0, 0.0));
        assert!(matches!(
            law(&[]).compute(&d, &bad),
            Err(Error::NonFinite { .. })
        ));
        let huge = JointReference::hold(Vector3::new(f64::INFINITY, 0.0, 0.0));
        assert!(matches!(
            law(&[2]).compute(&d, &huge),
            Err(Error::NonFinite { .. })
        ));
        let task = TaskMotion {
            task: TaskSpace::axes([0, 1]).unwrap(),
            gains: TaskGains::uniform(1.0, 1.0),
            actuation: Actuation::full(),
            posture: None,
        };
        assert!(matches!(
            task.compute(&d, &TaskReference::hold(Vector2::new(nan, 0.0))),
            Err(Error::NonFinite { .. })
        ));
    }
}

/// Spec 5.2: the null-space projector of the operational-space law.
#[test]
fn null_space_projector_satisfies_spec_5_2() {
    use projdyn_robots::panda::Panda;
    let robot = load("robots/panda.yaml");
    let mut rng = Rng::new(52);
    let mut checked = 0;
    for _ in 0..200 {
        let q: SVector<f64, 7> = rng.joint_vector(&robot, 1.0);
        let qd_raw: SVector<f64, 7> = rng.joint_vector(&robot, 0.7);
        let plane = ToolPlane::z(Panda.forward_kinematics(&q)[(2, 3)]);
        let d = admissible_state::<_, _, 7, 1>(&Panda, &plane, q, qd_raw);
        let law = TaskMotion {
            task: TaskSpace::axes([0, 1]).unwrap(),
            gains: TaskGains::uniform(1.0, 1.0),
            actuation: Actuation::full(),
            posture: None,
        };
        let Ok(n) = law.null_space_projector(&d) else {
            continue;
        };
        if n.amax() > 1e3 {
            continue; // near a task singularity
        }
        checked += 1;
        let j = law.task.J(&d);
        assert!(
            (j * d.Mp_inv * d.P * n).amax() < 1e-9 * n.amax(),
            "J inv(Mp) P N = 0"
        );
        assert!(gap(&(n * n), &n) < 1e-9, "N N = N");
        assert!((n.trace() - 5.0).abs() < 1e-9, "rank N = n - m");
        assert!(
            gap(&(n * d.I_minus_P), &d.I_minus_P) < 1e-9,
            "N (I - P) = I - P"
        );
    }
    assert!(checked > 150, "{checked}");
}

/// Spec 4.4: pinv(X)(I - B) = pinv(X) and (I - P) pinv(X) = pinv(X).
#[test]
fn the_passive_correction_is_the_min_norm_constraint_force() {
    use projdyn::linalg::Svd;
    use projdyn_robots::puma560::Puma560;
    let robot = load("robots/puma560.yaml");
    let mut rng = Rng::new(44);
    for _ in 0..200 {
        let q: SVector<f64, 6> = rng.joint_vector(&robot, 1.0);
        let plane = ToolPlane::new(direction(&mut rng), 0.3).unwrap();
        let d = admissible_state::<_, _, 6, 1>(&Puma560, &plane, q, SVector::zeros());
        let b = Actuation::<6>::with_passive(&[1, 4]).unwrap();
        let x = b.I_minus_B() * d.I_minus_P;
        let x_pinv = Svd::new(&x, &Default::default()).pseudo_inverse();
        assert!(gap(&(x_pinv * b.I_minus_B()), &x_pinv) < 1e-12);
        assert!(gap(&(d.I_minus_P * x_pinv), &x_pinv) < 1e-12);
    }
}
