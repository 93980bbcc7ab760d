//! The symbolic derivation holds for any serial chain, not just the bundled
//! robots: random DH robots (both conventions, revolute and prismatic joints,
//! general twists, off-axis centres of mass, non-diagonal inertias, tool
//! frames) and random general chains (any placement, any unit axis, as URDF
//! gives them), with armature and friction on some joints, are derived, their
//! graphs evaluated, and every output compared with the numeric reference;
//! the functions on lanes are evaluated lane by lane against their columns.
//! The DH front end itself is checked against the DH matrices of its
//! convention, by the tool pose and by the energies of the links.

use nalgebra::{DMatrix, DVector, Matrix3, Matrix4, Vector3};
use projdyn_codegen::chain::Chain;
use projdyn_codegen::derive::derivatives::LANES;
use projdyn_codegen::derive::{derive, Derivation};
use projdyn_codegen::functions::Function;
use projdyn_codegen::graph::SymbolSource;
use projdyn_codegen::parse::{dh::chain_from_dh, Convention, DhRow, JointKind, Robot};
use projdyn_codegen::reference;
use projdyn_tests::chains::{random_chain, random_dh_chain, random_robot};
use projdyn_tests::{relative_error, Rng};

fn check(chain: &Chain, seed: u64) {
    let n = chain.dof();
    let derivation = derive(chain);
    let out = &derivation.outputs;
    let (kin, dyn_, fwd) = (
        out.kinematics.as_ref().unwrap(),
        out.dynamics.as_ref().unwrap(),
        out.forward.as_ref().unwrap(),
    );
    let (inv, at_fd) = (
        out.inverse_derivatives.as_ref().unwrap(),
        out.forward_derivatives.as_ref().unwrap(),
    );
    let jd = out.jacobian_derivative.as_ref().unwrap();
    let mut rng = Rng::new(seed ^ 0xabcdef);
    for state in 0..20 {
        let q = DVector::from_fn(n, |_, _| rng.uniform(-3.0, 3.0));
        let qd = DVector::from_fn(n, |_, _| rng.uniform(-2.0, 2.0));
        let qdd = DVector::from_fn(n, |_, _| rng.uniform(-2.0, 2.0));
        // The torque that gives qdd: forward dynamics must return qdd for it.
        let tau = reference::inverse_dynamics(chain, &q, &qd, &qdd);
        let symbols: Vec<f64> = q
            .iter()
            .chain(qd.iter())
            .chain(qdd.iter())
            .chain(tau.iter())
            .copied()
            .collect();
        let values = derivation.graph.evaluate(&symbols);
        let at = |ids: &[projdyn_codegen::graph::Id]| {
            ids.iter()
                .map(|id| values[id.index()])
                .collect::<Vec<f64>>()
        };
        let row_major = |m: &DMatrix<f64>| m.transpose().as_slice().to_vec();
        let fk = reference::forward_kinematics(chain, &q);
        let m = reference::mass_matrix(chain, &q);
        let cases: [(&str, Vec<f64>, Vec<f64>); 8] = [
            (
                "forward_kinematics",
                at(&kin.forward_kinematics.concat()),
                fk.transpose().as_slice().to_vec(),
            ),
            (
                "jacobian",
                at(&kin.jacobian.concat()),
                reference::jacobian(chain, &q).as_slice().to_vec(),
            ),
            (
                "jacobian_dot_qd",
                at(&kin.jacobian_dot_qd),
                reference::jacobian_dot_qd(chain, &q, &qd)
                    .as_slice()
                    .to_vec(),
            ),
            (
                "mass_matrix",
                at(&dyn_.mass_matrix.concat()),
                row_major(&reference::mass_matrix(chain, &q)),
            ),
            (
                "coriolis",
                at(&dyn_.coriolis),
                reference::coriolis(chain, &q, &qd).as_slice().to_vec(),
            ),
            (
                "gravity",
                at(&dyn_.gravity),
                reference::gravity(chain, &q).as_slice().to_vec(),
            ),
            (
                "friction",
                at(&dyn_.friction),
                reference::friction(chain, &qd).as_slice().to_vec(),
            ),
            (
                "inverse_dynamics",
                at(&dyn_.inverse_dynamics),
                tau.as_slice().to_vec(),
            ),
        ];
        // Solving with M loses up to cond(M) more: the random inertias reach
        // condition numbers of 1e4, so these two are held to 1e-8.
        let m_inverse = m.clone().try_inverse().unwrap();
        let solves: [(&str, Vec<f64>, Vec<f64>); 2] = [
            (
                "forward_dynamics",
                at(&fwd.forward_dynamics),
                qdd.as_slice().to_vec(),
            ),
            (
                "mass_matrix_inverse",
                at(&fwd.mass_matrix_inverse.concat()),
                row_major(&m_inverse),
            ),
        ];
        // d tau / d q and d tau / d qd against central differences of the reference.
        let h = 1e-6;
        let along = (reference::jacobian(chain, &(&q + &qd * h))
            - reference::jacobian(chain, &(&q - &qd * h)))
            / (2.0 * h);
        let (error, entry) = relative_error(&at(&jd.concat()), along.as_slice());
        assert!(
            error < 1e-6,
            "random chain seed {seed} ({n} joints): J-dot: state {state}: entry {entry} off by {error:.2e}"
        );
        for j in 0..n {
            let unit = DVector::from_fn(n, |k, _| if k == j { h } else { 0.0 });
            let by_q = (reference::inverse_dynamics(chain, &(&q + &unit), &qd, &qdd)
                - reference::inverse_dynamics(chain, &(&q - &unit), &qd, &qdd))
                / (2.0 * h);
            let by_qd = (reference::inverse_dynamics(chain, &q, &(&qd + &unit), &qdd)
                - reference::inverse_dynamics(chain, &q, &(&qd - &unit), &qdd))
                / (2.0 * h);
            for (what, ids, want) in [
                ("d tau / d q", &inv.dq[j], by_q),
                ("d tau / d qd", &inv.dqd[j], by_qd),
            ] {
                let (error, entry) = relative_error(&at(ids), want.as_slice());
                assert!(
                    error < 1e-6,
                    "random chain seed {seed} ({n} joints): {what} column {j}: state {state}: entry {entry} off by {error:.2e}"
                );
            }
        }
        // Forward dynamics' derivatives: d tau at qdd = forward_dynamics is
        // d tau at this qdd (forward dynamics returns it for this tau), and
        // -M^-1 times it matches central differences of forward dynamics
        // from the reference's M and h, held to 1e-5 for cond(M) as above.
        let forward = |q: &DVector<f64>, qd: &DVector<f64>| {
            let h = reference::inverse_dynamics(chain, q, qd, &DVector::zeros(n));
            reference::mass_matrix(chain, q)
                .lu()
                .solve(&(&tau - h))
                .unwrap()
        };
        for j in 0..n {
            let unit = DVector::from_fn(n, |k, _| if k == j { h } else { 0.0 });
            let by_q = (forward(&(&q + &unit), &qd) - forward(&(&q - &unit), &qd)) / (2.0 * h);
            let by_qd = (forward(&q, &(&qd + &unit)) - forward(&q, &(&qd - &unit))) / (2.0 * h);
            for (what, ids, dtau, want) in [
                ("d qdd / d q", &at_fd.dtau_dq[j], &inv.dq[j], by_q),
                ("d qdd / d qd", &at_fd.dtau_dqd[j], &inv.dqd[j], by_qd),
            ] {
                let at_forward_dynamics = DVector::from_vec(at(ids));
                let d_qdd = -(&m_inverse * &at_forward_dynamics);
                for (against, got, want, tolerance) in [
                    (
                        "d tau at qdd",
                        at_forward_dynamics.as_slice(),
                        at(dtau),
                        1e-8,
                    ),
                    (
                        "central differences",
                        d_qdd.as_slice(),
                        want.as_slice().to_vec(),
                        1e-5,
                    ),
                ] {
                    let (error, entry) = relative_error(got, &want);
                    assert!(
                        error < tolerance,
                        "random chain seed {seed} ({n} joints): {what} column {j} against {against}: state {state}: entry {entry} off by {error:.2e}"
                    );
                }
            }
        }
        for (function, got, want) in solves {
            let (error, entry) = relative_error(&got, &want);
            assert!(
                error < 1e-8,
                "random chain seed {seed} ({n} joints): {function}: state {state}: entry {entry} off by {error:.2e}"
            );
        }
        for (function, got, want) in cases {
            let (error, entry) = relative_error(&got, &want);
            assert!(
                error < 1e-10,
                "random chain seed {seed} ({n} joints, {}): {function}: state {state}: entry {entry} off by {error:.2e}\n got  {got:?}\n want {want:?}",
                chain.origin.name()
            );
        }
        if state < 3 {
            lanes_are_the_columns(&derivation, [&q, &qd, &qdd, &tau], seed);
        }
    }
}

/// Every function the emitter may put on lanes, its entries as the
/// emitter takes them (`Function::entries` at cost 1) evaluated lane by
/// lane, against its outputs in columns: the seeds (the joint coordinates,
/// the regressors' parameters) are in the right lanes and the right groups.
/// The parameter symbols get NaN: no column may read them.
fn lanes_are_the_columns(derivation: &Derivation, inputs: [&DVector<f64>; 4], seed: u64) {
    let n = inputs[0].len();
    let on_lane = |lane: usize| {
        let symbols: Vec<f64> = derivation
            .graph
            .symbols()
            .iter()
            .map(|symbol| match symbol.source {
                SymbolSource::Input { vector, index } => {
                    let k = ["q", "qd", "qdd", "tau"].iter().position(|&v| v == vector);
                    k.map_or(f64::NAN, |k| inputs[k][index])
                }
                SymbolSource::Lane { lane: l } => f64::from(u8::from(l == lane)),
                SymbolSource::Parameter => f64::NAN,
            })
            .collect();
        derivation.graph.evaluate(&symbols)
    };
    let lanes: Vec<Vec<f64>> = (0..LANES).map(on_lane).collect();
    for function in [
        Function::InverseDynamicsDerivatives,
        Function::ForwardDynamicsDerivatives,
        Function::Regressor,
        Function::BaseRegressor,
        Function::PayloadRegressor,
    ] {
        let (Some(entries), Some(columns)) = (
            function.entries(derivation, 1),
            function.outputs(derivation),
        ) else {
            panic!("{}: not derived", function.name());
        };
        let got: Vec<f64> = entries
            .iter()
            .map(|e| lanes[e.lane.unwrap_or(0)][e.node.index()])
            .collect();
        let want: Vec<f64> = columns.iter().map(|id| lanes[0][id.index()]).collect();
        let (error, entry) = relative_error(&got, &want);
        assert!(
            error < 1e-12,
            "random chain seed {seed} ({n} joints): {} on lanes: entry {entry} off by {error:.2e}",
            function.name()
        );
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig { cases: 96, failure_persistence: None, ..Default::default() })]
    #[test]
    fn random_dh_chains_agree_with_the_reference(seed in proptest::prelude::any::<u64>(), n in 1usize..=7) {
        check(&random_dh_chain(seed, n), seed);
    }

    #[test]
    fn random_general_chains_agree_with_the_reference(seed in proptest::prelude::any::<u64>(), n in 1usize..=7) {
        check(&random_chain(seed, n), seed);
    }

    #[test]
    fn the_dh_front_end_places_frames_and_links_as_the_dh_matrices_do(seed in proptest::prelude::any::<u64>(), n in 1usize..=6) {
        dh_front_end_matches_dh_matrices(&random_robot(seed, n), seed);
    }
}

/// The longer chains, 8 to 12 joints, beyond the property tests' 7.
#[ignore = "slow tier: cargo test --workspace -- --ignored"]
#[test]
fn chains_of_eight_to_twelve_joints_agree_with_the_reference() {
    for n in 8..=12 {
        check(&random_dh_chain(n as u64, n), n as u64);
        check(&random_chain(n as u64, n), n as u64);
    }
}

/// The DH matrix of one row with the joint variable added (the convention's
/// textbook form, written out: independent of the front end's composition).
fn dh_matrix(row: &DhRow, kind: JointKind, q: f64, convention: Convention) -> Matrix4<f64> {
    let (theta, d) = match kind {
        JointKind::Revolute => (row.theta + q, row.d),
        JointKind::Prismatic => (row.theta, row.d + q),
    };
    let (st, ct) = theta.sin_cos();
    let (sa, ca) = row.alpha.sin_cos();
    let a = row.a;
    #[rustfmt::skip]
    let t = match convention {
        // Rz(theta) Tz(d) Tx(a) Rx(alpha)
        Convention::Standard => Matrix4::new(
            ct, -st * ca, st * sa, a * ct,
            st, ct * ca, -ct * sa, a * st,
            0.0, sa, ca, d,
            0.0, 0.0, 0.0, 1.0,
        ),
        // Rx(alpha) Tx(a) Rz(theta) Tz(d)
        Convention::Modified => Matrix4::new(
            ct, -st, 0.0, a,
            st * ca, ct * ca, -sa, -sa * d,
            st * sa, ct * sa, ca, ca * d,
            0.0, 0.0, 0.0, 1.0,
        ),
    };
    t
}

/// Link frame i of the table (DH frame i of the convention), and the tool frame.
fn dh_frames(robot: &Robot, q: &DVector<f64>) -> (Vec<Matrix4<f64>>, Matrix4<f64>) {
    let mut t = Matrix4::identity();
    let mut frames = Vec::new();
    for (i, joint) in robot.joints.iter().enumerate() {
        t *= dh_matrix(&joint.dh, joint.kind, q[i], robot.convention);
        frames.push(t);
    }
    let tool = robot
        .tool
        .map(|row| dh_matrix(&row, JointKind::Revolute, 0.0, robot.convention))
        .unwrap_or_else(Matrix4::identity);
    (frames, t * tool)
}

/// Kinetic and potential energy of the links at (q, qd), from the DH frames:
/// each link's centre of mass and orientation, their rates by central
/// differences along qd.
fn dh_energies(robot: &Robot, q: &DVector<f64>, qd: &DVector<f64>) -> (f64, f64) {
    let h = 1e-6;
    let (now, _) = dh_frames(robot, q);
    let (ahead, _) = dh_frames(robot, &(q + qd * h));
    let (behind, _) = dh_frames(robot, &(q - qd * h));
    let gravity = Vector3::from(robot.gravity);
    let (mut kinetic, mut potential) = (0.0, 0.0);
    for (i, joint) in robot.joints.iter().enumerate() {
        let link = &joint.link;
        let com = |t: &Matrix4<f64>| (t * Vector3::from(link.com).push(1.0)).xyz();
        let rotation = |t: &Matrix4<f64>| t.fixed_view::<3, 3>(0, 0).into_owned();
        let v = (com(&ahead[i]) - com(&behind[i])) / (2.0 * h);
        let r = rotation(&now[i]);
        let w_skew = (rotation(&ahead[i]) - rotation(&behind[i])) / (2.0 * h) * r.transpose();
        let w = Vector3::new(w_skew[(2, 1)], w_skew[(0, 2)], w_skew[(1, 0)]);
        let inertia = r * Matrix3::from_fn(|a, b| link.inertia[a][b]) * r.transpose();
        kinetic += 0.5 * link.mass * v.norm_squared() + 0.5 * w.dot(&(inertia * w));
        potential -= link.mass * gravity.dot(&com(&now[i]));
    }
    (kinetic, potential)
}

/// The chain's tool pose is the DH product; its M gives the links' kinetic
/// energy, 1/2 qd' M qd; its g is the gradient of their potential energy.
fn dh_front_end_matches_dh_matrices(robot: &Robot, seed: u64) {
    let chain = chain_from_dh(robot, "random");
    let n = chain.dof();
    let mut rng = Rng::new(seed ^ 0x5eed);
    let q = DVector::from_fn(n, |_, _| rng.uniform(-3.0, 3.0));
    let qd = DVector::from_fn(n, |_, _| rng.uniform(-2.0, 2.0));
    let (_, tool) = dh_frames(robot, &q);
    let pose = reference::forward_kinematics(&chain, &q);
    assert!(
        (pose - tool).abs().max() < 1e-12,
        "seed {seed}: tool pose {pose} against the DH product {tool}"
    );
    let armature: f64 = chain
        .bodies
        .iter()
        .zip(qd.iter())
        .map(|(b, v)| b.actuator.armature * v * v)
        .sum();
    let m = reference::mass_matrix(&chain, &q);
    let kinetic = 0.5 * (qd.dot(&(&m * &qd)) - armature);
    let (want, _) = dh_energies(robot, &q, &qd);
    assert!(
        (kinetic - want).abs() < 1e-6 * want.abs().max(1.0),
        "seed {seed}: kinetic energy {kinetic} against {want} from the DH frames"
    );
    let g = reference::gravity(&chain, &q);
    for i in 0..n {
        let h = 1e-6;
        let mut step = DVector::zeros(n);
        step[i] = h;
        let up = dh_energies(robot, &(&q + &step), &qd).1;
        let down = dh_energies(robot, &(&q - &step), &qd).1;
        let gradient = (up - down) / (2.0 * h);
        assert!(
            (g[i] - gradient).abs() < 1e-6 * gradient.abs().max(1.0),
            "seed {seed}: g[{i}] = {} against the potential's gradient {gradient}",
            g[i]
        );
    }
}
