//! One control sample of a run: what the recording keeps, the CSV writes
//! and the figures take in.

/// One control sample: the state at `t`, what was wanted, what was applied
/// over `[t, t + dt)` and the contact force it produced.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// True joint positions.
    pub q: Vec<f64>,
    /// True joint velocities.
    pub qd: Vec<f64>,
    /// Desired joint positions (the state itself for task laws).
    pub q_d: Vec<f64>,
    /// Desired joint velocities.
    pub qd_d: Vec<f64>,
    /// Tool position (m, base frame).
    pub x: [f64; 3],
    /// Tool velocity J qd at the true state (base frame): the origin's
    /// linear velocity (m/s), then the angular velocity (rad/s).
    pub tool_velocity: [f64; 6],
    /// Desired coordinates of the linear task axes (task laws).
    pub x_d: Vec<f64>,
    /// The task error e, one per task axis (m on linear, rad on angular axes).
    pub task_error: Vec<f64>,
    /// Applied torque (after saturation; passive joints 0).
    pub tau: Vec<f64>,
    /// The null-space torque of the commanded torque, N_P tau = P N tau
    /// with N = I - J^T JT# (task laws; empty for joint laws): zero on the
    /// task's torque and the constraint space's, it keeps the posture's and
    /// the passive joints' compensation (thesis figures 5.14, 5.17, 5.19;
    /// docs/control.md §5.2, §5.4).
    pub null_space_torque: Vec<f64>,
    /// Constraint force of the plant, Gamma_c = Jc^T lambda.
    pub gamma_c: Vec<f64>,
    /// Sensorless estimate of Gamma_c from the applied torque (control.md §6).
    pub gamma_c_hat: Vec<f64>,
    /// The reachable desired force (I - P) Gamma_d (zero without a force law).
    pub gamma_d: Vec<f64>,
    /// The plant's multiplier lambda (k): the contact force in constraint
    /// coordinates (N for tool constraints; negative pushes on a floor).
    pub lambda: Vec<f64>,
    /// The desired multiplier, pinv(Jc^T) of the reachable desired force (k).
    pub lambda_d: Vec<f64>,
    /// The tool's force on the environment, pinv(J_lin^T) Gamma_c (N, base frame).
    pub tool_force: [f64; 3],
    /// The passive joints' coupling (task laws with passive joints, docs/control.md
    /// §5.5): sigma_min(J*) / sigma_min(J), J* the task Jacobian of the actuated
    /// joints with the passive ones moving as their zero torque makes them.
    /// Near 0, a task direction is out of the actuated joints' reach.
    pub coupling: Option<f64>,
    /// Each joint's commanded |tau| over its effort limit (0 for none):
    /// above 1, the plant clamped it (with `plant.limits` on).
    pub effort_demand: Vec<f64>,
}
