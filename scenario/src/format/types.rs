//! A validated scenario: what the runner simulates.

pub use crate::moves::{Move, Profile};
pub use crate::trajectory::Trajectory;

/// A value given as a number, or `start` (taken from the initial state).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Anchor {
    /// This value.
    Value(f64),
    /// Whatever the robot has at its initial state.
    Start,
}

/// The constraint of a scenario.
#[derive(Clone, Debug, PartialEq)]
pub enum ConstraintSpec {
    /// None: the free robot.
    None,
    /// The tool on the plane `normal . p = offset`.
    Plane {
        /// Plane normal (base frame).
        normal: [f64; 3],
        /// Offset (m) or `start`.
        offset: Anchor,
        /// A real surface, which can push but not pull: a run whose tool
        /// pulls on it (lambda > 0) fails, as the contact would separate.
        unilateral: bool,
    },
    /// The tool at a point (m), or where it starts.
    Point(Option<[f64; 3]>),
    /// Joint `index` (0-based) held at a value.
    Joint {
        /// 0-based joint.
        index: usize,
        /// Value (rad or m) or `start`.
        value: Anchor,
    },
}

/// One reference component.
#[derive(Clone, Debug, PartialEq)]
pub enum Signal {
    /// A constant.
    Constant(f64),
    /// `amplitude sin(omega t + phase) + offset`.
    Sine {
        /// A.
        amplitude: f64,
        /// w (rad/s).
        omega: f64,
        /// c.
        offset: f64,
        /// Phase (rad).
        phase: f64,
    },
    /// A point-to-point move through via points (`{move: [...], duration: ...}`).
    Move(Move),
    /// A joint solved so that the joint reference satisfies the (one-row) constraint.
    Solve,
    /// The joint's value at the start of the run (after projection onto
    /// the constraint), held: what "keep the joints at their initial
    /// positions" means on a constraint the given start lies off.
    Start,
}

impl Signal {
    /// Value, first and second time derivative at `t` (`Solve` gives zeros).
    pub fn at(&self, t: f64) -> [f64; 3] {
        match *self {
            Signal::Constant(c) => [c, 0.0, 0.0],
            Signal::Move(ref m) => m.at(t),
            Signal::Sine {
                amplitude,
                omega,
                offset,
                phase,
            } => {
                let (s, c) = (omega * t + phase).sin_cos();
                [
                    amplitude * s + offset,
                    amplitude * omega * c,
                    -amplitude * omega * omega * s,
                ]
            }
            Signal::Solve | Signal::Start => [0.0; 3],
        }
    }
}

impl Scenario {
    /// The scenario with every `start` joint reference replaced by that
    /// joint's value in `q` (the run's actual start), and a joint's move
    /// without `from` started there.
    pub fn with_start(&self, q: &[f64]) -> Scenario {
        let mut resolved = self.clone();
        for (signal, value) in resolved.joint_reference.iter_mut().zip(q) {
            match signal {
                Signal::Start => *signal = Signal::Constant(*value),
                Signal::Move(m) => *m = m.from_start(*value),
                _ => {}
            }
        }
        resolved
    }

    /// The scenario with each task move without `from` started at the
    /// tool's `position` (m, base frame) on its axis.
    pub fn with_tool_start(&self, position: &[f64; 3]) -> Scenario {
        let mut resolved = self.clone();
        let axes: Vec<usize> = self.linear_axes().collect();
        for (signal, axis) in resolved.task_reference.iter_mut().zip(axes) {
            if let Signal::Move(m) = signal {
                *m = m.from_start(position[axis]);
            }
        }
        resolved
    }

    /// Whether task axis `i` (in `task_axes` order) is a rotation.
    pub fn is_angular(&self, i: usize) -> bool {
        self.task_axes.get(i).is_some_and(|a| *a >= 3)
    }

    /// Whether the run reports the passive joints' coupling (a task law
    /// with passive joints, docs/control.md §5.5).
    pub fn reports_coupling(&self) -> bool {
        self.law.is_task_space() && !self.passive.is_empty()
    }

    /// The linear task axes (0 to 2), in order: the ones `task_reference` follows.
    pub fn linear_axes(&self) -> impl Iterator<Item = usize> + '_ {
        self.task_axes.iter().copied().filter(|a| *a < 3)
    }
}

/// The control law families of `projdyn::control`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Law {
    /// `JointMotion` (control.md §4.1, 4.4).
    JointMotion,
    /// `JointHybrid` (control.md §4.3, 4.5).
    JointHybrid,
    /// `ForcePriority` (control.md §4.6).
    ForcePriority,
    /// `TaskMotion` (control.md §5.1, 5.2).
    TaskMotion,
    /// `TaskHybrid` (control.md §5.3).
    TaskHybrid,
}

impl Law {
    /// Each law's name in scenario files.
    pub const NAMES: [(&'static str, Law); 5] = [
        ("joint_motion", Law::JointMotion),
        ("joint_hybrid", Law::JointHybrid),
        ("force_priority", Law::ForcePriority),
        ("task_motion", Law::TaskMotion),
        ("task_hybrid", Law::TaskHybrid),
    ];

    /// The name used in scenario files.
    pub fn name(&self) -> &'static str {
        Self::NAMES
            .iter()
            .find(|(_, law)| law == self)
            .map_or("?", |(name, _)| name)
    }

    /// Whether the law works in task (tool) coordinates.
    pub fn is_task_space(&self) -> bool {
        matches!(self, Law::TaskMotion | Law::TaskHybrid)
    }

    /// Whether the law controls a contact force.
    pub fn controls_force(&self) -> bool {
        matches!(
            self,
            Law::JointHybrid | Law::ForcePriority | Law::TaskHybrid
        )
    }
}

/// The desired contact force.
#[derive(Clone, Debug, PartialEq)]
pub enum ForceSpec {
    /// lambda_d in constraint coordinates (k values; N for tool constraints).
    Lambda(Vec<f64>),
    /// Gamma_d in joint space (n values, N m).
    Joint(Vec<f64>),
}

/// The task axes' names in scenario files: the tool origin along x, y, z;
/// rotation about x, y, z (as `projdyn::control::TaskSpace::axes` numbers them).
pub const AXIS_NAMES: [&str; 6] = ["x", "y", "z", "rx", "ry", "rz"];

/// The plant's joint friction.
#[derive(Clone, Debug, PartialEq)]
pub enum PlantFriction {
    /// The robot file's (the controller's model).
    Model,
    /// Given per joint: (viscous, coulomb, offset).
    Joints(Vec<[f64; 3]>),
}

/// A compliant table (or hold, for a point) in the plant where the
/// controller sees an ideal plane (or point): `plant.contact`
/// (projdyn::sim::PlaneContact, PointContact).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactSpec {
    /// Normal and tangential stiffness k (N/m).
    pub stiffness: f64,
    /// Normal and tangential damping c (N s/m).
    pub damping: f64,
    /// Coulomb coefficient mu at the tool (a plane's; 0 for a point).
    pub friction: f64,
}

/// A posture for the null space of a task law.
#[derive(Clone, Debug, PartialEq)]
pub struct PostureSpec {
    /// q_post, or `None` for the initial q.
    pub q: Option<Vec<f64>>,
    /// Kq (1/s^2).
    pub kp: f64,
    /// Dq (1/s).
    pub kd: f64,
}

/// Integral action on a task law's error (docs/control.md §5.6):
/// xdd_des += Ki z with z = the integral of e over time, each axis's
/// |Ki z| held within `limit`; an axis integrates only while its |e| is
/// within `zone`, and none while a joint's command is at its effort limit
/// (anti-windup: a large move does not fill the integral on its way).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IntegralSpec {
    /// Ki (1/s^3).
    pub ki: f64,
    /// The most acceleration the term commands per axis (m/s^2 on linear
    /// axes, rad/s^2 on rotations).
    pub limit: f64,
    /// The error within which an axis integrates (m or rad); unbounded
    /// when not given.
    pub zone: f64,
}

/// A figure of a run, per axis (a joint of a joint law, a task axis, a
/// force component), as the results report it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Metric {
    /// max |e_i| from the first sample on the reference to the end.
    MaxError,
    /// max |e_i| over the settle window.
    SteadyError,
    /// mean |e_i| over the settle window.
    SteadyMeanError,
    /// |e_i| at the end.
    FinalError,
    /// max |force error_i| over the settle window.
    SteadyForceError,
}

impl Metric {
    /// Each metric's name in scenario files.
    pub const NAMES: [(&'static str, Metric); 5] = [
        ("max_error", Metric::MaxError),
        ("steady_error", Metric::SteadyError),
        ("steady_mean_error", Metric::SteadyMeanError),
        ("final_error", Metric::FinalError),
        ("steady_force_error", Metric::SteadyForceError),
    ];

    /// The name used in scenario files.
    pub fn name(&self) -> &'static str {
        Self::NAMES
            .iter()
            .find(|(_, m)| m == self)
            .map_or("?", |(name, _)| name)
    }
}

/// How a run's figure must relate to the thesis's number.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Agreement {
    /// At most the thesis's (a model-exact replay has no friction, stylus
    /// or noise, so its error should not exceed the hardware's).
    UpperBound,
    /// Within this factor of the thesis's, either way.
    Factor(f64),
    /// Not reproduced: ours is above the thesis's, for the reason given.
    /// Checked, so a change that does reproduce it is noticed.
    Differs,
}

/// One number the thesis reports, beside the same figure of the run.
#[derive(Clone, Debug, PartialEq)]
pub struct Comparison {
    /// Which figure.
    pub metric: Metric,
    /// Which axis: `e1`... (joints), `x`, `rx`... (task axes), `f1`...
    /// (joint forces) or `lambda1`... (constraint coordinates).
    pub axis: String,
    /// The thesis's value (rad, m, N m or N).
    pub thesis: f64,
    /// How ours must relate to it.
    pub agreement: Agreement,
    /// Why that tolerance (shown in the comparison table).
    pub why: String,
}

/// The simulator's noise.
#[derive(Clone, Debug, PartialEq)]
pub struct NoiseSpec {
    /// Standard deviation of the encoder noise (rad or m).
    pub encoder: f64,
    /// The velocity filter's natural frequency (rad/s); `None`: exact qd.
    pub filter_wn: Option<f64>,
    /// Standard deviation of the torque noise per joint (N m or N).
    pub torque: Vec<f64>,
    /// Seed of the noise stream.
    pub seed: u64,
}

/// Where a robot comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum RobotSource {
    /// A bundled robot, compiled in (`projdyn_robots`), by name.
    Bundled(String),
    /// A robot file, compiled when the run starts (`projdyn_jit`).
    File {
        /// The file as the scenario names it.
        display: String,
        /// The chain read from the file (its tip applied, for a URDF) when
        /// the scenario was loaded: the run compiles this, so the file is
        /// read once and cannot change between the check and the run.
        chain: std::sync::Arc<projdyn_codegen::chain::Chain>,
        /// What the file raised that is allowed (an inertia that breaks
        /// the triangle inequality), one line each with its location.
        warnings: Vec<String>,
    },
}

impl RobotSource {
    /// The robot file's warnings; none for a bundled robot (its build said them).
    pub fn warnings(&self) -> &[String] {
        match self {
            RobotSource::Bundled(_) => &[],
            RobotSource::File { warnings, .. } => warnings,
        }
    }

    /// How the results table names it: the name, or the file as given.
    pub fn label(&self) -> &str {
        match self {
            RobotSource::Bundled(name) => name,
            RobotSource::File { display, .. } => display,
        }
    }
}

/// The model the controller computes with.
#[derive(Clone, Debug, PartialEq)]
pub enum ModelSource {
    /// The plant's own: a perfect model.
    Plant,
    /// Another robot of as many joints (a perturbed file, a CAD estimate).
    Robot(RobotSource),
    /// The plant with base parameters `projdyn identify` wrote (its
    /// `identified.yaml`): the parameters a fit cannot see keep the plant's
    /// values, the dynamics are the identified ones exactly.
    Identified {
        /// The file as the scenario names it.
        display: String,
        /// Each base parameter's name and value, in the file's order.
        base: Vec<(String, f64)>,
    },
    /// The plant's own file with its parameters scaled: a model error of a
    /// known size.
    Scaled {
        /// How the table names it: `scaled (mass 1.1, inertia 0.9)`.
        label: String,
        /// The factors, one per joint each.
        scale: ModelScale,
    },
}

/// Factors on the plant's parameters, one per joint (1 leaves a value).
#[derive(Clone, Debug, PartialEq)]
pub struct ModelScale {
    /// On each link's mass (its centre of mass stays where it is).
    pub mass: Vec<f64>,
    /// On each link's rotational inertia about its centre of mass.
    pub inertia: Vec<f64>,
    /// On each joint's viscous and Coulomb friction (and its offset).
    pub friction: Vec<f64>,
    /// On each motor's armature.
    pub armature: Vec<f64>,
}

impl ModelSource {
    /// How the results table names it (`-` for the plant's own).
    pub fn label(&self) -> &str {
        match self {
            ModelSource::Plant => "-",
            ModelSource::Robot(robot) => robot.label(),
            ModelSource::Identified { display, .. } => display,
            ModelSource::Scaled { label, .. } => label,
        }
    }

    /// The model file's warnings: a robot file's own; an identified or
    /// scaled model is the plant's file, whose warnings are the plant's.
    pub fn warnings(&self) -> &[String] {
        match self {
            ModelSource::Robot(robot) => robot.warnings(),
            _ => &[],
        }
    }
}

/// How long a joint may sit at its effort limit, by default, in a run that
/// counts as met (s): ten control periods at 1 kHz.
pub const DEFAULT_SATURATION: f64 = 0.01;

/// A validated scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    /// The file stem.
    pub name: String,
    /// The file as given.
    pub file: String,
    /// What it replays.
    pub description: String,
    /// What the joint angles are, for the joint figures' titles (e.g. a
    /// convention other than the hardware's), where the file says.
    pub angles: Option<String>,
    /// The plant: the robot the simulator integrates.
    pub robot: RobotSource,
    /// The controller's model of it (the plant's own unless the file says).
    pub model: ModelSource,
    /// The constraint.
    pub constraint: ConstraintSpec,
    /// Passive joints, 0-based.
    pub passive: Vec<usize>,
    /// The law.
    pub law: Law,
    /// Kp / G_P.
    pub kp: f64,
    /// Kd / G_D.
    pub kd: f64,
    /// G_f / K_f.
    pub force_gain: f64,
    /// Task axes for task laws: 0, 1, 2 the tool along x, y, z; 3, 4, 5
    /// rotation about x, y, z ([`AXIS_NAMES`]).
    pub task_axes: Vec<usize>,
    /// The joint posture in the task's null space (task laws).
    pub posture: Option<PostureSpec>,
    /// Integral action on the task error (task laws; off by default).
    pub integral: Option<IntegralSpec>,
    /// Model-based Coulomb friction compensation at rest (task laws; off by
    /// default, `None`): a joint the measurement shows at rest, its speed
    /// within this band (rad/s or m/s; 0: exactly at rest), gets its model's
    /// Coulomb torque in the direction the law drives it (docs/control.md §5.6).
    pub friction_compensation: Option<f64>,
    /// R_d, the tool orientation angular axes hold, row-major; `None` for the initial one.
    pub orientation: Option<[[f64; 3]; 3]>,
    /// Use Aghili's Mp (control.md §3 (b)) instead of the default (a).
    pub aghili: bool,
    /// How a task law's null space cancels the passive joints' torque.
    pub compensation: projdyn::control::Compensation,
    /// Initial q.
    pub q0: Vec<f64>,
    /// Initial qd.
    pub qd0: Vec<f64>,
    /// Joint reference (one per joint) for joint laws; empty when they
    /// follow `joint_trajectory`.
    pub joint_reference: Vec<Signal>,
    /// The joint laws' reference from a file, instead of `joint_reference`.
    pub joint_trajectory: Option<Trajectory>,
    /// Task reference for task laws, one per linear task axis (angular
    /// axes hold `orientation`); empty when they follow `task_trajectory`.
    pub task_reference: Vec<Signal>,
    /// The task laws' reference from a file (the linear axes' coordinates),
    /// instead of `task_reference`.
    pub task_trajectory: Option<Trajectory>,
    /// The desired force, for force laws.
    pub force: Option<ForceSpec>,
    /// Simulated time (s).
    pub duration: f64,
    /// Control period (s).
    pub dt: f64,
    /// Steady state starts here (s).
    pub settle: f64,
    /// Sampling of the CSV and plots (s), a multiple of `dt`.
    pub output_dt: f64,
    /// `(torque constants, channel A, total A)`.
    pub saturation: Option<(Vec<f64>, f64, f64)>,
    /// Encoder and torque noise, the velocity filter.
    pub noise: Option<NoiseSpec>,
    /// Bound on the steady error (max over the settle window, rad or m).
    pub expect_position: Option<f64>,
    /// Bound on the max error from the first sample on the reference (rad or m).
    pub expect_max: Option<f64>,
    /// Bound on the steady-state force error (N m or N).
    pub expect_force: Option<f64>,
    /// Bound on the steady-state orientation error (rad, task laws with angular axes).
    pub expect_orientation: Option<f64>,
    /// The run is expected to be refused at the start (docs/control.md §5.5):
    /// a refusal then counts as met, a run that starts as missed.
    pub expect_refused: bool,
    /// The longest a joint may sit at its effort limit (s; default
    /// [`DEFAULT_SATURATION`]) for the run to count as met.
    pub expect_saturation: f64,
    /// The plant's friction.
    pub plant_friction: PlantFriction,
    /// The plant's plane as a compliant contact with friction, where the
    /// constraint (which the controller projects onto) is ideal.
    pub contact: Option<ContactSpec>,
    /// Effort limits clamp the torque and leaving a position or velocity limit fails the run.
    pub limits: bool,
    /// What the thesis reports for this case, in its words.
    pub thesis: Option<String>,
    /// The thesis's numbers, each beside the same figure of the run.
    pub compare: Vec<Comparison>,
}
