//! Constrained simulation of a generated robot: the KKT plant of control.md §3,
//! RK4 with the torque held over each control period, drift held by
//! Baumgarte stabilisation and projection back onto the constraint,
//! passive joints at exactly zero torque, the robot's effort limits, joint
//! friction with stiction, and optional actuator saturation, encoder noise
//! and the velocity filter of control.md §7. The tool may meet a compliant
//! surface or fixture ([`Contact`]) instead of an ideal constraint.
//!
//! ```text
//!   per control period dt:
//!     Gamma  = B clamp(saturate(command), +-effort limit)    (passive joints: 0)
//!     substeps x:
//!       modes  = plant::friction_modes     stuck joints (at rest, held within
//!                                          their Coulomb bound) or slip signs
//!       RK4 on (q, qd), qdd from the KKT plant with those modes held
//!                (the first stage reuses the modes' solve), the contact's
//!                Jv^T F added to Gamma at each stage, its anchor held
//!       a joint whose velocity crossed zero stops there (qd_i = 0): it
//!                sticks or slides back at the next substep's modes
//!       plant::project_holding onto the constraint, stuck joints kept still
//!       the contact's anchor: kept while it sticks, dragged while it slides
//!     report: the plant at the start, |phi|, the energy friction took,
//!             the first position or velocity limit left
//!     measure: q_m = q + noise, qd_m = filter(q_m), qdd_m = filter(qd_m)
//! ```
//!
//! Friction is f_i = Fv qd_i + Fc sgn(qd_i) + Fo (the model's `FRICTION`
//! unless [`SimConfig::friction`] overrides it). A joint at rest stays at
//! rest, exactly, while the torque that holds it satisfies |f_i - Fo| <= Fc
//! (Karnopp's stick-slip model with the stuck joint as a constraint row, so
//! there is no chattering); the sign of a sliding joint's Coulomb torque is
//! held over a substep, and the zero crossing ends its slide.

mod actuator;
mod contact;
mod filter;
pub mod noise;
pub mod plant;

pub use actuator::CurrentLimit;
pub use contact::{Contact, ContactForce, PlaneContact, PointContact};
pub use filter::VelocityFilter;
pub use noise::{Gaussian, SplitMix64};

use crate::constraint::Constraint;
use crate::control::Actuation;
use crate::error::ensure_finite;
use crate::friction::JointFriction;
use crate::linalg::Tolerance;
use crate::{ConstrainedDynamics, Error, Options, RobotModel};
use nalgebra::Const;
use nalgebra::{SVector, Vector3};
pub use plant::PlantAcceleration;
use plant::{friction_modes, project_holding, project_onto_constraint, FrictionModes, Plant};

/// Gauss-Newton steps onto the constraint after each RK4 step: one step
/// corrects an O(h^5) drift to rounding; a few more cover singular rows.
const STEP_ITERATIONS: usize = 4;
/// The start may be far from the constraint.
const START_ITERATIONS: usize = 100;
/// |phi| the start must reach (m or rad).
const START_TOLERANCE: f64 = 1e-9;
/// Damping ratio of the velocity filter, 1/sqrt(2) rounded as the thesis
/// gives it (control.md §7): the flattest response without overshoot.
const FILTER_DAMPING: f64 = 0.707;

/// Mixed into the seed for the torque noise's stream.
const TORQUE_NOISE_STREAM: u64 = 0x7A0C_1E5E_ED00_0001;

/// Settings of a [`Simulator`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimConfig<const N: usize> {
    /// Control period (s): the torque is held this long. Default 1 ms.
    pub dt: f64,
    /// RK4 steps per control period. Default 1.
    pub substeps: usize,
    /// Baumgarte rate alpha (1/s), control.md §3. Default 20.
    pub baumgarte: f64,
    /// Project (q, qd) back onto the constraint after every RK4 step. Default on.
    pub project: bool,
    /// Which joints have motors; passive joints receive exactly zero torque.
    pub actuation: Actuation<N>,
    /// Optional current saturation of the motors.
    pub current_limit: Option<CurrentLimit<N>>,
    /// Standard deviation of the encoder noise added to measured q (rad or m). Default 0.
    pub encoder_noise: f64,
    /// Standard deviation of the joint torque measurement's noise per joint
    /// (N m or N): [`Measurement::tau`] is the applied torque plus Gaussian
    /// noise, as a torque sensor or the motor currents report it; the
    /// joints receive the applied torque itself. Default 0.
    pub torque_noise: SVector<f64, N>,
    /// Natural frequency wn (rad/s) of the velocity filter; `None` measures the true qd.
    pub velocity_filter: Option<f64>,
    /// Seed of the noise stream.
    pub seed: u64,
    /// Rank tolerance of the plant's pseudo-inverses.
    pub tolerance: Tolerance,
    /// The plant's joint friction; `None` (default) takes the model's
    /// [`RobotModel::friction_parameters`]. Set it to simulate a robot whose
    /// friction differs from what its controller assumes.
    pub friction: Option<[JointFriction; N]>,
    /// Hold the applied torque within the model's effort limits and report
    /// each step that leaves a position or velocity limit. Default on.
    pub limits: bool,
    /// A compliant surface or fixture the tool meets, felt as a force (with
    /// the simulator's constraint [`Unconstrained`](crate::constraint::Unconstrained),
    /// a table or a hold that is not ideal). Default none.
    pub contact: Option<Contact>,
}

impl<const N: usize> SimConfig<N> {
    /// The RK4 step h = dt / substeps (s).
    #[must_use]
    pub fn substep(&self) -> f64 {
        self.dt / self.substeps as f64
    }
}

impl<const N: usize> Default for SimConfig<N> {
    fn default() -> Self {
        SimConfig {
            dt: 1e-3,
            substeps: 1,
            baumgarte: 20.0,
            project: true,
            actuation: Actuation::full(),
            current_limit: None,
            encoder_noise: 0.0,
            torque_noise: SVector::zeros(),
            velocity_filter: None,
            seed: 0,
            tolerance: Tolerance::default(),
            friction: None,
            limits: true,
            contact: None,
        }
    }
}

/// What the controller sees after a step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measurement<const N: usize> {
    /// Measured joint positions (with encoder noise).
    pub q: SVector<f64, N>,
    /// Joint velocities: filtered from `q` if a filter is set, else exact.
    pub qd: SVector<f64, N>,
    /// Joint accelerations: filtered from `qd` if a filter is set, else the
    /// plant's acceleration over the last step's start.
    pub qdd: SVector<f64, N>,
    /// The joint torques of the last step as measured: the applied torque
    /// plus [`SimConfig::torque_noise`]'s noise (zero before the first step).
    pub tau: SVector<f64, N>,
}

/// What happened in one control period.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepReport<const N: usize, const K: usize> {
    /// Time at the end of the step (s).
    pub t: f64,
    /// The torque the joints received (after saturation and B).
    pub applied: SVector<f64, N>,
    /// The plant at the start of the step: qdd, lambda, Gamma_c.
    pub plant: PlantAcceleration<N, K>,
    /// |phi| at the end of the step.
    pub violation: f64,
    /// Energy the joint friction took from the robot during the step (J, >= 0).
    pub dissipated: f64,
    /// The first joint out of its position or velocity limit at the end of
    /// the step, if any (with [`SimConfig::limits`] on).
    pub limit: Option<LimitExit>,
    /// The contact's force at the start of the step (with [`SimConfig::contact`]).
    pub contact: Option<ContactForce>,
}

/// Which limit a joint left.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LimitKind {
    /// q below its lower or above its upper limit.
    Position,
    /// |qd| above its speed limit.
    Velocity,
}

/// A joint outside its range: which, which limit, its value and the bound.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LimitExit {
    /// The joint, 0-based.
    pub joint: usize,
    /// Position or velocity.
    pub kind: LimitKind,
    /// q_i (rad or m) or qd_i (rad/s or m/s).
    pub value: f64,
    /// The limit it passed.
    pub bound: f64,
}

/// The first joint of `(q, qd)` outside the model's position or speed limits.
fn limit_exit<R: RobotModel<N>, const N: usize>(
    model: &R,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
) -> Option<LimitExit> {
    let position = model.position_limits();
    let velocity = model.velocity_limits();
    (0..N).find_map(|joint| {
        let (lower, upper) = position[joint];
        let exit = |kind, value, bound| {
            Some(LimitExit {
                joint,
                kind,
                value,
                bound,
            })
        };
        if q[joint] < lower {
            exit(LimitKind::Position, q[joint], lower)
        } else if q[joint] > upper {
            exit(LimitKind::Position, q[joint], upper)
        } else if qd[joint].abs() > velocity[joint] {
            exit(LimitKind::Velocity, qd[joint], velocity[joint])
        } else {
            None
        }
    })
}

impl<const N: usize, const K: usize> StepReport<N, K> {
    /// Whether a unilateral contact would let go during this step: the
    /// simulator holds every constraint bilaterally, but a floor or a wall
    /// can only push. With phi >= 0 on the free side (a [`ToolPlane`]
    /// whose normal points away from the surface), the surface pushes while
    /// every lambda <= 0 (control.md §3); a positive one means the robot pulls on
    /// it, and a real contact would separate.
    ///
    /// [`ToolPlane`]: crate::constraint::ToolPlane
    pub fn separating(&self) -> bool {
        self.plant.lambda.iter().any(|l| *l > 0.0)
    }
}

/// |phi(q)|, the constraint violation at `q`.
fn violation<
    R: RobotModel<N>,
    C: Constraint<N, Rows = Const<K>>,
    const N: usize,
    const K: usize,
>(
    model: &R,
    constraint: &C,
    q: &SVector<f64, N>,
) -> f64 {
    // phi depends on q alone; the velocity argument only feeds J-dot qd.
    let tool = crate::kinematics::ToolKinematics::evaluate(model, q, &SVector::zeros());
    crate::constraint::ConstraintState::<N, K>::evaluate(constraint, &tool)
        .phi
        .norm()
}

/// A robot under a constraint, stepped at a fixed control period.
///
/// ```
/// use nalgebra::{Vector2, Vector3};
/// use projdyn::control::*;
/// use projdyn::{constraint::ToolPlane, sim::{SimConfig, Simulator}, Options};
/// use projdyn_robots::phantom_omni::PhantomOmni;
///
/// let q0 = Vector3::new(0.0, std::f64::consts::FRAC_PI_3, -2.0 * std::f64::consts::FRAC_PI_3);
/// let mut sim = Simulator::<_, _, 3, 1>::new(PhantomOmni, ToolPlane::z(0.0), q0, SimConfig::default())?;
/// let law = TaskMotion { task: TaskSpace::axes([0, 1])?, gains: TaskGains::uniform(25.0, 10.0), actuation: Actuation::full(), posture: None };
/// let target = TaskReference::hold(Vector2::new(0.152, 0.1));
/// for _ in 0..3000 {
///     let tau = law.compute(&sim.dynamics(&Options::default())?, &target)?;
///     sim.step(&tau)?;
/// }
/// assert!((sim.tool_position().xy() - target.x).norm() < 1e-4);
/// # Ok::<(), projdyn::Error>(())
/// ```
pub struct Simulator<R, C, const N: usize, const K: usize> {
    model: R,
    constraint: C,
    config: SimConfig<N>,
    t: f64,
    q: SVector<f64, N>,
    qd: SVector<f64, N>,
    measurement: Measurement<N>,
    filters: Option<(VelocityFilter<N>, VelocityFilter<N>)>,
    noise: Gaussian,
    /// The torque measurement noise's own stream, so the encoder noise of a
    /// seed is the same with torque noise on or off.
    torque_noise: Gaussian,
    /// The plant's friction: the config's, else the model's.
    friction: [JointFriction; N],
    /// Where the contact's friction spring is anchored (none out of contact).
    anchor: Option<Vector3<f64>>,
}

impl<R: RobotModel<N>, C: Constraint<N, Rows = Const<K>>, const N: usize, const K: usize>
    Simulator<R, C, N, K>
{
    /// A simulation starting at rest at `q0`, projected onto the constraint.
    ///
    /// # Errors
    /// [`Error::Invalid`] for a non-positive or non-finite `dt`, zero
    /// substeps, a negative Baumgarte rate or noise; [`Error::NonFinite`] for
    /// `q0`; [`Error::Unsolvable`] if no nearby state satisfies the constraint,
    /// with |phi(q0)| as the residual.
    pub fn new(
        model: R,
        constraint: C,
        q0: SVector<f64, N>,
        config: SimConfig<N>,
    ) -> Result<Self, Error> {
        Self::with_velocity(model, constraint, q0, SVector::zeros(), config)
    }

    /// As [`Simulator::new`], starting with velocity `qd0` (made admissible).
    ///
    /// # Errors
    /// As [`Simulator::new`].
    pub fn with_velocity(
        model: R,
        constraint: C,
        q0: SVector<f64, N>,
        qd0: SVector<f64, N>,
        config: SimConfig<N>,
    ) -> Result<Self, Error> {
        let valid = config.dt.is_finite()
            && config.dt > 0.0
            && config.substeps > 0
            && config.baumgarte.is_finite()
            && config.baumgarte >= 0.0
            && config.encoder_noise.is_finite()
            && config.encoder_noise >= 0.0
            && config
                .torque_noise
                .iter()
                .all(|x| x.is_finite() && *x >= 0.0);
        if !valid {
            return Err(Error::Invalid {
                what: "simulator needs dt > 0, substeps >= 1, baumgarte >= 0 and noise (encoder, torque) >= 0, all finite",
            });
        }
        ensure_finite("q0", q0.iter().chain(qd0.iter()))?;
        let friction = config
            .friction
            .unwrap_or_else(|| model.friction_parameters());
        let physical = |f: &JointFriction| {
            f.viscous >= 0.0
                && f.coulomb >= 0.0
                && f.offset.is_finite()
                && f.viscous.is_finite()
                && f.coulomb.is_finite()
        };
        if !friction.iter().all(physical) {
            return Err(Error::Invalid {
                what: "plant friction needs viscous >= 0 and coulomb >= 0, all finite",
            });
        }
        // clamp(-bound, bound) panics on a NaN or negative bound; no
        // limit is infinity.
        if config.limits && !model.effort_limits().iter().all(|bound| *bound > 0.0) {
            return Err(Error::Invalid {
                what: "the model's effort limits must be positive (infinite for none), not negative or NaN",
            });
        }
        let (mut q, mut qd) = (q0, qd0);
        let projected = project_onto_constraint::<R, C, N, K>(
            &model,
            &constraint,
            &mut q,
            &mut qd,
            &config.tolerance,
            START_ITERATIONS,
        );
        ensure_finite(
            "q0 projected onto the constraint",
            q.iter().chain(qd.iter()),
        )?;
        if projected.is_nan() || projected > START_TOLERANCE {
            // The residual is how far q0 is off: the failed iteration's own end is arbitrary.
            return Err(Error::Unsolvable {
                what: "projecting the initial state onto the constraint (is it within reach?)",
                residual: violation::<R, C, N, K>(&model, &constraint, &q0),
            });
        }
        let filters = match config.velocity_filter {
            Some(wn) => Some((
                // A run that starts in motion starts its filter on that motion,
                // not with a kick from a measured velocity of zero.
                VelocityFilter::moving(wn, FILTER_DAMPING, config.dt, &q, &qd)?,
                VelocityFilter::new(wn, FILTER_DAMPING, config.dt, &qd)?,
            )),
            None => None,
        };
        Ok(Simulator {
            model,
            constraint,
            config,
            t: 0.0,
            q,
            qd,
            measurement: Measurement {
                q,
                qd,
                qdd: SVector::zeros(),
                tau: SVector::zeros(),
            },
            filters,
            noise: Gaussian::new(config.seed),
            torque_noise: Gaussian::new(config.seed ^ TORQUE_NOISE_STREAM),
            friction,
            anchor: None,
        })
    }

    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.t
    }

    /// The true joint positions.
    pub fn q(&self) -> &SVector<f64, N> {
        &self.q
    }

    /// The true joint velocities.
    pub fn qd(&self) -> &SVector<f64, N> {
        &self.qd
    }

    /// What the controller measures.
    pub fn measurement(&self) -> &Measurement<N> {
        &self.measurement
    }

    /// The settings the simulation runs with.
    pub fn config(&self) -> &SimConfig<N> {
        &self.config
    }

    /// The robot model.
    pub fn model(&self) -> &R {
        &self.model
    }

    /// The true tool position (m, base frame).
    pub fn tool_position(&self) -> nalgebra::Vector3<f64> {
        let pose = self.model.forward_kinematics(&self.q);
        nalgebra::Vector3::new(pose[(0, 3)], pose[(1, 3)], pose[(2, 3)])
    }

    /// The projected dynamics at the measured state, under the simulated
    /// constraint: what a controller of this robot computes from.
    ///
    /// # Errors
    /// As [`ConstrainedDynamics::evaluate`].
    pub fn dynamics(&self, options: &Options) -> Result<ConstrainedDynamics<N, K>, Error> {
        ConstrainedDynamics::evaluate(
            &self.model,
            &self.constraint,
            &self.measurement.q,
            &self.measurement.qd,
            options,
        )
    }

    /// The torque the joints receive for `command`: passive joints zero,
    /// then the current limit, then the effort limits (with
    /// [`SimConfig::limits`]).
    pub fn applied_torque(&self, command: &SVector<f64, N>) -> SVector<f64, N> {
        let actuation = &self.config.actuation;
        let mut applied = actuation.apply(command);
        if let Some(limit) = &self.config.current_limit {
            applied = actuation.apply(&limit.saturate(&applied));
        }
        if self.config.limits {
            let effort = self.model.effort_limits();
            for (tau, bound) in applied.iter_mut().zip(effort) {
                *tau = tau.clamp(-bound, bound);
            }
        }
        applied
    }

    /// Applies `command` for one control period.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite command or a diverging state
    /// (the state is then left as it was), [`Error::Unsolvable`] from the plant.
    pub fn step(&mut self, command: &SVector<f64, N>) -> Result<StepReport<N, K>, Error> {
        // The substeps move the contact's anchor as they go; a step that
        // fails leaves it, with the state, as it was.
        let anchor = self.anchor;
        let report = self.step_substeps(command);
        if report.is_err() {
            self.anchor = anchor;
        }
        report
    }

    fn step_substeps(&mut self, command: &SVector<f64, N>) -> Result<StepReport<N, K>, Error> {
        ensure_finite("torque command", command.iter())?;
        let applied = self.applied_torque(command);
        let h = self.config.substep();
        let (mut q, mut qd) = (self.q, self.qd);
        let (mut violation, mut dissipated) = (0.0, 0.0);
        let mut start = None;
        let mut contact = None;
        for _ in 0..self.config.substeps {
            let (pushed, touch) = self.pushed(&q, &qd, &applied);
            let (modes, at_start) = self.friction_modes(&q, &qd, &pushed)?;
            if start.is_none() {
                (start, contact) = (Some(at_start), touch);
            }
            let (q1, mut qd1, work) = self.rk4(&q, &qd, &at_start, &applied, &modes, h)?;
            dissipated += work;
            let mut held = modes.stuck;
            let mut energy_before = None;
            if self.crossed_zero(&modes, &qd1, &mut held) {
                // Stopping a joint takes its kinetic energy: friction's too.
                energy_before = Some(self.kinetic_energy(&q1, &qd1));
                qd1 = Plant::<N, K>::evaluate(&self.model, &self.constraint, &q1, &qd1, 0.0)?
                    .stop(&qd1, &held, &self.config.tolerance)?;
            }
            (q, qd) = (q1, qd1);
            if self.config.project {
                violation = project_holding::<R, C, N, K>(
                    &self.model,
                    &self.constraint,
                    &mut q,
                    &mut qd,
                    &held,
                    &self.config.tolerance,
                    STEP_ITERATIONS,
                );
            }
            if let Some(before) = energy_before {
                dissipated += (before - self.kinetic_energy(&q, &qd)).max(0.0);
            }
            self.anchor = self.next_anchor(&q, &qd);
        }
        let Some(plant) = start else {
            return Err(Error::Invalid {
                what: "simulator needs substeps >= 1",
            });
        };
        ensure_finite("simulated state", q.iter().chain(qd.iter()))?;
        if !self.config.project {
            violation = self.violation_at(&q);
        }
        self.q = q;
        self.qd = qd;
        self.t += self.config.dt;
        self.measure(&plant.qdd, &applied);
        let limit = if self.config.limits {
            limit_exit(&self.model, &self.q, &self.qd)
        } else {
            None
        };
        Ok(StepReport {
            t: self.t,
            applied,
            plant,
            violation,
            dissipated,
            limit,
            contact,
        })
    }

    /// The contact's force at the current state, if there is a contact.
    pub fn contact(&self) -> Option<ContactForce> {
        self.contact_at(&self.q, &self.qd).map(|(force, _)| force)
    }

    /// The energy the contact's springs hold at the current state (J; 0
    /// without a contact).
    pub fn contact_energy(&self) -> f64 {
        self.config.contact.map_or(0.0, |c| {
            c.stored_energy(&self.tool_position(), self.anchor.as_ref())
        })
    }

    /// The contact's force at `(q, qd)` and the tool's linear Jacobian there.
    #[allow(non_snake_case)]
    fn contact_at(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
    ) -> Option<(ContactForce, nalgebra::SMatrix<f64, 3, N>)> {
        let contact = self.config.contact.as_ref()?;
        let tool = crate::kinematics::ToolKinematics::evaluate(&self.model, q, qd);
        let Jv = tool.linear_jacobian();
        let force = contact.force(&tool.position(), &(Jv * qd), self.anchor.as_ref());
        Some((force, Jv))
    }

    /// `applied` plus Jv^T F, the contact's force as joint torques, and
    /// that force (`applied` and none without a contact).
    #[allow(non_snake_case)]
    fn pushed(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        applied: &SVector<f64, N>,
    ) -> (SVector<f64, N>, Option<ContactForce>) {
        match self.contact_at(q, qd) {
            Some((contact, Jv)) => (applied + Jv.transpose() * contact.force, Some(contact)),
            None => (*applied, None),
        }
    }

    /// The contact's anchor after a substep ending at `(q, qd)`.
    fn next_anchor(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> Option<Vector3<f64>> {
        let contact = self.config.contact.as_ref()?;
        let tool = crate::kinematics::ToolKinematics::evaluate(&self.model, q, qd);
        let v = tool.linear_jacobian() * qd;
        contact.next_anchor(&tool.position(), &v, self.anchor.as_ref())
    }

    /// |phi(q)| at the current state.
    pub fn violation(&self) -> f64 {
        self.violation_at(&self.q)
    }

    /// The plant's joint friction parameters.
    pub fn friction(&self) -> &[JointFriction; N] {
        &self.friction
    }

    fn violation_at(&self, q: &SVector<f64, N>) -> f64 {
        violation::<R, C, N, K>(&self.model, &self.constraint, q)
    }

    fn kinetic_energy(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> f64 {
        0.5 * qd.dot(&(self.model.mass_matrix(q) * qd))
    }

    fn friction_modes(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        applied: &SVector<f64, N>,
    ) -> Result<(FrictionModes<N>, PlantAcceleration<N, K>), Error> {
        friction_modes(
            &self.model,
            &self.constraint,
            q,
            qd,
            applied,
            &self.friction,
            self.config.baumgarte,
            &self.config.tolerance,
        )
    }

    /// Marks as held every sliding joint whose velocity crossed zero during
    /// the substep (its slide ends there; whether it sticks is the next
    /// modes' call). Whether there was any.
    fn crossed_zero(
        &self,
        modes: &FrictionModes<N>,
        qd: &SVector<f64, N>,
        held: &mut [bool; N],
    ) -> bool {
        let mut crossed = false;
        for i in 0..N {
            let sliding = !modes.stuck[i] && self.friction[i].coulomb > 0.0 && modes.sign[i] != 0.0;
            if sliding && qd[i] * modes.sign[i] <= 0.0 {
                held[i] = true;
                crossed = true;
            }
        }
        crossed
    }

    /// qdd at `(q, qd)` with the friction `modes` held.
    fn acceleration(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        applied: &SVector<f64, N>,
        modes: &FrictionModes<N>,
    ) -> Result<PlantAcceleration<N, K>, Error> {
        let (pushed, _) = self.pushed(q, qd, applied);
        Plant::<N, K>::evaluate(&self.model, &self.constraint, q, qd, self.config.baumgarte)?
            .with_friction(&self.friction, modes, qd)
            .solve(&pushed, &modes.stuck, &self.config.tolerance)
    }

    /// One classical Runge-Kutta step of (q, qd)' = (qd, qdd(q, qd)) from
    /// `start`, the plant at `(q, qd)`, with the friction modes held; also
    /// the work of friction over it by the same quadrature.
    #[allow(clippy::type_complexity)]
    fn rk4(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        start: &PlantAcceleration<N, K>,
        applied: &SVector<f64, N>,
        modes: &FrictionModes<N>,
        h: f64,
    ) -> Result<(SVector<f64, N>, SVector<f64, N>, f64), Error> {
        let power = |plant: &PlantAcceleration<N, K>, v: &SVector<f64, N>| plant.friction.dot(v);
        let (a1, p1) = (start.qdd, power(start, qd));
        let (q2, v2) = (q + qd * (h / 2.0), qd + a1 * (h / 2.0));
        let s2 = self.acceleration(&q2, &v2, applied, modes)?;
        let (q3, v3) = (q + v2 * (h / 2.0), qd + s2.qdd * (h / 2.0));
        let s3 = self.acceleration(&q3, &v3, applied, modes)?;
        let (q4, v4) = (q + v3 * h, qd + s3.qdd * h);
        let s4 = self.acceleration(&q4, &v4, applied, modes)?;
        let work =
            (p1 + 2.0 * power(&s2, &v2) + 2.0 * power(&s3, &v3) + power(&s4, &v4)) * (h / 6.0);
        Ok((
            q + (qd + v2 * 2.0 + v3 * 2.0 + v4) * (h / 6.0),
            qd + (a1 + s2.qdd * 2.0 + s3.qdd * 2.0 + s4.qdd) * (h / 6.0),
            work,
        ))
    }

    fn measure(&mut self, plant_qdd: &SVector<f64, N>, applied: &SVector<f64, N>) {
        let q = self.q + self.noise.vector::<N>(self.config.encoder_noise);
        let tau = if self.config.torque_noise.iter().all(|x| *x == 0.0) {
            *applied
        } else {
            let unit = self.torque_noise.vector::<N>(1.0);
            applied + unit.component_mul(&self.config.torque_noise)
        };
        self.measurement = match &mut self.filters {
            Some((velocity, acceleration)) => {
                let qd = velocity.update(&q);
                let qdd = acceleration.update(&qd);
                Measurement { q, qd, qdd, tau }
            }
            None => Measurement {
                q,
                qd: self.qd,
                qdd: *plant_qdd,
                tau,
            },
        };
    }
}
