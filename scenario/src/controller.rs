//! A scenario's controller as one object: the controller's model, the
//! constraint, the law and the force estimate it carries from step to
//! step. The simulator runs it against its plant ([`crate::run`]); any
//! other plant (MuJoCo from Python, a robot's own loop) runs it through
//! [`Controller`], which owns all of it.
//!
//! ```text
//! command(t, q, qd):  d   = projected dynamics of (q, qd), the controller's model
//!                     tau = law(d, reference(t), Gamma_c_hat)
//!                     Gamma_c_hat = estimate(d, tau)    until applied() says otherwise
//! ```

use crate::error::Error;
use crate::format::{Anchor, ConstraintSpec, ModelSource, RobotSource, Scenario};
use crate::law::{self, Desired, Model, Step};
use crate::models;
use crate::steady;
use nalgebra::{Const, SVector, Vector3};
use projdyn::constraint::{Constraint, FixedJoint, ToolPlane, ToolPoint, Unconstrained};
use projdyn::control::Actuation;
use projdyn::estimation::ForceEstimate;
use projdyn::friction::JointFriction;
use projdyn::kinematics::ToolKinematics;
use projdyn::{ConstrainedDynamics, ConstraintInertia, Options, RobotModel};
use std::sync::Arc;

/// The projected dynamics, the torque and the desired values of one step.
pub(crate) struct Command<const N: usize, const K: usize> {
    pub(crate) d: ConstrainedDynamics<N, K>,
    pub(crate) tau: SVector<f64, N>,
    pub(crate) desired: Desired<N>,
}

/// The controller of a scenario over its model and a constraint `C`.
pub(crate) struct ControlLoop<'a, C, const N: usize, const K: usize> {
    pub(crate) model: Model<N>,
    constraint: C,
    options: Options,
    law: Step<'a, N, K>,
    /// The model's joint friction and the rest band, when a joint at rest
    /// gets its Coulomb torque (`controller.friction_compensation`, crate::steady).
    rest_friction: Option<([JointFriction; N], f64)>,
    /// Gamma_c_hat: the constraint force estimated at the last step (2.15).
    estimate: SVector<f64, N>,
}

impl<'a, C, const N: usize, const K: usize> ControlLoop<'a, C, N, K>
where
    C: Constraint<N, Rows = Const<K>> + Copy + Send + 'a,
{
    /// The scenario's law over `model` and `constraint`; `s` has its
    /// `start` references resolved (Scenario::with_start). `records`: the
    /// steps also give what only a recording shows (the coupling, the
    /// null-space torque), at the cost of an SVD or two a step.
    ///
    /// # Errors
    /// Passive joints or a task the runtime refuses (`passive`, `controller.task`).
    pub(crate) fn new(
        model: Model<N>,
        constraint: C,
        s: Arc<Scenario>,
        records: bool,
    ) -> Result<Self, Error> {
        let options = Options {
            inertia: if s.aghili {
                ConstraintInertia::Aghili
            } else {
                ConstraintInertia::default()
            },
            ..Options::default()
        };
        let law = law::law(&model, constraint, s.clone(), actuation(&s)?, records)?;
        Ok(ControlLoop {
            rest_friction: s
                .friction_compensation
                .map(|band| (model.friction_parameters(), band)),
            model,
            constraint,
            options,
            law,
            estimate: SVector::zeros(),
        })
    }

    /// The torque for the measured state at `t`; the estimate is left as
    /// the last step's.
    pub(crate) fn command(
        &mut self,
        t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
    ) -> Result<Command<N, K>, projdyn::Error> {
        let mut d =
            ConstrainedDynamics::evaluate(&&*self.model, &self.constraint, q, qd, &self.options)?;
        let (mut tau, mut desired) = (self.law)(&d, t, &self.estimate)?;
        // A joint at rest: its friction taken as the Coulomb torque the
        // law's drive will meet, and the law computed again with it.
        let rest = self.rest_friction.as_ref();
        let at_rest = rest.and_then(|(f, band)| steady::friction_at_rest(f, *band, &d, &tau));
        if let Some(friction) = at_rest {
            d.h += friction;
            (tau, desired) = (self.law)(&d, t, &self.estimate)?;
        }
        Ok(Command { d, tau, desired })
    }

    /// The plant applied `applied` in the state of `d`: the constraint
    /// force it implies is the next step's estimate.
    pub(crate) fn observe(&mut self, d: &ConstrainedDynamics<N, K>, applied: &SVector<f64, N>) {
        self.estimate = ForceEstimate::from_torque(d, applied).Gamma_c;
    }

    /// Gamma_c_hat, the estimate the next step uses.
    pub(crate) fn estimate(&self) -> &SVector<f64, N> {
        &self.estimate
    }
}

/// The scenario's passive joints and the compensation it chose.
///
/// # Errors
/// A passive joint the runtime refuses (`passive`).
pub(crate) fn actuation<const N: usize>(s: &Scenario) -> Result<Actuation<N>, Error> {
    let mut actuation = Actuation::<N>::with_passive(&s.passive)
        .map_err(|e| Error::invalid(&s.file, "passive", e.to_string()))?;
    actuation.compensation = s.compensation;
    Ok(actuation)
}

/// What runs once the scenario's constraint has its type and row count.
pub(crate) trait OnConstraint<const N: usize> {
    /// What the continuation returns.
    type Out;
    /// Continues with constraint `c` of `K` rows.
    fn on<C, const K: usize>(self, c: C) -> Result<Self::Out, Error>
    where
        C: Constraint<N, Rows = Const<K>> + Copy + Send + Sync + 'static;
}

/// The scenario's plane, its `start` offset where the model's tool
/// starts; none unless the constraint is a plane.
pub(crate) fn tool_plane<R: RobotModel<N>, const N: usize>(
    model: &R,
    s: &Scenario,
) -> Option<Result<ToolPlane, Error>> {
    let ConstraintSpec::Plane { normal, offset, .. } = &s.constraint else {
        return None;
    };
    let n = Vector3::from(*normal);
    let offset = match offset {
        Anchor::Value(v) => *v,
        Anchor::Start => n.dot(&tool_start(model, s)),
    };
    let invalid = |e: projdyn::Error| Error::invalid(&s.file, "constraint", e.to_string());
    Some(ToolPlane::new(n, offset).map_err(invalid))
}

/// The scenario's point, where the model's tool starts for `start`; none
/// unless the constraint is a point.
pub(crate) fn tool_point<R: RobotModel<N>, const N: usize>(
    model: &R,
    s: &Scenario,
) -> Option<Vector3<f64>> {
    let ConstraintSpec::Point(target) = &s.constraint else {
        return None;
    };
    Some(target.map_or_else(|| tool_start(model, s), Vector3::from))
}

/// Where the model's tool is at the scenario's `initial.q` (for `start`).
fn tool_start<R: RobotModel<N>, const N: usize>(model: &R, s: &Scenario) -> Vector3<f64> {
    let q0 = SVector::<f64, N>::from_column_slice(&s.q0);
    ToolKinematics::evaluate(model, &q0, &SVector::zeros()).position()
}

/// The scenario's constraint, built where the tool is at `q0` (for
/// `offset: start`), handed to `next`.
///
/// # Errors
/// A constraint the runtime refuses (`constraint`), or `next`'s error.
pub(crate) fn with_constraint<R: RobotModel<N>, V: OnConstraint<N>, const N: usize>(
    model: &R,
    s: &Scenario,
    next: V,
) -> Result<V::Out, Error> {
    let q0 = SVector::<f64, N>::from_column_slice(&s.q0);
    let invalid = |e: projdyn::Error| Error::invalid(&s.file, "constraint", e.to_string());
    match &s.constraint {
        ConstraintSpec::None => next.on::<_, 0>(Unconstrained),
        ConstraintSpec::Plane { .. } => match tool_plane(model, s) {
            Some(plane) => next.on::<_, 1>(plane?),
            None => next.on::<_, 0>(Unconstrained),
        },
        ConstraintSpec::Point(_) => match tool_point(model, s) {
            Some(target) => next.on::<_, 3>(ToolPoint::new(target)),
            None => next.on::<_, 0>(Unconstrained),
        },
        ConstraintSpec::Joint { index, value } => {
            let value = match value {
                Anchor::Value(v) => *v,
                Anchor::Start => q0[*index],
            };
            next.on::<_, 1>(FixedJoint::<N>::new(*index, value).map_err(invalid)?)
        }
    }
}

/// A scenario's controller for a plant outside this crate: it owns its
/// model (the scenario's `model:`, or its robot), its constraint and its
/// law, and keeps the force estimate between calls.
///
/// Built from a scenario, it reads `robot`, `model`, `constraint`,
/// `controller`, `passive`, `force`, `reference` and `initial.q` (where the
/// task's orientation, the posture and a `start` anchor are taken); the
/// plant's settings, the duration and the expectations are the runner's
/// and go unread.
pub struct Controller {
    inner: Box<dyn Commands>,
    dof: usize,
    scenario: Arc<Scenario>,
}

impl std::fmt::Debug for Controller {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Controller")
            .field("scenario", &self.scenario.name)
            .field("dof", &self.dof)
            .finish_non_exhaustive()
    }
}

/// A [`ControlLoop`] with its joint and row counts erased.
trait Commands: Send {
    fn command(&mut self, t: f64, q: &[f64], qd: &[f64]) -> Result<&[f64], projdyn::Error>;
    fn applied(&mut self, tau: &[f64]);
    fn estimate(&self) -> &[f64];
}

/// The loop, the last step's dynamics (for [`Commands::applied`]) and its
/// torque.
struct Owned<C, const N: usize, const K: usize> {
    control: ControlLoop<'static, C, N, K>,
    last: Option<ConstrainedDynamics<N, K>>,
    tau: SVector<f64, N>,
}

impl<C, const N: usize, const K: usize> Commands for Owned<C, N, K>
where
    C: Constraint<N, Rows = Const<K>> + Copy + Send + 'static,
{
    fn command(&mut self, t: f64, q: &[f64], qd: &[f64]) -> Result<&[f64], projdyn::Error> {
        let (q, qd) = (
            SVector::from_column_slice(q),
            SVector::from_column_slice(qd),
        );
        let step = self.control.command(t, &q, &qd)?;
        // Until the plant says otherwise, it applied what was commanded.
        self.control.observe(&step.d, &step.tau);
        self.tau = step.tau;
        self.last = Some(step.d);
        Ok(self.tau.as_slice())
    }

    fn applied(&mut self, tau: &[f64]) {
        if let Some(d) = &self.last {
            self.control.observe(d, &SVector::from_column_slice(tau));
        }
    }

    fn estimate(&self) -> &[f64] {
        self.control.estimate().as_slice()
    }
}

/// Builds the owned loop once the constraint is known.
struct Build<const N: usize> {
    model: Model<N>,
    scenario: Arc<Scenario>,
}

impl<const N: usize> OnConstraint<N> for Build<N> {
    type Out = Box<dyn Commands>;
    fn on<C, const K: usize>(self, c: C) -> Result<Self::Out, Error>
    where
        C: Constraint<N, Rows = Const<K>> + Copy + Send + Sync + 'static,
    {
        Ok(Box::new(Owned {
            // A plant outside the crate records nothing of the steps.
            control: ControlLoop::new(self.model, c, self.scenario, false)?,
            last: None,
            tau: SVector::zeros(),
        }))
    }
}

impl Controller {
    /// The controller of `scenario`, its model compiled where it is a file.
    ///
    /// # Errors
    /// A model that does not compile, a constraint, passive joints or a
    /// task the runtime refuses, a robot of more joints than a scenario runs.
    pub fn new(scenario: &Scenario) -> Result<Controller, Error> {
        let s = Arc::new(scenario.with_start(&scenario.q0));
        // The plant is compiled only when the model is the plant; a model
        // of its own (a file, identified or scaled) needs it no further.
        let model = match &s.model {
            ModelSource::Plant => models::plant(&s)?,
            _ => models::controller(&s, None)?,
        };
        Controller::build(s, model)
    }

    /// The controller of `scenario` with `model` as its model (a robot
    /// compiled at run time: a file, identified parameters), in place of
    /// the scenario's `model:` and `robot:`. `model` must compile every
    /// function but the derivatives and the regressors.
    ///
    /// # Errors
    /// A model of another joint count than `initial.q`, or one without
    /// those functions (`robot`); as [`Controller::new`].
    pub fn with_model(
        scenario: &Scenario,
        model: Arc<projdyn_jit::Robot>,
    ) -> Result<Controller, Error> {
        let s = Arc::new(scenario.with_start(&scenario.q0));
        if model.dof() != s.q0.len() {
            return Err(Error::invalid(
                &s.file,
                "robot",
                format!(
                    "the model {} has {} joints and initial.q {} values",
                    model.name(),
                    model.dof(),
                    s.q0.len()
                ),
            ));
        }
        Controller::build(s, Some(model))
    }

    /// The controller over `model` (compiled), or the scenario's bundled robot.
    fn build(
        s: Arc<Scenario>,
        model: Option<Arc<projdyn_jit::Robot>>,
    ) -> Result<Controller, Error> {
        let dof = s.q0.len();
        let inner = match (&s.robot, model) {
            (_, Some(robot)) => projdyn_jit::with_joint_count!(dof, N => {
                let typed = projdyn_jit::Typed::<N>::new(robot)
                    .map_err(|e| Error::invalid(&s.file, "robot", e.to_string()))?;
                let model: Model<N> = Arc::new(typed);
                with_constraint(&&*model, &s, Build { model: model.clone(), scenario: s.clone() })?
            }, _ => return Err(too_many_joints(&s, dof))),
            (RobotSource::Bundled(name), None) => bundled(name, &s)?,
            (RobotSource::File { .. }, None) => return Err(too_many_joints(&s, dof)),
        };
        Ok(Controller {
            inner,
            dof,
            scenario: s,
        })
    }

    /// The joint count: the length of `q`, `qd` and the torque.
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// The scenario the controller was built from, its `start` joint
    /// references resolved at `initial.q`.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The joint torque for the measured `q`, `qd` at time `t` (s from the
    /// start of the reference): the law's torque, zero on passive joints.
    /// The force estimate of the next call assumes the plant applied it;
    /// [`Controller::applied`] corrects that when the plant clipped it.
    ///
    /// # Errors
    /// `q` or `qd` of the wrong length ([`projdyn::Error::Invalid`]); a
    /// state the law has no solution for, or non-finite values.
    pub fn command(&mut self, t: f64, q: &[f64], qd: &[f64]) -> Result<&[f64], projdyn::Error> {
        for v in [q, qd] {
            if v.len() != self.dof {
                return Err(projdyn::Error::Invalid {
                    what: "q and qd take one value per joint",
                });
            }
        }
        self.inner.command(t, q, qd)
    }

    /// The torque the plant applied after the last [`Controller::command`]
    /// (its effort limits, a current limit): the next estimate is made
    /// from it. A slice of the wrong length is ignored.
    pub fn applied(&mut self, tau: &[f64]) {
        if tau.len() == self.dof {
            self.inner.applied(tau);
        }
    }

    /// Gamma_c_hat: the constraint force (N m per joint) the next step's
    /// force law will compensate, estimated from the last step.
    pub fn estimate(&self) -> &[f64] {
        self.inner.estimate()
    }
}

/// A bundled robot's generated code as the controller's model.
fn bundled(name: &str, s: &Arc<Scenario>) -> Result<Box<dyn Commands>, Error> {
    macro_rules! pick {
        ($module:ident, $type:ident, $file:literal) => {
            if name == stringify!($module) {
                let model: Model<{ projdyn_robots::$module::DOF }> =
                    Arc::new(&projdyn_robots::$module::$type);
                return with_constraint(
                    &&*model,
                    s,
                    Build {
                        model: model.clone(),
                        scenario: s.clone(),
                    },
                );
            }
        };
    }
    projdyn_robots::for_each_robot!(pick);
    Err(Error::invalid(
        &s.file,
        "robot",
        format!("unknown robot `{name}`"),
    ))
}

/// The error for a robot the typed loop has no copy for.
fn too_many_joints(s: &Scenario, dof: usize) -> Error {
    Error::invalid(
        &s.file,
        "robot",
        format!(
            "{} has {dof} joints; a scenario runs robots of 1 to {}",
            s.robot.label(),
            projdyn_jit::MAX_TYPED_DOF
        ),
    )
}
