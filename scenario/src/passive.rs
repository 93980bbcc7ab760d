//! What a passive joint allows (docs/control.md §5.5): before a task law
//! with passive joints runs, the law is evaluated once at the start on the
//! controller's model, and the joint accelerations it would cause are set
//! against the robot's speed limits and the task's own time scale.
//!
//! ```text
//!   qdd_0     = inv(Mp) (P (Gamma_0 - h) + Dp qd)      the law's torque at the start
//!   t_j       = (v_j - |qd_j|) / |qdd_0,j|              time to joint j's speed limit
//!   t_task    = 1 / sqrt(Kp)                            the task's time constant
//!   refused  if min_j t_j < t_task / 4,  warned if min_j t_j < t_task / 2
//! ```
//!
//! A passive joint takes its motion from the coupling alone: gravity or
//! Coriolis torque on it that the actuated joints cannot hold through the
//! off-diagonal inertia sends it, and the links it carries, off at once.
//! Where that happens within a quarter of the time the task needs to
//! respond, no gain schedule of this law keeps the arm inside its limits
//! (the light wrist of a UR5 with wrist_1 passive reaches its 3.2 rad/s in
//! 22 to 24 ms at Kp 4, 9 and 25 alike), so the run is refused before it starts
//! with the joint, its acceleration and the coupling named.

use nalgebra::{DMatrix, DVector, Matrix3, SVector, Vector3};
use projdyn::kinematics::orientation_error;
use projdyn::{ConstrainedDynamics, RobotModel};

/// The forecast at the start of a task law with passive joints.
#[derive(Clone, Debug, PartialEq)]
pub struct Forecast {
    /// The coupling at the start, sigma_min(J*) / sigma_min(J) ([`crate::sample::Sample::coupling`]).
    pub coupling: f64,
    /// The joint that reaches its speed limit first (0-based).
    pub joint: usize,
    /// Its name.
    pub name: String,
    /// Its acceleration at the start (rad/s^2 or m/s^2).
    pub acceleration: f64,
    /// Its speed limit.
    pub limit: f64,
    /// When it would reach it at that acceleration (s).
    pub time_to_limit: f64,
    /// The task's time constant 1 / sqrt(Kp) (s).
    pub task_time: f64,
}

/// How far below the task's time constant the time to a speed limit may
/// fall before the run is refused.
pub const REFUSAL_FRACTION: f64 = 0.25;

/// How far below the task's time constant it may fall before a warning.
pub const WARNING_FRACTION: f64 = 0.5;

impl Forecast {
    /// The forecast from the dynamics and the law's torque at the start.
    pub fn at_start<const N: usize, const K: usize>(
        d: &ConstrainedDynamics<N, K>,
        tau: &SVector<f64, N>,
        coupling: f64,
        limits: &[f64; N],
        names: &[&str],
        kp: f64,
    ) -> Forecast {
        let qdd = d.acceleration(tau);
        let time = |j: usize| {
            let margin = (limits[j] - d.qd()[j].abs()).max(0.0);
            if qdd[j] == 0.0 {
                f64::INFINITY
            } else {
                margin / qdd[j].abs()
            }
        };
        let joint = (0..N)
            .min_by(|a, b| time(*a).total_cmp(&time(*b)))
            .unwrap_or(0);
        Forecast {
            coupling,
            joint,
            name: names.get(joint).copied().unwrap_or("").to_string(),
            acceleration: qdd.get(joint).copied().unwrap_or(0.0),
            limit: limits.get(joint).copied().unwrap_or(f64::INFINITY),
            time_to_limit: time(joint),
            task_time: if kp > 0.0 {
                1.0 / kp.sqrt()
            } else {
                f64::INFINITY
            },
        }
    }

    /// Whether the run cannot be tracked within the limits: a joint at its
    /// speed limit within [`REFUSAL_FRACTION`] of the task's time constant.
    pub fn refuses(&self) -> bool {
        self.time_to_limit < REFUSAL_FRACTION * self.task_time
    }

    /// Whether the run may leave the limits: a joint at its speed limit
    /// within [`WARNING_FRACTION`] of the task's time constant (a warning
    /// before the run).
    pub fn warns(&self) -> bool {
        self.time_to_limit < WARNING_FRACTION * self.task_time
    }

    /// One line: the joint, its acceleration, the time, the coupling.
    pub fn describe(&self) -> String {
        let verdict = if self.refuses() {
            "under a quarter of"
        } else {
            "under half"
        };
        format!(
            "at the start the law accelerates joint {} ({}) at {:.1} per s^2, to its speed limit {} in {:.3} s, {verdict} the task's time constant 1/sqrt(Kp) = {:.3} s; coupling sigma_min(J*)/sigma_min(J) = {:.2} (docs/control.md 5.5)",
            self.joint + 1,
            self.name,
            self.acceleration,
            projdyn_input::number::exact(self.limit),
            self.time_to_limit,
            self.task_time,
            self.coupling
        )
    }
}

/// How far from the target (m or rad, the task's largest axis) a held
/// joint may leave the tool before the run is refused.
pub const REACH_TOLERANCE: f64 = 1e-3;

/// The passive joints about which the arm's momentum is conserved: joint 1
/// (0-based 0) when it is passive and gravity puts no torque on it. The
/// mass matrix never depends on q_1 (turning the whole arm about its first
/// axis changes no kinetic energy), so with g_1 = 0 as well the momentum
/// row 1 of `M qd` stays at its start value: joint 1 turns only while the
/// other joints move (a swimming motion), never by itself.
pub fn cyclic<R: RobotModel<N>, const N: usize>(model: &R, passive: &[usize]) -> Vec<usize> {
    if N == 0 || !passive.contains(&0) {
        return vec![];
    }
    let limits = model.position_limits();
    // A few configurations across the joints' ranges (deterministic).
    let free_of_gravity = (0..8).all(|k| {
        let q = SVector::<f64, N>::from_fn(|j, _| {
            let (lo, hi) = limits[j];
            let (lo, hi) = (lo.max(-3.0), hi.min(3.0));
            let u = ((k * 7 + j * 3) % 11) as f64 / 10.0;
            lo + u * (hi - lo)
        });
        let g = model.gravity(&q);
        g[0].abs() <= 1e-9 * (1.0 + g.amax())
    });
    if free_of_gravity {
        vec![0]
    } else {
        vec![]
    }
}

/// How near the tool comes to the task's target with the `held` joints at
/// their start values: damped least squares over the others within their
/// position limits, from the start. The error is the task's own (m on
/// linear axes, rad on rotations), its largest entry returned.
#[allow(non_snake_case)]
pub fn reach_with_held<R: RobotModel<N>, const N: usize>(
    model: &R,
    axes: &[usize],
    target: &[f64],
    orientation: &Matrix3<f64>,
    held: &[usize],
    q0: &SVector<f64, N>,
) -> f64 {
    let limits = model.position_limits();
    let error = |q: &SVector<f64, N>| {
        let pose = model.forward_kinematics(q);
        let p = Vector3::new(pose[(0, 3)], pose[(1, 3)], pose[(2, 3)]);
        let rotation = orientation_error(orientation, &pose.fixed_view::<3, 3>(0, 0).into());
        let mut linear = target.iter();
        DVector::from_iterator(
            axes.len(),
            axes.iter().map(|&a| match a {
                0..=2 => linear.next().copied().unwrap_or(0.0) - p[a],
                _ => rotation[a - 3],
            }),
        )
    };
    let mut q = *q0;
    let mut e = error(&q);
    for _ in 0..400 {
        if e.amax() < 1e-7 {
            break;
        }
        let full = model.jacobian(&q);
        let J = DMatrix::from_fn(axes.len(), N, |i, j| {
            if held.contains(&j) {
                0.0
            } else {
                full[(axes[i], j)]
            }
        });
        let damping = 1e-4 + e.norm() * 1e-2;
        let JJt = &J * J.transpose() + DMatrix::identity(axes.len(), axes.len()) * damping;
        let Some(step) = JJt.lu().solve(&e) else {
            break;
        };
        let mut dq = J.transpose() * step;
        let largest = dq.amax();
        if largest > 0.2 {
            dq *= 0.2 / largest;
        }
        let next = SVector::<f64, N>::from_fn(|j, _| {
            let (lo, hi) = limits[j];
            (q[j] + dq[j]).clamp(lo, hi)
        });
        let e_next = error(&next);
        if e_next.norm() >= e.norm() && dq.amax() < 1e-12 {
            break;
        }
        (q, e) = (next, e_next);
    }
    e.amax()
}
