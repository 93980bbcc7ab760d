//! The law a scenario describes, ready to step: its reference at each
//! time (joint signals, a `solve` joint put on the constraint, a trajectory
//! file, or task signals with R_d), the runtime's law chosen by
//! `controller.law`, and the desired values a sample records.
//!
//! ```text
//! Step(d, t, Gamma_c_hat) -> (tau, Desired)    d: the projected dynamics of the measured state
//! ```
//!
//! A step owns what it reads (the scenario behind an `Arc`, the model and
//! the constraint by value), so a controller can outlive the call that
//! built it (crate::controller::Controller, for plants outside the crate).

use crate::error::Error;
use crate::format::{ForceSpec, Law, Scenario, Signal};
use crate::steady::Integral;
use crate::trajectory::Trajectory;
use nalgebra::{Const, Matrix3, SVector};
use projdyn::constraint::{Constraint, ConstraintState};
use projdyn::control::*;
use projdyn::kinematics::ToolKinematics;
use projdyn::{ConstrainedDynamics, RobotModel};
use std::sync::Arc;

/// The desired values of one sample: the joint reference (the state itself
/// under a task law), the desired coordinates of the linear task axes and
/// the task error e (one per task axis, m or rad; task laws).
pub(crate) struct Desired<const N: usize> {
    pub(crate) joint: JointReference<N>,
    pub(crate) x: Vec<f64>,
    pub(crate) task_error: Vec<f64>,
    /// The passive joints' coupling (task laws with passive joints, §5.5).
    pub(crate) coupling: Option<f64>,
    /// N P tau of the commanded torque (task laws; empty for joint laws).
    pub(crate) null_space_torque: Vec<f64>,
}

/// Gamma_d of the scenario at this state: Jc^T lambda_d, or the joint
/// torques as given (not yet projected), or zero without a force law.
pub(crate) fn desired_force<const N: usize, const K: usize>(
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
        null_space_torque: vec![],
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
        null_space_torque: vec![],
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

/// A law ready to run: the torque for a state, a time and the previous
/// estimate. `Send`, so a controller can move to the thread that runs it.
pub(crate) type Step<'a, const N: usize, const K: usize> = Box<
    dyn FnMut(
            &ConstrainedDynamics<N, K>,
            f64,
            &SVector<f64, N>,
        ) -> Result<(SVector<f64, N>, Desired<N>), projdyn::Error>
        + Send
        + 'a,
>;

/// The controller's model: one type for every robot (a bundled robot's
/// generated code, one compiled from its file), so the laws are compiled
/// once per joint count, not once per robot.
pub(crate) type Model<const N: usize> = Arc<dyn RobotModel<N> + Send + Sync>;

/// The step of the scenario's `controller.law`; `model` (the controller's)
/// and `constraint` put a `solve` joint on the constraint and give a task
/// law its start.
///
/// # Errors
/// A task the runtime refuses (`controller.task`).
pub(crate) fn law<'a, C, const N: usize, const K: usize>(
    model: &Model<N>,
    constraint: C,
    s: Arc<Scenario>,
    actuation: Actuation<N>,
    records: bool,
) -> Result<Step<'a, N, K>, Error>
where
    C: Constraint<N, Rows = Const<K>> + Send + 'a,
{
    let gains = JointGains::uniform(s.kp, s.kd);
    let motion = JointMotion { gains, actuation };
    let mut guess = SVector::<f64, N>::from_column_slice(&s.q0);
    let (signals, solver) = (s.clone(), model.clone());
    let mut reference = move |t: f64| {
        if let Some(trajectory) = &signals.joint_trajectory {
            return followed(trajectory, t);
        }
        let desired = joint_reference::<_, C, N, K>(
            &&*solver,
            &constraint,
            &signals.joint_reference,
            t,
            &guess,
        );
        guess = desired.joint.q;
        desired
    };
    Ok(match s.law {
        Law::JointMotion => Box::new(move |d, t, _| {
            let desired = reference(t);
            Ok((motion.compute(d, &desired.joint)?, desired))
        }),
        Law::JointHybrid if NoRows::<K>::YES => return Err(needs_a_constraint(&s)),
        Law::JointHybrid => Box::new(move |d, t, estimate| {
            let desired = reference(t);
            let law = JointHybrid {
                motion,
                G_f: s.force_gain,
            };
            let r = JointHybridReference {
                motion: desired.joint,
                Gamma_d: desired_force(&s, d),
                Gamma_c_hat: *estimate,
            };
            Ok((law.compute(d, &r)?, desired))
        }),
        Law::ForcePriority if NoRows::<K>::YES => return Err(needs_a_constraint(&s)),
        Law::ForcePriority => Box::new(move |d, t, estimate| {
            let desired = reference(t);
            // The free directions carry the joint-space motion law toward the reference.
            let free = JointMotion {
                gains,
                actuation: Actuation::full(),
            };
            let law = ForcePriority::new(s.force_gain, actuation);
            let r = ForcePriorityReference {
                Gamma_d: desired_force(&s, d),
                Gamma_c_hat: *estimate,
                Gamma_free: free.compute(d, &desired.joint)?,
            };
            Ok((law.compute(d, &r)?, desired))
        }),
        Law::TaskMotion | Law::TaskHybrid => return task_law(&&**model, s, actuation, records),
    })
}

/// A task law's step, for as many task axes as the scenario has.
fn task_law<'a, R: RobotModel<N>, const N: usize, const K: usize>(
    model: &R,
    s: Arc<Scenario>,
    actuation: Actuation<N>,
    records: bool,
) -> Result<Step<'a, N, K>, Error> {
    let q0 = SVector::from_column_slice(&s.q0);
    let start = ToolKinematics::evaluate(model, &q0, &SVector::zeros());
    // A task move without `from` starts where the tool is.
    let p = start.position();
    let s = Arc::new(s.with_tool_start(&[p.x, p.y, p.z]));
    let orientation = s
        .orientation
        .map_or(start.rotation(), |r| Matrix3::from_fn(|i, j| r[i][j]));
    let axes = s.task_axes.len();
    let task = TaskLaw {
        effort: model.effort_limits(),
        s,
        actuation,
        orientation,
        records,
    };
    match axes {
        1 => task.step_if_fits::<K, 1>(),
        2 => task.step_if_fits::<K, 2>(),
        3 => task.step_if_fits::<K, 3>(),
        4 => task.step_if_fits::<K, 4>(),
        5 => task.step_if_fits::<K, 5>(),
        _ => task.step_if_fits::<K, 6>(),
    }
}

/// Whether a task of `M` axes fits on `N` joints, as a constant: the task
/// inertia J Mp^-1 P J^T has rank at most N, so more axes than joints
/// never have a solution. A branch on a constant is dropped before what
/// is under it is compiled, so those laws are not in the binary (one copy
/// of a task law per joint count, constraint rows and axes is the largest
/// part of this crate's build).
struct Fits<const M: usize, const N: usize>;

impl<const M: usize, const N: usize> Fits<M, N> {
    const YES: bool = M <= N;
}

/// Whether a constraint of `K` rows is none, as a constant: a force law
/// needs one (the scenario's validation refuses it otherwise), so the
/// unconstrained copies of the loop are compiled without the force laws.
struct NoRows<const K: usize>;

impl<const K: usize> NoRows<K> {
    const YES: bool = K == 0;
}

/// A force law without a constraint, which the scenario's validation
/// refuses before a law is built.
fn needs_a_constraint(s: &Scenario) -> Error {
    let message = format!(
        "`{}` controls a contact force and needs a constraint",
        s.law.name()
    );
    Error::invalid(&s.file, "force", message)
}

/// What a task law's step is built from: the scenario, its passive joints,
/// R_d (the scenario's, or the tool's at the start) and whether its steps
/// give what only a recording shows.
struct TaskLaw<const N: usize> {
    s: Arc<Scenario>,
    actuation: Actuation<N>,
    orientation: Matrix3<f64>,
    records: bool,
    /// The model's effort limits, at which an integral term waits.
    effort: [f64; N],
}

impl<const N: usize> TaskLaw<N> {
    /// [`TaskLaw::step`] for `M` axes, refused for more axes than joints.
    fn step_if_fits<'a, const K: usize, const M: usize>(self) -> Result<Step<'a, N, K>, Error> {
        if Fits::<M, N>::YES {
            return self.step::<K, M>();
        }
        let message = format!(
            "{} task axes on a robot of {N} joints: a task law takes at most one axis per joint (the task inertia of docs/control.md 5.1 has rank at most the joint count)",
            self.s.task_axes.len()
        );
        Err(Error::invalid(&self.s.file, "controller.task", message))
    }

    fn step<'a, const K: usize, const M: usize>(self) -> Result<Step<'a, N, K>, Error> {
        let TaskLaw {
            s,
            actuation,
            orientation,
            records,
            effort,
        } = self;
        let mut integral = Integral::<N, M>::new(s.integral, effort);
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
        let signals = s.clone();
        let reference = move |t: f64| {
            let s = &signals;
            let mut r = TaskReference::<M>::hold(SVector::zeros()).with_orientation(orientation);
            let linear = (0..M).filter(|i| !s.is_angular(*i));
            match &s.task_trajectory {
                Some(trajectory) => {
                    let [x, xd, xdd] = trajectory.at(t);
                    for (k, i) in linear.enumerate() {
                        (r.x[i], r.xd[i], r.xdd[i]) = (x[k], xd[k], xdd[k]);
                    }
                }
                None => {
                    for (i, signal) in linear.zip(&s.task_reference) {
                        let [x, xd, xdd] = signal.at(t);
                        (r.x[i], r.xd[i], r.xdd[i]) = (x, xd, xdd);
                    }
                }
            }
            r
        };
        let axes = s.clone();
        // `error` is the step's task error e, computed once for the
        // integral and the recording.
        let desired = move |r: &TaskReference<M>,
                            d: &ConstrainedDynamics<N, K>,
                            error: &SVector<f64, M>,
                            tau: &SVector<f64, N>| Desired {
            joint: JointReference {
                q: *d.q(),
                qd: *d.qd(),
                qdd: SVector::zeros(),
            },
            x: (0..M)
                .filter(|i| !axes.is_angular(*i))
                .map(|i| r.x[i])
                .collect(),
            task_error: error.iter().copied().collect(),
            coupling: (records && !motion.actuation.is_full()).then(|| coupling(&motion, d)),
            null_space_torque: match records {
                true => null_space_torque(&motion, d, tau),
                false => vec![],
            },
        };
        Ok(match s.law {
            Law::TaskHybrid if NoRows::<K>::YES => return Err(needs_a_constraint(&s)),
            Law::TaskHybrid => Box::new(move |d, t, estimate| {
                let r = reference(t);
                let error = task.error(d, &r);
                let mut driven = r;
                driven.xdd += integral.acceleration(t, &error);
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
                        motion: driven,
                        F_d: f_d,
                        Gamma_c_hat: *estimate,
                    },
                )?;
                integral.commanded(&tau);
                Ok((tau, desired(&r, d, &error, &tau)))
            }),
            _ => Box::new(move |d, t, _| {
                let r = reference(t);
                let error = task.error(d, &r);
                let mut driven = r;
                driven.xdd += integral.acceleration(t, &error);
                let tau = motion.compute(d, &driven)?;
                integral.commanded(&tau);
                Ok((tau, desired(&r, d, &error, &tau)))
            }),
        })
    }
}

/// N_P tau = P N tau, the null-space torque of `tau` (docs/control.md
/// §5.2 and §5.4): N = I - J^T JT#, JT# = Lambda_c J inv(Mp) P. It is
/// zero on the task's torque J^T F (N J^T = 0) and on the constraint
/// space's, (I - P) x and mu x (P N (I - P) = 0, P mu = 0), so of a task
/// law's torque it keeps the posture's N_P Gamma_0 and, with passive
/// joints, the compensation's P N Gamma_0: what the thesis plots as the
/// null-space torque. NaN entries where the task inertia does not exist
/// (the run stops there anyway).
pub(crate) fn null_space_torque<const N: usize, const M: usize, const K: usize>(
    motion: &TaskMotion<N, M>,
    d: &ConstrainedDynamics<N, K>,
    tau: &SVector<f64, N>,
) -> Vec<f64> {
    match motion.null_space_projector(d) {
        Ok(projector) => (d.P * (projector * tau)).iter().copied().collect(),
        Err(_) => vec![f64::NAN; N],
    }
}

/// The passive joints' coupling, sigma_min(J*) / sigma_min(J)
/// (docs/control.md §5.5): J* is the task Jacobian the actuated joints see
/// with the passive ones moving as their zero torque makes them (J* = J
/// when all are actuated); near 0, a task direction is out of their reach.
pub(crate) fn coupling<const N: usize, const M: usize, const K: usize>(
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
