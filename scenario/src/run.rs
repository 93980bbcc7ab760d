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

use crate::controller::{self, with_constraint, Command, ControlLoop, OnConstraint};
use crate::error::{Error, ErrorKind};
use crate::format::{ConstraintSpec, ContactSpec, ForceSpec, PlantFriction, RobotSource, Scenario};
use crate::law::{desired_force, Model};
use crate::models;
use crate::passive::{self, Forecast};
use crate::record::{Recording, RowSink, Sample, MAX_STEPS};
use nalgebra::{Const, Matrix3, SVector};
use projdyn::constraint::Constraint;
use projdyn::constraint::Unconstrained;
use projdyn::friction::JointFriction;
use projdyn::kinematics::ToolKinematics;
use projdyn::sim::{
    Contact, CurrentLimit, LimitKind, PlaneContact, PointContact, SimConfig, Simulator, StepReport,
};
use projdyn::RobotModel;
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
                        Arc::new(&projdyn_robots::$module::$type),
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
        with_models::<N>(Arc::new(typed), controller, scenario, &mut watch)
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
struct Models<'a, const N: usize> {
    plant: &'a (dyn RobotModel<N> + Send + Sync),
    controller: Model<N>,
}

fn with_models<const N: usize>(
    plant: Model<N>,
    controller: Option<Arc<projdyn_jit::Robot>>,
    s: &Scenario,
    watch: &mut Watch,
) -> Result<Recording, Error> {
    let controller: Model<N> = match controller {
        Some(c) => Arc::new(typed::<N>(c, s, "model")?),
        None => plant.clone(),
    };
    let models = Models {
        plant: &*plant,
        controller,
    };
    // The constraint is the plant's (where its tool starts, for `start`).
    with_constraint(&&*plant, s, Run { models, s, watch })
}

/// What a run reports as it goes: its progress, and each output sample.
struct Watch<'a> {
    progress: &'a mut dyn FnMut(f64),
    rows: &'a mut RowSink<'a>,
    warn: &'a mut dyn FnMut(&str),
}

/// The run, continued once its constraint is built.
struct Run<'r, 'w, const N: usize> {
    models: Models<'r, N>,
    s: &'r Scenario,
    watch: &'r mut Watch<'w>,
}

impl<const N: usize> OnConstraint<N> for Run<'_, '_, N> {
    type Out = Recording;
    fn on<C, const K: usize>(self, c: C) -> Result<Recording, Error>
    where
        C: Constraint<N, Rows = Const<K>> + Copy + Send + Sync + 'static,
    {
        simulate::<C, N, K>(self.models, c, self.s, self.watch)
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
    let start = ToolKinematics::evaluate(model, q0, &SVector::zeros());
    let p = start.position();
    let target: Vec<f64> = match &s.task_trajectory {
        Some(trajectory) => trajectory.at(s.duration)[0].clone(),
        None => s
            .with_tool_start(&[p.x, p.y, p.z])
            .task_reference
            .iter()
            .map(|signal| signal.at(s.duration)[0])
            .collect(),
    };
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
fn simulate<C, const N: usize, const K: usize>(
    models: Models<N>,
    constraint: C,
    s: &Scenario,
    watch: &mut Watch,
) -> Result<Recording, Error>
where
    C: Constraint<N, Rows = Const<K>> + Copy + Send,
{
    let actuation = controller::actuation::<N>(s)?;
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
    let (q0, qd0) = (
        SVector::from_column_slice(&s.q0),
        SVector::from_column_slice(&s.qd0),
    );
    // A start the simulator refuses is a property of the file: bad input.
    let cannot_start = |e| Error::invalid(&s.file, "initial", format!("cannot start: {e}"));
    let sim = Simulator::with_velocity(models.plant, constraint, q0, qd0, config)
        .map_err(cannot_start)?;
    let Some(contact) = s.contact else {
        return drive(sim, models, constraint, s, watch);
    };
    // A compliant table or hold: the plant is the free robot pressing on
    // it, started where the ideal constraint's simulator projected the start.
    let table = compliant(&models.plant, s, &contact)?;
    stable_contact(&models.plant, s, &contact, sim.q(), config.substep())?;
    let config = SimConfig {
        contact: Some(table),
        ..config
    };
    let free = Simulator::with_velocity(models.plant, Unconstrained, *sim.q(), *sim.qd(), config)
        .map_err(cannot_start)?;
    drive(free, models, constraint, s, watch)
}

/// The scenario's plane or point as a compliant contact.
fn compliant<R: RobotModel<N>, const N: usize>(
    model: &R,
    s: &Scenario,
    c: &ContactSpec,
) -> Result<Contact, Error> {
    let invalid = |e: projdyn::Error| Error::invalid(&s.file, "plant.contact", e.to_string());
    if let Some(plane) = controller::tool_plane(model, s) {
        let table = PlaneContact::new(plane?, c.stiffness, c.damping, c.friction);
        return table.map(Contact::from).map_err(invalid);
    }
    match controller::tool_point(model, s) {
        Some(point) => PointContact::new(point, c.stiffness, c.damping)
            .map(Contact::from)
            .map_err(invalid),
        None => Err(Error::invalid(
            &s.file,
            "plant.contact",
            "needs a plane or point constraint",
        )),
    }
}

/// RK4 is stable for an oscillation of rate w while w h stays within 2.8
/// (2.83 on the imaginary axis, 2.79 on the real one); the bound leaves a
/// margin.
const RK4_RATE_STEP: f64 = 2.5;

/// Refuses a contact too stiff or too damped for the integrator's step `h`:
/// at the start, the lightest tool mass the contact can push, m = 1 /
/// lambda_max(Jv M^-1 Jv^T), against the spring and damper makes a mode of
/// rate max(sqrt(k / m), (c + sqrt(c^2 - 4 k m)) / 2m), which RK4 follows
/// only while rate h <= [`RK4_RATE_STEP`]. Past it the run would blow up in
/// its first steps; the error names the largest stiffness and damping that fit.
fn stable_contact<R: RobotModel<N>, const N: usize>(
    model: &R,
    s: &Scenario,
    c: &ContactSpec,
    q: &SVector<f64, N>,
    h: f64,
) -> Result<(), Error> {
    let jv = model.jacobian(q).fixed_rows::<3>(0).into_owned();
    let mobility = jv * model.mass_matrix_inverse(q) * jv.transpose();
    let largest = mobility.symmetric_eigenvalues().max();
    if !(largest.is_finite() && largest > 0.0) {
        return Ok(());
    }
    let m = 1.0 / largest;
    let (k, damping) = (c.stiffness, c.damping);
    let overdamped = (damping * damping - 4.0 * k * m).max(0.0).sqrt();
    let rate = (k / m).sqrt().max((damping + overdamped) / (2.0 * m));
    if rate * h <= RK4_RATE_STEP {
        return Ok(());
    }
    let w = RK4_RATE_STEP / h;
    Err(Error::invalid(
        &s.file,
        "plant.contact",
        format!(
            "stiffness {k:e} N/m and damping {damping:e} N s/m on the tool's {m:.3} kg make a mode of {rate:.3e} rad/s, too fast for the simulator's step of {h} s (RK4 needs rate x step <= {RK4_RATE_STEP}); use a stiffness up to {:.3e} N/m and a damping up to {:.3e} N s/m, or a smaller step",
            m * w * w,
            m * w
        ),
    ))
}

/// The loop itself, on a plant with constraint `PC` (the scenario's own, or
/// none with a compliant table) while the controller projects onto `constraint`.
fn drive<'p, PC, C, const N: usize, const PK: usize, const K: usize>(
    mut sim: Simulator<&'p (dyn RobotModel<N> + Send + Sync), PC, N, PK>,
    models: Models<'p, N>,
    constraint: C,
    s: &Scenario,
    watch: &mut Watch,
) -> Result<Recording, Error>
where
    PC: Constraint<N, Rows = Const<PK>>,
    C: Constraint<N, Rows = Const<K>> + Copy + Send,
{
    let stopped = |t: f64| {
        move |error: projdyn::Error| Error::at(&s.file, "", ErrorKind::Simulation { t, error })
    };
    let q0 = SVector::<f64, N>::from_column_slice(&s.q0);
    let resolved = Arc::new(s.with_start(sim.q().as_slice()));
    let mut control = ControlLoop::new(models.controller.clone(), constraint, resolved, true)?;
    let model = &*models.controller;
    let steps = step_count(s)?;
    let mut recording = Recording::new(s, N, K, steps);
    // A start off the constraint is moved onto it; say where to.
    if (sim.q() - q0).amax() > 1e-9 {
        recording.projected_start = Some(sim.q().as_slice().to_vec());
    }
    if s.reports_coupling() {
        let start = control
            .command(0.0, sim.q(), sim.qd())
            .map_err(stopped(0.0))?;
        let forecast = Forecast::at_start(
            &start.d,
            &start.tau,
            start.desired.coupling.unwrap_or(1.0),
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
        let (t, q, qd) = (sim.time(), *sim.q(), *sim.qd());
        let tool = models.plant.kinematics(&q, &qd);
        let measured = sim.measurement();
        let Command { d, tau, desired } = control
            .command(t, &measured.q, &measured.qd)
            .map_err(stopped(t))?;
        let report = sim.step(&tau).map_err(stopped(t))?;
        let failure = failure(&models.plant, s, &report).or_else(|| left_the_table(&report));
        let (gamma_c, lambda) = environment_force(&report, &tool, K);
        control.observe(&d, &report.applied);
        let estimate = control.estimate();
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
                x: [tool.pose[(0, 3)], tool.pose[(1, 3)], tool.pose[(2, 3)]],
                tool_velocity: (tool.jacobian * qd).into(),
                null_space_torque: desired.null_space_torque,
                x_d: desired.x,
                task_error: desired.task_error,
                coupling: desired.coupling,
                effort_demand: effort_demand(&models.plant.effort_limits(), &tau),
                tau: sim.measurement().tau.as_slice().to_vec(),
                gamma_c: gamma_c.as_slice().to_vec(),
                gamma_c_hat: estimate.as_slice().to_vec(),
                gamma_d: reachable.as_slice().to_vec(),
                lambda,
                lambda_d: d.multiplier(&reachable).as_slice().to_vec(),
                tool_force: d.tool_force(&gamma_c).into(),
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

/// How far above a compliant table (m) the tool may be before it has left
/// it: the start is on its surface, and a tool pressing on it is below.
const LIFT_OFF: f64 = 1e-6;

/// Why a run on a compliant table fails: the tool is above it, so the
/// plane the controller projects onto no longer holds (a bilateral or
/// unilateral plane alike: a table cannot pull).
fn left_the_table<const N: usize, const K: usize>(report: &StepReport<N, K>) -> Option<String> {
    let contact = report.contact?;
    (contact.depth < -LIFT_OFF).then(|| {
        format!(
            "t = {:.3} s: the tool left the compliant table ({:.3} mm above it): the controller's plane no longer holds",
            report.t,
            -contact.depth * 1e3
        )
    })
}

/// Gamma_c, the robot's force on its environment in joint torques, and
/// lambda, its multipliers (`rows` of them, the controller's constraint's):
/// the ideal constraint's (Gamma_c = Jc^T lambda), or the compliant
/// contact's, Gamma_c = -Jv^T F with F its force on the tool (a table's
/// friction included) and lambda = -Fn for a plane (pushing, lambda < 0,
/// as the ideal one), -F for a point (its rows are x, y, z).
#[allow(non_snake_case)]
fn environment_force<const N: usize, const PK: usize>(
    report: &StepReport<N, PK>,
    tool: &projdyn::model::Kinematics<N>,
    rows: usize,
) -> (SVector<f64, N>, Vec<f64>) {
    let Some(contact) = &report.contact else {
        return (
            report.plant.Gamma_c,
            report.plant.lambda.as_slice().to_vec(),
        );
    };
    let Jv = tool.jacobian.fixed_rows::<3>(0);
    let lambda = if rows == 3 {
        (-contact.force).as_slice().to_vec()
    } else {
        vec![-contact.normal]
    };
    (-(Jv.transpose() * contact.force), lambda)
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
