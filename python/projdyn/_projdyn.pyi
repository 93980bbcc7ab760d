"""Types of projdyn's extension module, `projdyn._projdyn`.

Written by python/tools/write_stubs.py from the module's own docstrings
(python/tests/test_stubs.py checks that they agree)."""

from os import PathLike
from typing import Any, Dict, List, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

ArrayLike = npt.ArrayLike
Array = npt.NDArray[np.float64]

__version__: str

def bundled_robots() -> List[str]:
    """The names of the robots compiled into the package."""

def simulate(path: Union[str, PathLike]) -> Dict[str, Any]:
    """Runs a scenario file (the scenario format of `projdyn simulate`,
    scenarios/README.md) and returns its time series and summary: a dict
    with `t` (k,) and `q`, `qd`, `q_d`, `qd_d`, `x`, `x_d`, `task_error`,
    `tau`, `gamma_c`, `gamma_c_hat`, `gamma_d`, `lambda`, `lambda_d`,
    `tool_force`, `tool_velocity` (vx, vy, vz, wx, wy, wz) and
    `null_space_torque` (k, width; width 0 for a joint law) as series.csv
    names them, `coupling` (k,) for a
    task law with passive joints, and `summary`: the results table's figures
    (`met`, `failure`, `refusal`, `missed`, the errors, the settle
    window `steady_window` (from, to) in s and `steady_trend`, the worst
    axis's largest error over the window's last half over its first half,
    `peak_torque`) and its Markdown `row`. The kept samples are one every `output_dt`, at most
    20,000 (a longer run keeps them at the coarser interval that gives
    20,000). The run holds no GIL.

    Raises FileNotFoundError for a missing file, ValueError for a scenario
    the runner refuses (file, line:col, field) or a run that cannot go on
    (the time and the reason)."""

def identify(robot: Robot, t: ArrayLike, q: ArrayLike, tau: ArrayLike, *, qd: Optional[ArrayLike] = None, qdd: Optional[ArrayLike] = None, cutoff: float = 10.0, decimate: Optional[int] = None, torque_lag: float = 0.0, reversal_window: Optional[float] = None, physical: bool = False) -> Dict[str, Any]:
    """Fits the robot's base parameters to measured torques (weighted least
    squares, Gautier 1990; the method of `projdyn identify`): `t` (k,) in s,
    uniformly spaced unless `qd` and `qdd` are given; `q`, `tau` (k, dof)
    in rad or m and N m or N. Without `qd` and `qdd` they are estimated by a
    zero-phase low-pass at `cutoff` Hz and the samples decimated (every
    `decimate`-th; by default floor(0.4 fs / cutoff)); `torque_lag` (s) is
    how long the torque samples lag the motion they belong to. Each joint's
    samples within `reversal_window` s of a sign change of its qd are left
    out (its friction sticks there); by default 1 / cutoff where qd is
    estimated, only on joints whose Coulomb friction a first fit finds.

    Returns a dict: `names` and `values` of the base parameters (in the
    robot's `base_parameter_names` order), `std_dev` (each value's standard
    deviation, its units) and `relative_std_dev` (the same over the value's
    magnitude, in %, as `projdyn identify` prints it), `condition` (of the weighted
    observation matrix), `joint_sigma` and `residual_rms` per joint (N m),
    `t` of the samples kept and `decimate`. With `physical=True` (as
    `projdyn identify --physical`), also `physical`: a dict of the
    physically consistent standard parameters nearest the fit, `standard`
    (standard_parameter_count,) in `standard_parameter_names` order (every
    body's pseudo-inertia positive definite, armature and friction
    positive; the robot file's values decide what the data cannot see),
    their `base` parameters, `chi_squared` (their distance from the fit in
    its own measure; the robot file's: `file_chi_squared`), `steps` and
    `converged`; `robot.with_standard_parameters(physical["standard"])` is
    that robot. Raises ValueError naming the
    argument or the sample (by its time) for bad shapes, non-finite values,
    too few samples or motion that does not excite every base parameter."""

def identify_payload(robot: Robot, t: ArrayLike, q: ArrayLike, tau: ArrayLike, *, qd: Optional[ArrayLike] = None, qdd: Optional[ArrayLike] = None, cutoff: float = 10.0, decimate: Optional[int] = None, torque_lag: float = 0.0, reversal_window: Optional[float] = None) -> Dict[str, Any]:
    """Fits the ten parameters of a payload on the robot's tool (the method of
    `projdyn identify --payload`), the robot's own parameters as its file
    has them: the torques the robot alone does not explain against the
    payload regressor, by weighted least squares. Arguments as `identify`.

    Returns a dict: `names` (XXp XYp XZp YYp YZp ZZp: inertia about the
    tool origin, tool axes, kg m^2; MXp MYp MZp: first moment, kg m; Mp: kg),
    `values`, `std_dev`, `mass` (kg), `com` (3,) (m, tool frame),
    `inertia_about_com` (3, 3) (kg m^2, tool axes), `condition`,
    `residual_rms` per joint and `t` of the samples kept. Raises ValueError
    as `identify`, or for motion that does not excite all ten (named)."""

def excite(robot: Robot, *, harmonics: int = 5, frequency: float = 0.1, iterations: int = 1500, samples: int = 100, seed: int = 1, dt: float = 0.01, above: Optional[float] = None, workspace: Optional[Tuple[Tuple[float, float, float], Tuple[float, float, float]]] = None, links: Optional[Union[str, List[int]]] = None) -> Dict[str, Any]:
    """An excitation trajectory for identification (the method of `projdyn
    excite`): per joint a finite Fourier series of `harmonics` harmonics of
    `frequency` Hz (Swevers 1997), its coefficients searched (`iterations`
    steps of an evolution strategy, `seed`) for the smallest condition
    number of the base observation matrix over `samples` points a period,
    within 95 % of the position, speed and effort limits, and with the
    tool's origin above `above` m (z, base frame) and inside `workspace`
    (`(lower xyz, upper xyz)`, m) where given; `links` (`"all"`, or a list
    of link numbers from 1) bounds those links' frame origins too (an elbow
    above the table; a bundled robot's from its robot file).

    Returns a dict: `frequency`, `period` (s), `condition`, `offset`
    (dof,), `a` and `b` (dof, harmonics) (the sine and cosine coefficients
    of qd, rad/s), and one period sampled every `dt` s: `t` (k,), `q`, `qd`,
    `qdd` (k, dof). Raises ValueError for options out of range or a robot
    whose limits no trajectory satisfies."""

class Robot:
    """A robot: its joints, limits, friction and parameters, and every function
    the generator emits (numpy float64 in and out; a `(dof,)` argument gives
    one result, a `(k, dof)` argument k results stacked on a leading axis).

    `Robot(path, tip=None)` loads a robot file and compiles its functions
    in memory: robot YAML (a DH table, or the URDF form naming a URDF file
    and its tip), or a `.urdf` file with `tip`, the link where the chain
    ends. It raises FileNotFoundError for a missing file and ValueError for
    a file the generator refuses (the message names the file, line:col,
    joint and field); what the generator allows but warns about (an
    inertia that breaks the triangle inequality) is a UserWarning.
    `Robot.bundled(name)` gives a bundled robot's generated code instead.

    Units: rad and N m for revolute joints, m and N for prismatic ones;
    positions in m, every vector and matrix in the base frame."""

    def __init__(self, path: Union[str, PathLike], tip: Optional[str] = None) -> None: ...
    @staticmethod
    def bundled(name: str) -> Robot:
        """A bundled robot (`projdyn.bundled_robots()` lists them): its
        generated code, compiled into the package."""
    @property
    def name(self) -> str:
        """The robot's name."""
    @property
    def dof(self) -> int:
        """Degrees of freedom."""
    @property
    def is_bundled(self) -> bool:
        """Whether this is a bundled robot's generated code (else a file
        compiled in memory)."""
    @property
    def joint_names(self) -> List[str]:
        """Joint names, base to tip."""
    @property
    def position_limits(self) -> Array:
        """(dof, 2): each joint's lower and upper position limit (rad or m),
        infinite where the file gives none."""
    @property
    def velocity_limits(self) -> Array:
        """(dof,): each joint's speed limit (rad/s or m/s), infinite where none is given."""
    @property
    def effort_limits(self) -> Array:
        """(dof,): each joint's torque or force limit (N m or N), infinite where none is given."""
    @property
    def friction_parameters(self) -> Array:
        """(dof, 3): each joint's friction coefficients viscous (N m s/rad),
        Coulomb (N m) and offset (N m), as `friction(qd)` = viscous qd +
        coulomb sgn(qd) + offset uses them (N s/m, N, N for prismatic joints)."""
    @property
    def gravity_acceleration(self) -> Array:
        """(3,): gravity in the base frame (m/s^2)."""
    @property
    def standard_parameter_names(self) -> List[str]:
        """Names of the standard parameters, 14 per joint j: XXj, XYj, XZj, YYj,
        YZj, ZZj (inertia about the link frame's origin, kg m^2), MXj, MYj,
        MZj (first moment, kg m), Mj (kg), Iaj (armature), Fvj, Fcj, Foj
        (viscous, Coulomb friction, offset)."""
    @property
    def standard_parameters(self) -> Array:
        """The robot file's standard parameters, in `standard_parameter_names` order."""
    @property
    def base_parameter_names(self) -> List[str]:
        """Names of the base parameters (a name ending in R: others regrouped into it)."""
    @property
    def base_parameters(self) -> Array:
        """The robot file's base parameters, in `base_parameter_names` order."""
    @property
    def base_parameter_combinations(self) -> List[List[Tuple[int, float]]]:
        """Each base parameter as a list of (standard parameter index,
        coefficient): base = sum of coefficient * standard, its own first."""
    @property
    def functions(self) -> List[str]:
        """The names of the functions, as the methods are named."""
    def with_base_parameters(self, base: ArrayLike) -> Robot:
        """This robot with the base parameters `base` (base_parameter_count,),
        in `base_parameter_names` order, as `projdyn.identify` returns them
        in its "values": its dynamics are the identified ones exactly; the
        parameters a fit cannot see keep the file's values, each base
        parameter's own one takes what makes its combination `base`.
        Compiled in memory like `Robot(path)`; a bundled robot is rebuilt
        from its robot file. The result is an ordinary loaded robot: every
        function, identification, and a `projdyn.Controller`'s model.

        Raises ValueError for a shape other than (base_parameter_count,), a
        value that is not finite, or values that make no robot (a mass that
        is not positive once the hidden parameters are added back)."""
    def with_standard_parameters(self, standard: ArrayLike) -> Robot:
        """This robot with the standard parameters `standard`
        (standard_parameter_count,), 14 per joint in
        `standard_parameter_names` order (the inertia about each body
        frame's origin, first moment, mass, armature, viscous, Coulomb and
        offset friction), as `projdyn.identify(..., physical=True)` returns
        them, or a file's perturbed: the same kinematics, their dynamics.
        Compiled in memory like `Robot(path)`; a bundled robot is rebuilt
        from its robot file.

        Raises ValueError for a shape other than (standard_parameter_count,),
        a value that is not finite, or a first moment on a body of zero mass."""
    def write_robot_file(self, path: Union[str, PathLike]) -> None:
        """Writes this robot as a robot file that the CLI, the build-time
        generator and `Robot(path)` read as it is: the robot YAML at `path`
        (ending in `.yaml`; its `name` is the robot's) and the URDF it names
        beside it (the same name ending in `.urdf`), both written whole or
        not at all, the URDF first. A robot from
        `with_standard_parameters(identify(..., physical=True)["physical"]["standard"])`
        becomes a file a controller's model or `robots/` can take. Nothing
        else is touched.

        Raises ValueError for a path not ending in `.yaml`, OSError if a
        file cannot be written."""
    def forward_kinematics(self, q: ArrayLike) -> Array:
        """Tool frame in the base frame (4, 4): a homogeneous transform, position in m."""
    def jacobian(self, q: ArrayLike) -> Array:
        """Geometric Jacobian J(q) (6, dof): rows 0-2 the linear velocity of the
        tool origin (m/s), rows 3-5 the angular velocity (rad/s), base frame."""
    def jacobian_dot_qd(self, q: ArrayLike, qd: ArrayLike) -> Array:
        """J-dot(q, qd) qd (6,): the tool origin's linear (m/s^2) and angular
        (rad/s^2) acceleration at qdd = 0, base frame."""
    def mass_matrix(self, q: ArrayLike) -> Array:
        """Joint-space inertia matrix M(q) (dof, dof), symmetric positive
        definite, each joint's armature on its diagonal."""
    def coriolis(self, q: ArrayLike, qd: ArrayLike) -> Array:
        """Coriolis and centrifugal torques b(q, qd) = C(q, qd) qd (dof,), without gravity."""
    def gravity(self, q: ArrayLike) -> Array:
        """Gravity torques g(q) (dof,)."""
    def friction(self, qd: ArrayLike) -> Array:
        """Joint friction viscous qd + coulomb sgn(qd) + offset (dof,), sgn(0) = 0."""
    def dynamics(self, q: ArrayLike, qd: ArrayLike) -> Tuple[Array, Array, Array, Array]:
        """(M, b, g, friction) in one pass: the inertia matrix (dof, dof), the
        Coriolis, gravity and friction torques (dof,) each."""
    def kinematics(self, q: ArrayLike, qd: ArrayLike) -> Tuple[Array, Array, Array]:
        """(pose, J, J-dot qd) in one pass: as `forward_kinematics`, `jacobian`
        and `jacobian_dot_qd`."""
    def inverse_dynamics(self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike) -> Array:
        """Inverse dynamics tau = M(q) qdd + b(q, qd) + g(q) + friction(qd)
        (dof,): the joint torques (N m) or forces (N) the motors deliver."""
    def mass_matrix_inverse(self, q: ArrayLike) -> Array:
        """The inverse of the inertia matrix, M(q)^-1 (dof, dof)."""
    def forward_dynamics(self, q: ArrayLike, qd: ArrayLike, tau: ArrayLike) -> Array:
        """Forward dynamics qdd (dof,): the joint accelerations with
        M(q) qdd + b(q, qd) + g(q) + friction(qd) = tau."""
    def jacobian_derivative(self, q: ArrayLike, qd: ArrayLike) -> Array:
        """J-dot(q, qd) (6, dof), the time derivative of the geometric Jacobian,
        rows as in `jacobian`, base frame."""
    def inverse_dynamics_derivatives(self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike) -> Tuple[Array, Array]:
        """(d tau / d q, d tau / d qd), each (dof, dof), column j the derivative
        by joint j; friction's Coulomb part has derivative zero. d tau / d qdd
        is `mass_matrix`."""
    def forward_dynamics_derivatives(self, q: ArrayLike, qd: ArrayLike, tau: ArrayLike) -> Tuple[Array, Array, Array]:
        """(d qdd / d q, d qdd / d qd, d qdd / d tau = M^-1), each (dof, dof), at
        qdd = forward_dynamics(q, qd, tau)."""
    def regressor(self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike) -> Array:
        """The regressor Y (dof, len(standard_parameters)): Y @ standard_parameters
        is inverse_dynamics."""
    def base_regressor(self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike) -> Array:
        """The base regressor (dof, len(base_parameters)): its product with
        base_parameters is inverse_dynamics."""
    def payload_regressor(self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike) -> Array:
        """The payload regressor (dof, 10): the torques of a rigid body fixed to
        the tool frame per unit of XX, XY, XZ, YY, YZ, ZZ (inertia about the
        tool origin, tool axes, kg m^2), MX, MY, MZ (first moment, kg m), M (kg)."""

class Controller:
    """A projected inverse-dynamics controller for any plant: the laws of the
    scenario files (joint_motion, joint_hybrid, force_priority,
    task_motion, task_hybrid; docs/controllers.md), the constraint's
    projection and the force estimate inside.

    `Controller(robot, law, *, kp, kd, q0, ...)` takes the fields of a
    scenario file (scenarios/README.md) as keywords: those of its
    `controller:` block (`law`, `kp`, `kd`, `force_gain`, `task`,
    `inertia`, `compensation`, `posture`, `friction_compensation` (True,
    or `{"rest_band": 0.002}` for a measured speed that noise keeps off
    zero), `integral`), and `constraint`, `passive`,
    `reference`, `force` and `model` as the file writes them (dicts and
    lists; numbers or expressions in `pi`). `q0` is the start: the task's
    orientation, the posture and a `start` anchor are taken there.
    `robot` is the controller's model (a `projdyn.Robot`): a bundled
    robot's generated code, or a loaded one as it was compiled (with the
    parameters `Robot.with_base_parameters` gave it); `model` names
    another in the scenario's words.
    `Controller.from_scenario(path)` takes a scenario file's controller.

    Each step, `tau = ctrl(t, q, qd)` gives the joint torque (N m or N;
    zero on passive joints) for the measured state at `t` (s, the
    reference's time). The next step's force estimate assumes the plant
    applied it; `ctrl.applied(tau)` corrects that when the plant clipped it.

    Raises ValueError for fields the scenario format refuses (naming the
    field and what is valid), and from a call for a state of the wrong
    shape, non-finite values, or a state the law has no solution for."""

    def __init__(self, robot: Robot, law: str, *, q0: ArrayLike, kp: Any = None, kd: Any = None, force_gain: Any = None, task: Any = None, inertia: Any = None, compensation: Any = None, posture: Any = None, constraint: Any = None, passive: Any = None, reference: Any = None, force: Any = None, model: Any = None) -> None: ...
    @staticmethod
    def from_scenario(path: Union[str, PathLike]) -> Controller:
        """The controller of a scenario file (the format of `projdyn
        simulate`, scenarios/README.md): its model, constraint and law,
        started at its `initial.q`. Raises FileNotFoundError for a missing
        file, ValueError for one the runner refuses."""
    def __call__(self, t: float, q: ArrayLike, qd: ArrayLike) -> Array:
        """Call self as a function."""
    def applied(self, tau: ArrayLike) -> None:
        """The torque (dof,) the plant applied after the last call (its effort
        limits clipped it, or an actuator model changed it): the next force
        estimate is made from it instead of the commanded one."""
    @property
    def estimate(self) -> Array:
        """Gamma_c_hat (dof,): the constraint force (N m or N per joint)
        estimated at the last step, which a force law compensates next."""
    @property
    def q0(self) -> Array:
        """The start (dof,) the controller was built for (`initial.q`, or the
        `q0` keyword): the task's orientation, the posture and a `start`
        anchor were taken there."""
    @property
    def dof(self) -> int:
        """The joint count: the length of q, qd and the torque."""
    @property
    def law(self) -> str:
        """The law, as the scenario format names it (`task_motion`, ...)."""
