//! Underactuated redundant arms (docs/control.md §5.5): the
//! acceleration-level solve against the operational-space law it extends,
//! the coupling J* against its free-arm closed form, and the peak joint
//! speed each compensation gives where the thesis's (4.35) spins the wrist.

use nalgebra::{DMatrix, SMatrix, SVector};
use projdyn::constraint::Unconstrained;
use projdyn::control::*;
use projdyn::kinematics::ToolKinematics;
use projdyn::sim::{SimConfig, Simulator};
use projdyn::{ConstrainedDynamics, Options, RobotModel};
use projdyn_robots::panda::Panda;
use projdyn_robots::puma560::Puma560;
use projdyn_tests::Rng;

const PANDA_Q0: [f64; 7] = [0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8];

/// A random state within the joint ranges (kept off their ends) at speeds
/// up to 1 rad/s.
fn random_state<R: RobotModel<N>, const N: usize>(
    model: &R,
    rng: &mut Rng,
) -> (SVector<f64, N>, SVector<f64, N>) {
    let limits = model.position_limits();
    let q = SVector::from_fn(|j, _| {
        let (lo, hi) = limits[j];
        let (lo, hi) = (lo.max(-3.0), hi.min(3.0));
        rng.uniform(lo + 0.1 * (hi - lo), hi - 0.1 * (hi - lo))
    });
    (q, SVector::from_fn(|_, _| rng.uniform(-1.0, 1.0)))
}

/// With every joint actuated, the inertia-weighted solve is the
/// operational-space law with its posture (§5.1, §5.4): both minimise
/// (Gamma - Gamma_0)^T inv(M) (Gamma - Gamma_0) under the task.
fn the_solve_is_the_operational_space_law<R: RobotModel<N>, const N: usize, const M: usize>(
    model: R,
    axes: [usize; M],
) {
    let mut rng = Rng::new(28);
    let mut checked = 0;
    for _ in 0..1000 {
        let (q, qd) = random_state(&model, &mut rng);
        let d = ConstrainedDynamics::<N, 0>::evaluate(
            &model,
            &Unconstrained,
            &q,
            &qd,
            &Options::default(),
        )
        .unwrap();
        let task = TaskSpace::axes(axes).unwrap();
        // Near a kinematic singularity either law is ill-conditioned; skip.
        let svd = projdyn::linalg::Svd::new(&task.J(&d), &Default::default());
        if svd.smallest_kept() < 0.05 * svd.singular_values().amax() {
            continue;
        }
        let xdd_des = SVector::<f64, M>::from_fn(|_, _| rng.uniform(-2.0, 2.0));
        let posture = (rng.unit() < 0.5).then(|| Posture {
            q: random_state(&model, &mut rng).0,
            kp: SVector::repeat(rng.uniform(0.0, 30.0)),
            kd: SVector::repeat(rng.uniform(0.0, 10.0)),
            torque: SVector::from_fn(|_, _| rng.uniform(-1.0, 1.0)),
        });
        let law = TaskMotion {
            task,
            gains: TaskGains::uniform(0.0, 0.0),
            actuation: Actuation::full(),
            posture,
        };
        // The law's own torque for xdd_des: zero gains and a reference that asks for it.
        let reference = TaskReference {
            x: task.position(&d),
            xd: task.J(&d) * d.qd(),
            xdd: xdd_des,
            orientation: d.tool.rotation(),
        };
        let operational = law.compute(&d, &reference).unwrap();
        let solved = law.compute_by_acceleration(&d, &xdd_des).unwrap();
        let scale = operational.amax().max(1.0);
        assert!(
            (operational - solved).amax() < 1e-8 * scale,
            "{}: {:?} vs {:?}",
            model.name(),
            operational,
            solved
        );
        checked += 1;
    }
    assert!(checked > 500, "{}: only {checked} states", model.name());
}

#[test]
fn with_every_joint_actuated_the_inertia_weighted_solve_is_the_operational_space_law() {
    the_solve_is_the_operational_space_law(Panda, [0, 1, 2]);
    the_solve_is_the_operational_space_law(Panda, [0, 1, 2, 3, 4]);
    the_solve_is_the_operational_space_law(Puma560, [0, 1, 2, 3, 4]);
}

/// J* = J A B pinv(B A B) is, on a free arm, J_a - J_p inv(M_pp) M_pa
/// (the passive rows of M qdd + h = 0 solved for qdd_p), computed here
/// from the blocks of M; and J* = J when every joint is actuated.
#[allow(non_snake_case)]
#[test]
fn the_coupling_is_the_generalized_jacobian_of_the_free_arm() {
    let mut rng = Rng::new(5);
    for _ in 0..200 {
        let (q, qd) = random_state(&Panda, &mut rng);
        let d = ConstrainedDynamics::<7, 0>::evaluate(
            &Panda,
            &Unconstrained,
            &q,
            &qd,
            &Options::default(),
        )
        .unwrap();
        let passive: Vec<usize> = (0..7).filter(|_| rng.unit() < 0.3).take(3).collect();
        let task = TaskSpace::axes([0, 1, 2]).unwrap();
        let law = |actuation| TaskMotion {
            task,
            gains: TaskGains::uniform(0.0, 0.0),
            actuation,
            posture: None,
        };
        let J = task.J(&d);
        let smallest = |m: DMatrix<f64>| {
            m.singular_values()
                .iter()
                .copied()
                .fold(f64::INFINITY, f64::min)
        };
        let full = smallest(DMatrix::from_column_slice(3, 7, J.as_slice()));
        let got_full = law(Actuation::full()).coupling(&d);
        assert!(
            (got_full - full).abs() < 1e-9 * full.max(1.0),
            "{got_full} vs {full}"
        );

        let actuated: Vec<usize> = (0..7).filter(|j| !passive.contains(j)).collect();
        let block = |rows: &[usize], cols: &[usize], m: &SMatrix<f64, 7, 7>| {
            DMatrix::from_fn(rows.len(), cols.len(), |i, j| m[(rows[i], cols[j])])
        };
        let J_cols = |cols: &[usize]| DMatrix::from_fn(3, cols.len(), |i, j| J[(i, cols[j])]);
        let J_star = if passive.is_empty() {
            J_cols(&actuated)
        } else {
            let M_pp = block(&passive, &passive, &d.M);
            let M_pa = block(&passive, &actuated, &d.M);
            J_cols(&actuated) - J_cols(&passive) * M_pp.try_inverse().unwrap() * M_pa
        };
        let expected = smallest(J_star);
        let got = law(Actuation::with_passive(&passive).unwrap()).coupling(&d);
        assert!(
            (got - expected).abs() < 1e-8 * expected.max(1.0),
            "passive {passive:?}: {got} vs {expected}"
        );
    }
}

/// The Panda with joint 1 passive under a five-axis task (the issue's
/// case): with the limits off, the peak joint speed over a second, as a
/// multiple of the joint's limit, for each compensation.
fn peak_speed(compensation: Compensation) -> f64 {
    let q0 = SVector::from(PANDA_Q0);
    let start = ToolKinematics::evaluate(&Panda, &q0, &SVector::zeros());
    let p = start.position();
    let reference = TaskReference::hold(SVector::from([0.4, 0.1, 0.55, 0.0, 0.0]))
        .with_orientation(start.rotation());
    assert!((p - nalgebra::Vector3::new(0.4, 0.1, 0.55)).norm() > 0.1);
    let mut actuation = Actuation::with_passive(&[0]).unwrap();
    actuation.compensation = compensation;
    let law = TaskMotion {
        task: TaskSpace::axes([0, 1, 2, 3, 4]).unwrap(),
        gains: TaskGains::uniform(25.0, 10.0),
        actuation,
        posture: Some(Posture::hold(q0, 16.0, 8.0)),
    };
    let config = SimConfig {
        limits: false,
        ..SimConfig::default()
    };
    let mut sim = Simulator::<_, _, 7, 0>::new(Panda, Unconstrained, q0, config).unwrap();
    let limits = Panda.velocity_limits();
    let mut peak: f64 = 0.0;
    while sim.time() < 1.0 {
        let d = sim.dynamics(&Options::default()).unwrap();
        let tau = law.compute(&d, &reference).unwrap();
        assert_eq!(tau[0], 0.0);
        sim.step(&tau).unwrap();
        for (qd, limit) in sim.qd().iter().zip(limits) {
            peak = peak.max(qd.abs() / limit);
        }
    }
    peak
}

#[test]
fn weighting_by_the_dynamics_slows_the_wrist_the_minimum_norm_compensation_spins() {
    let minimum_norm = peak_speed(Compensation::MinimumNorm);
    let inertia = peak_speed(Compensation::InertiaWeighted);
    let acceleration = peak_speed(Compensation::Acceleration);
    eprintln!(
        "peak |qd| / limit over 1 s: minimum norm {minimum_norm:.2}, inertia-weighted {inertia:.2}, acceleration {acceleration:.2}"
    );
    assert!(inertia < 0.7 * minimum_norm, "{inertia} vs {minimum_norm}");
    assert!(
        acceleration < 0.5 * minimum_norm,
        "{acceleration} vs {minimum_norm}"
    );
}
