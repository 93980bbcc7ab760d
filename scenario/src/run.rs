//! Runs a [`Scenario`]: takes the plant (a generated robot, or one compiled
//! from its file) and the controller's model (the plant's own, or another),
//! builds the constraint and the law, and steps `projdyn::sim` for the
//! duration, recording every sample.
//!
//! ```text
//!   each sample t:  d = evaluate(model, measured state)  projected dynamics, the controller's model
//!                   tau = law(d, reference(t), Gamma_c_hat[t - dt])
//!                   sim.step(tau)                        the plant, RK4, projection
//!                   Gamma_c_hat[t] = estimate(d, applied torque)    (control.md §6, 2.15)
//! ```

use crate::error::{Error, ErrorKind};
use crate::format::{
    Anchor, ConstraintSpec, ForceSpec, Law, PlantFriction, RobotSource, Scenario, Signal,
};
use crate::models;
use crate::passive::{self, Forecast};
use crate::record::{Recording, RowSink, Sample, MAX_STEPS};
use crate::trajectory::Trajectory;
use nalgebra::Const;
use nalgebra::{Matrix3, SVector, Vector3};
use projdyn::constraint::{
    Constraint, ConstraintState, FixedJoint, ToolPlane, ToolPoint, Unconstrained,
};
use projdyn::control::*;
use projdyn::estimation::ForceEstimate;
use projdyn::friction::JointFriction;
use projdyn::kinematics::ToolKinematics;
use projdyn::sim::{CurrentLimit, LimitKind, SimConfig, Simulator, StepReport};
use projdyn::{ConstrainedDynamics, ConstraintInertia, Options, RobotModel};
use std::sync::Arc;

/// Simulates `scenario`, calling `progress` with the fraction done.
///
/// # Errors
/// [`ErrorKind::Simulation`] with the time and the runtime's error when a
/// law has no solution or the state diverges; [`ErrorKind::Invalid`] for a
/// constraint the robot cannot start on.
pub fn run(scenario: &Scenario, progress: &mut dyn FnMut(f64)) -> Result<Recording, Error> {
    run_streaming(scenario, progress, &mut |_, _| {}, &mut |_| {})
}

/// [`run`], handing each output sample (one every `output_dt`) to `rows` as
/// the run goes, with the recording so far (for its CSV header): how the CLI
/// streams `series.csv` to disk while keeping only a plot's worth of samples.
/// `warn` hears, before the first step, what the start shows may go wrong
/// (a passive joint's forecast, docs/control.md §5.5).
///
/// # Errors
/// As [`run`].
pub fn run_streaming(
    scenario: &Scenario,
    progress: &mut dyn FnMut(f64),
    rows: &mut RowSink,
    warn: &mut dyn FnMut(&str),
) -> Result<Recording, Error> {
    let mut watch = Watch {
        progress,
        rows,
        warn,
    };
    let plant = models::plant(scenario)?;
    let controller = models::controller(scenario, plant.as_ref())?;
    if let RobotSource::Bundled(name) = &scenario.robot {
        macro_rules! bundled {
            ($module:ident, $type:ident, $file:literal) => {
                if name == stringify!($module) {
                    return with_models::<{ projdyn_robots::$module::DOF }>(
                        &projdyn_robots::$module::$type,
                        controller,
                        scenario,
                        &mut watch,
                    );
                }
            };
        }
        projdyn_robots::for_each_robot!(bundled);
    }
    let Some(plant) = plant else {
        let message = format!("unknown robot `{}`", scenario.robot.label());
        return Err(Error::invalid(&scenario.file, "robot", message));
    };
    // One copy of the loop per joint count, for generated and compiled robots alike.
    let dof = plant.dof();
    projdyn_jit::with_joint_count!(dof, N => {
        let typed = typed::<N>(plant, scenario, "robot")?;
        with_models::<N>(&typed, controller, scenario, &mut watch)
    }, _ => Err(Error::invalid(
        &scenario.file,
        "robot",
        format!("{} has {dof} joints; a scenario runs robots of 1 to {MAX_DOF}", scenario.robot.label()),
    )))
}

/// The most joints a scenario's robot may have: each count is one copy of
/// the simulation loop and the laws in the binary.
pub const MAX_DOF: usize = projdyn_jit::MAX_TYPED_DOF;

/// A compiled robot as a model of `N` joints.
fn typed<const N: usize>(
    robot: Arc<projdyn_jit::Robot>,
    s: &Scenario,
    field: &str,
) -> Result<projdyn_jit::Typed<N>, Error> {
    projdyn_jit::Typed::<N>::new(robot).map_err(|e| Error::invalid(&s.file, field, e.to_string()))
}

/// The plant and the controller's model (the plant's own unless given).
#[derive(Clone, Copy)]
struct Models<'a, const N: usize> {
    plant: &'a dyn RobotModel<N>,
    controller: &'a dyn RobotModel<N>,
}

fn with_models<const N: usize>(
    plant: &dyn RobotModel<N>,
    controller: Option<Arc<projdyn_jit::Robot>>,
    s: &Scenario,
    watch: &mut Watch,
) -> Result<Recording, Error> {
    let model = controller.map(|c| typed::<N>(c, s, "model")).transpose()?;
    let controller = match &model {
        Some(model) => model as &dyn RobotModel<N>,
        None => plant,
    };
    with_constraint(Models { plant, controller }, s, watch)
}

/// What a run reports as it goes: its progress, and each output sample.
struct Watch<'a> {
    progress: &'a mut dyn FnMut(f64),
    rows: &'a mut RowSink<'a>,
    warn: &'a mut dyn FnMut(&str),
}

/// The constraint is the plant's (where its tool starts, for `start`).
fn with_constraint<const N: usize>(
    model: Models<N>,
    s: &Scenario,
    watch: &mut Watch,
) -> Result<Recording, Error> {
    let q0 = SVector::<f64, N>::from_column_slice(&s.q0);
    let start = ToolKinematics::evaluate(&model.plant, &q0, &SVector::zeros()).position();
    let invalid = |e: projdyn::Error| Error::invalid(&s.file, "constraint", e.to_string());
    match &s.constraint {
        ConstraintSpec::None => simulate::<_, N, 0>(model, Unconstrained, s, watch),
        ConstraintSpec::Plane { normal, offset, .. } => {
            let n = Vector3::from(*normal);
            let offset = match offset {
                Anchor::Value(v) => *v,
                Anchor::Start => n.dot(&start),
            };
            simulate::<_, N, 1>(model, ToolPlane::new(n, offset).map_err(invalid)?, s, watch)
        }
        ConstraintSpec::Point(target) => {
            let target = target.map_or(start, Vector3::from);
            simulate::<_, N, 3>(model, ToolPoint::new(target), s, watch)
        }
        ConstraintSpec::Joint { index, value } => {
            let value = match value {
                Anchor::Value(v) => *v,
                Anchor::Start => q0[*index],
            };
            simulate::<_, N, 1>(
                model,
                FixedJoint::<N>::new(*index, value).map_err(invalid)?,
                s,
                watch,
            )
        }
    }
}

/// The desired values of one sample: the joint reference (the state itself
/// under a task law), the desired coordinates of the linear task axes and
/// the task error e (one per task axis, m or rad; task laws).
struct Desired<const N: usize> {
    joint: JointReference<N>,
    x: Vec<f64>,
    task_error: Vec<f64>,
    /// The passive joints' coupling (task laws with passive joints, §5.5).
    coupling: Option<f64>,
}

/// Gamma_d of the scenario at this state: Jc^T lambda_d, or the joint
/// torques as given (not yet projected), or zero without a force law.
fn desired_force<const N: usize, const K: usize>(
    s: &Scenario,
    d: &ConstrainedDynamics<N, K>,
) -> SVector<f64, N> {
    match &s.force {
        Some(ForceSpec::Lambda(l)) => {
            d.constraint.Jc.transpose() * SVector::<f64, K>::from_column_slice(l)
        }
        Some(ForceSpec::Joint(g)) => SVector::from_column_slice(g),
        None => SVector::zeros(),
    }
}

/// The joint reference at `t`, a `solve` joint put on the constraint.
fn joint_reference<
    R: RobotModel<N>,
    C: Constraint<N, Rows = Const<K>>,
    const N: usize,
    const K: usize,
>(
    model: &R,
    constraint: &C,
    signals: &[Signal],
    t: f64,
    guess: &SVector<f64, N>,
) -> Desired<N> {
    let at = |t: f64| -> [SVector<f64, N>; 3] {
        let mut out = [SVector::zeros(); 3];
        for (i, signal) in signals.iter().enumerate() {
            let v = signal.at(t);
            for (o, value) in out.iter_mut().zip(v) {
                o[i] = value;
            }
        }
        out
    };
    let [mut q, mut qd, mut qdd] = at(t);
    if let Some(j) = signals.iter().position(|s| *s == Signal::Solve) {
        // Central differences of the solved joint give its velocity and acceleration.
        let h = 1e-4;
        let solved = |t: f64| solve_joint::<R, C, N, K>(model, constraint, &at(t)[0], j, guess[j]);
        let (before, now, after) = (solved(t - h), solved(t), solved(t + h));
        q[j] = now;
        qd[j] = (after - before) / (2.0 * h);
        qdd[j] = (after - 2.0 * now + before) / (h * h);
    }
    Desired {
        joint: JointReference { q, qd, qdd },
        x: vec![],
        task_error: vec![],
        coupling: None,
    }
}

/// The joint reference at `t` from a trajectory file.
fn followed<const N: usize>(trajectory: &Trajectory, t: f64) -> Desired<N> {
    let [q, qd, qdd] = trajectory
        .at(t)
        .map(|x| SVector::<f64, N>::from_column_slice(&x));
    Desired {
        joint: JointReference { q, qd, qdd },
        x: vec![],
        task_error: vec![],
        coupling: None,
    }
}

/// Newton on joint `j` alone so that the one-row constraint holds at `q`.
fn solve_joint<
    R: RobotModel<N>,
    C: Constraint<N, Rows = Const<K>>,
    const N: usize,
    const K: usize,
>(
    model: &R,
    constraint: &C,
    q: &SVector<f64, N>,
    j: usize,
    guess: f64,
) -> f64 {
    let mut q = *q;
    q[j] = guess;
    for _ in 0..50 {
        let tool = ToolKinematics::evaluate(model, &q, &SVector::zeros());
        let c = ConstraintState::<N, K>::evaluate(constraint, &tool);
        let slope = c.Jc[(0, j)];
        if c.phi[0].abs() < 1e-14 || slope.abs() < 1e-12 {
            break;
        }
        q[j] -= c.phi[0] / slope;
    }
    q[j]
}

/// A law ready to run: the torque for a state, a time and the previous estimate.
type Step<'a, const N: usize, const K: usize> = Box<
    dyn FnMut(
            &ConstrainedDynamics<N, K>,
            f64,
            &SVector<f64, N>,
        ) -> Result<(SVector<f64, N>, Desired<N>), projdyn::Error>
        + 'a,
>;

fn law<'a, R: RobotModel<N>, C: Constraint<N, Rows = Const<K>>, const N: usize, const K: usize>(
    model: &'a R,
    constraint: &'a C,
    s: &'a Scenario,
    actuation: Actuation<N>,
) -> Result<Step<'a, N, K>, Error> {
    let gains = JointGains::uniform(s.kp, s.kd);
    let motion = JointMotion { gains, actuation };
    let mut guess = SVector::<f64, N>::from_column_slice(&s.q0);
    let mut reference = move |t: f64| {
        if let Some(trajectory) = &s.joint_trajectory {
            return followed(trajectory, t);
        }
        let desired =
            joint_reference::<R, C, N, K>(model, constraint, &s.joint_reference, t, &guess);
        guess = desired.joint.q;
        desired
    };
    Ok(match s.law {
        Law::JointMotion => Box::new(move |d, t, _| {
            let desired = reference(t);
            Ok((motion.compute(d, &desired.joint)?, desired))
        }),
        Law::JointHybrid => Box::new(move |d, t, estimate| {
            let desired = reference(t);
            let law = JointHybrid {
                motion,
                G_f: s.force_gain,
            };
            let r = JointHybridReference {
                motion: desired.joint,
                Gamma_d: desired_force(s, d),
                Gamma_c_hat: *estimate,
            };
            Ok((law.compute(d, &r)?, desired))
        }),
        Law::ForcePriority => Box::new(move |d, t, estimate| {
            let desired = reference(t);
            // The free directions carry the joint-space motion law toward the reference.
            let free = JointMotion {
                gains,
                actuation: Actuation::full(),
            };
            let law = ForcePriority::new(s.force_gain, actuation);
            let r = ForcePriorityReference {
                Gamma_d: desired_force(s, d),
                Gamma_c_hat: *estimate,
                Gamma_free: free.compute(d, &desired.joint)?,
            };
            Ok((law.compute(d, &r)?, desired))
        }),
        Law::TaskMotion | Law::TaskHybrid => return task_law(model, s, actuation),
    })
}

/// A task law's step, for as many task axes as the scenario has.
fn task_law<'a, R: RobotModel<N>, const N: usize, const K: usize>(
    model: &R,
    s: &'a Scenario,
    actuation: Actuation<N>,
) -> Result<Step<'a, N, K>, Error> {
    let q0 = SVector::from_column_slice(&s.q0);
    let start = ToolKinematics::evaluate(model, &q0, &SVector::zeros());
    let orientation = s
        .orientation
        .map_or(start.rotation(), |r| Matrix3::from_fn(|i, j| r[i][j]));
    let task = TaskLaw {
        s,
        actuation,
        orientation,
    };
    match s.task_axes.len() {
        1 => task.step::<K, 1>(),
        2 => task.step::<K, 2>(),
        3 => task.step::<K, 3>(),
        4 => task.step::<K, 4>(),
        5 => task.step::<K, 5>(),
        _ => task.step::<K, 6>(),
    }
}

/// What a task law's step is built from: the scenario, its passive joints
/// and R_d (the scenario's, or the tool's at the start).
struct TaskLaw<'a, const N: usize> {
    s: &'a Scenario,
    actuation: Actuation<N>,
    orientation: Matrix3<f64>,
}

impl<'a, const N: usize> TaskLaw<'a, N> {
    fn step<const K: usize, const M: usize>(self) -> Result<Step<'a, N, K>, Error> {
        let TaskLaw {
            s,
            actuation,
            orientation,
        } = self;
        let mut axes = [0; M];
        axes.copy_from_slice(&s.task_axes);
        let task = TaskSpace::axes(axes)
            .map_err(|e| Error::invalid(&s.file, "controller.task", e.to_string()))?;
        let posture = s.posture.as_ref().map(|p| {
            let q = p.q.as_deref().unwrap_or(&s.q0);
            Posture::hold(SVector::from_column_slice(q), p.kp, p.kd)
        });
        let motion = TaskMotion {
            task,
            gains: TaskGains::uniform(s.kp, s.kd),
            actuation,
            posture,
        };
        // The signals follow the linear axes in order; rotations hold R_d.
        let reference = move |t: f64| {
            let mut r = TaskReference::<M>::hold(SVector::zeros()).with_orientation(orientation);
            let linear = (0..M).filter(|i| !s.is_angular(*i));
            for (i, signal) in linear.zip(&s.task_reference) {
                let [x, xd, xdd] = signal.at(t);
                (r.x[i], r.xd[i], r.xdd[i]) = (x, xd, xdd);
            }
            r
        };
        let desired = move |r: &TaskReference<M>, d: &ConstrainedDynamics<N, K>| Desired {
            joint: JointReference {
                q: *d.q(),
                qd: *d.qd(),
                qdd: SVector::zeros(),
            },
            x: (0..M)
                .filter(|i| !s.is_angular(*i))
                .map(|i| r.x[i])
                .collect(),
            task_error: task.error(d, r).iter().copied().collect(),
            coupling: (!motion.actuation.is_full()).then(|| coupling(&motion, d)),
        };
        Ok(match s.law {
            Law::TaskHybrid => Box::new(move |d, t, estimate| {
                let r = reference(t);
                let f_d = match &s.force {
                    Some(ForceSpec::Lambda(l)) => SVector::<f64, K>::from_column_slice(l),
                    _ => SVector::zeros(),
                };
                let law = TaskHybrid {
                    motion,
                    K_f: s.force_gain,
                };
                let tau = law.compute(
                    d,
                    &TaskHybridReference {
                        motion: r,
                        F_d: f_d,
                        Gamma_c_hat: *estimate,
                    },
                )?;
                Ok((tau, desired(&r, d)))
            }),
            _ => Box::new(move |d, t, _| {
                let r = reference(t);
                Ok((motion.compute(d, &r)?, desired(&r, d)))
            }),
        })
    }
}

/// Why a task law with passive joints cannot be run within the robot's
/// limits, if the start shows it (docs/control.md §5.5): the forecast's
/// runaway joint, or a target that a joint with conserved momentum would
/// have to swim to.
fn refusal<R: RobotModel<N>, const N: usize>(
    model: &R,
    s: &Scenario,
    forecast: &Forecast,
    q0: &SVector<f64, N>,
) -> Option<String> {
    if forecast.refuses() {
        return Some(forecast.describe());
    }
    let held = passive::cyclic(model, &s.passive);
    if held.is_empty() {
        return None;
    }
    let target: Vec<f64> = s
        .task_reference
        .iter()
        .map(|signal| signal.at(s.duration)[0])
        .collect();
    let start = ToolKinematics::evaluate(model, q0, &SVector::zeros());
    let orientation = s
        .orientation
        .map_or(start.rotation(), |r| Matrix3::from_fn(|i, j| r[i][j]));
    let gap = passive::reach_with_held(model, &s.task_axes, &target, &orientation, &held, q0);
    (gap > passive::REACH_TOLERANCE).then(|| {
        let name = model.joint_names()[0];
        format!(
            "joint 1 ({name}) is passive about the direction of gravity, so the arm's momentum about it stays zero and it turns only as a side effect of the other joints' motion, which this law does not plan; with joint 1 held at its start the other joints come no nearer to the target than {gap:.3e} (m, or rad on a rotation axis) (docs/control.md 5.5)"
        )
    })
}

/// The passive joints' coupling, sigma_min(J*) / sigma_min(J)
/// (docs/control.md §5.5): J* is the task Jacobian the actuated joints see
/// with the passive ones moving as their zero torque makes them (J* = J
/// when all are actuated); near 0, a task direction is out of their reach.
fn coupling<const N: usize, const M: usize, const K: usize>(
    motion: &TaskMotion<N, M>,
    d: &ConstrainedDynamics<N, K>,
) -> f64 {
    let full = TaskMotion {
        actuation: Actuation::full(),
        ..*motion
    };
    let (passive, actuated) = (motion.coupling(d), full.coupling(d));
    if actuated > 0.0 {
        passive / actuated
    } else {
        0.0
    }
}

/// The control steps of a run: at least one, at most [`MAX_STEPS`].
fn step_count(s: &Scenario) -> Result<usize, Error> {
    let steps = (s.duration / s.dt).round();
    if steps < 1.0 {
        let message = format!(
            "the run ({:?} s) is shorter than one step (dt = {:?} s): nothing would be simulated",
            s.duration, s.dt
        );
        return Err(Error::invalid(&s.file, "duration", message));
    }
    if steps > MAX_STEPS as f64 {
        let message = format!(
            "{:?} s at dt = {:?} s is {steps:.3e} steps; a run takes at most {MAX_STEPS} (raise dt or shorten the run)",
            s.duration, s.dt
        );
        return Err(Error::invalid(&s.file, "duration", message));
    }
    Ok(steps as usize)
}

/// Runs the loop: the plant in the simulator, the controller's model in
/// the projected dynamics the law computes from and in the reference (which
/// solves joints onto the constraint); the constraint, a small `Copy`
/// value, shared by both.
fn simulate<C: Constraint<N, Rows = Const<K>> + Copy, const N: usize, const K: usize>(
    models: Models<N>,
    constraint: C,
    s: &Scenario,
    watch: &mut Watch,
) -> Result<Recording, Error> {
    let mut actuation = Actuation::<N>::with_passive(&s.passive)
        .map_err(|e| Error::invalid(&s.file, "passive", e.to_string()))?;
    actuation.compensation = s.compensation;
    let friction = match &s.plant_friction {
        PlantFriction::Model => None,
        PlantFriction::Joints(joints) => Some(core::array::from_fn(|i| {
            let [viscous, coulomb, offset] = joints[i];
            JointFriction::new(viscous, coulomb, offset)
        })),
    };
    let mut config = SimConfig {
        dt: s.dt,
        actuation,
        friction,
        limits: s.limits,
        ..SimConfig::default()
    };
    if let Some((kt, channel, total)) = &s.saturation {
        let limit = CurrentLimit::new(SVector::from_column_slice(kt), *channel, *total)
            .map_err(|e| Error::invalid(&s.file, "saturation", e.to_string()))?;
        config.current_limit = Some(limit);
    }
    if let Some(noise) = &s.noise {
        config.encoder_noise = noise.encoder;
        config.velocity_filter = noise.filter_wn;
        config.torque_noise = SVector::from_column_slice(&noise.torque);
        config.seed = noise.seed;
    }
    let stopped = |t: f64| {
        move |error: projdyn::Error| Error::at(&s.file, "", ErrorKind::Simulation { t, error })
    };
    let (q0, qd0) = (
        SVector::from_column_slice(&s.q0),
        SVector::from_column_slice(&s.qd0),
    );
    // A start the simulator refuses is a property of the file: bad input.
    let mut sim = Simulator::with_velocity(models.plant, constraint, q0, qd0, config)
        .map_err(|e| Error::invalid(&s.file, "initial", format!("cannot start: {e}")))?;
    let options = Options {
        inertia: if s.aghili {
            ConstraintInertia::Aghili
        } else {
            ConstraintInertia::default()
        },
        ..Options::default()
    };
    let resolved = s.with_start(sim.q().as_slice());
    let model = models.controller;
    let mut step_law = law::<_, C, N, K>(&model, &constraint, &resolved, actuation)?;
    let steps = step_count(s)?;
    let mut recording = Recording::new(s, N, K, steps);
    // A start off the constraint is moved onto it; say where to.
    if (sim.q() - q0).amax() > 1e-9 {
        recording.projected_start = Some(sim.q().as_slice().to_vec());
    }
    let mut estimate = SVector::<f64, N>::zeros();
    if s.reports_coupling() {
        let d = ConstrainedDynamics::evaluate(&model, &constraint, sim.q(), sim.qd(), &options)
            .map_err(stopped(0.0))?;
        let (tau, desired) = step_law(&d, 0.0, &estimate).map_err(stopped(0.0))?;
        let forecast = Forecast::at_start(
            &d,
            &tau,
            desired.coupling.unwrap_or(1.0),
            &model.velocity_limits(),
            &model.joint_names(),
            s.kp,
        );
        recording.refusal = refusal(&model, s, &forecast, sim.q());
        if recording.refusal.is_none() && forecast.warns() {
            (watch.warn)(&format!(
                "the run may leave a speed limit: {}",
                forecast.describe()
            ));
        }
        recording.forecast = Some(forecast);
        if recording.refusal.is_some() {
            return Ok(recording);
        }
    }
    for step in 0..steps {
        let (t, q, qd, tool) = (sim.time(), *sim.q(), *sim.qd(), sim.tool_position());
        let measured = sim.measurement();
        let d =
            ConstrainedDynamics::evaluate(&model, &constraint, &measured.q, &measured.qd, &options)
                .map_err(stopped(t))?;
        let (tau, desired) = step_law(&d, t, &estimate).map_err(stopped(t))?;
        let report = sim.step(&tau).map_err(stopped(t))?;
        let failure = failure(&models.plant, s, &report);
        estimate = ForceEstimate::from_torque(&d, &report.applied).Gamma_c;
        // Per-joint values outside range(I - P) cannot be reached (control.md §4.2).
        let reachable = match &s.force {
            Some(ForceSpec::Joint(_)) => d.I_minus_P * desired_force(s, &d),
            _ => desired_force(s, &d),
        };
        recording.push(
            &mut *watch.rows,
            Sample {
                t,
                q: q.as_slice().to_vec(),
                qd: qd.as_slice().to_vec(),
                q_d: desired.joint.q.as_slice().to_vec(),
                qd_d: desired.joint.qd.as_slice().to_vec(),
                x: [tool.x, tool.y, tool.z],
                x_d: desired.x,
                task_error: desired.task_error,
                coupling: desired.coupling,
                effort_demand: effort_demand(&models.plant.effort_limits(), &tau),
                tau: sim.measurement().tau.as_slice().to_vec(),
                gamma_c: report.plant.Gamma_c.as_slice().to_vec(),
                gamma_c_hat: estimate.as_slice().to_vec(),
                gamma_d: reachable.as_slice().to_vec(),
                lambda: report.plant.lambda.as_slice().to_vec(),
                lambda_d: d.multiplier(&reachable).as_slice().to_vec(),
                tool_force: d.tool_force(&report.plant.Gamma_c).into(),
            },
        );
        if let Some(mut failure) = failure {
            // With passive joints, the coupling is the first suspect.
            if let (Some(here), Some(start)) = (desired.coupling, &recording.forecast) {
                failure.push_str(&format!(
                    "; coupling sigma_min(J*)/sigma_min(J) {here:.2} here, {:.2} at the start (docs/control.md 5.5)",
                    start.coupling
                ));
            }
            recording.failure = Some(failure);
            break;
        }
        if step % 256 == 0 {
            (watch.progress)(step as f64 / steps as f64);
        }
    }
    (watch.progress)(1.0);
    Ok(recording)
}

/// |tau_j| / effort_j per joint, 0 where the joint has no limit.
fn effort_demand<const N: usize>(effort: &[f64; N], tau: &SVector<f64, N>) -> Vec<f64> {
    effort
        .iter()
        .zip(tau.iter())
        .map(|(limit, t)| {
            if limit.is_finite() && *limit > 0.0 {
                t.abs() / limit
            } else {
                0.0
            }
        })
        .collect()
}

/// Why a step ends the run as failed: a joint out of its range (with the
/// limits on), or the tool pulling on a unilateral plane.
fn failure<R: RobotModel<N>, const N: usize, const K: usize>(
    model: &R,
    s: &Scenario,
    report: &StepReport<N, K>,
) -> Option<String> {
    let t = report.t;
    if let Some(exit) = report.limit {
        let name = model.joint_names()[exit.joint];
        let (what, symbol) = match exit.kind {
            LimitKind::Position => ("position", "q"),
            LimitKind::Velocity => ("velocity", "qd"),
        };
        return Some(format!(
            "t = {t:.3} s: joint {} ({name}) left its {what} limit: {symbol} = {}, limit {}",
            exit.joint + 1,
            projdyn_input::number::shown(exit.value, 4),
            projdyn_input::number::exact(exit.bound)
        ));
    }
    let unilateral = matches!(
        s.constraint,
        ConstraintSpec::Plane {
            unilateral: true,
            ..
        }
    );
    if unilateral && report.separating() {
        return Some(format!(
            "t = {t:.3} s: the tool pulls on the unilateral plane (lambda = {:.3e} N > 0): a real contact would separate",
            report.plant.lambda.amax()
        ));
    }
    None
}
