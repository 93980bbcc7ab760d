//! Numeric reference dynamics, evaluated directly on a parsed DH robot at run
//! time (dynamic sizes). It shares no code with the symbolic derivation: it
//! builds 4x4 DH matrices per call and runs Newton-Euler in the base frame
//! with the inertia about the centre of mass, so an error in either path
//! shows as a disagreement. For tests and benchmarks only.
//!
//! ```text
//! frames:    T_i = T_(i-1) A_i(q_i)          (DH matrix of either convention)
//! axis:      z_i, through point o_i          (modified: frame i; standard: frame i-1)
//! forward:   w_i  = w_(i-1) + z_i qd_i                              (revolute)
//!            wd_i = wd_(i-1) + z_i qdd_i + w_(i-1) x z_i qd_i
//!            a(O_i) from a(O_(i-1)) through the joint axis point (rigid-body transfer,
//!            plus 2 w x z qd + z qdd for prismatic joints)
//!            a_ci = a(O_i) + wd_i x (c_i - O_i) + w_i x (w_i x (c_i - O_i))
//! backward:  f_i = m_i a_ci + f_(i+1)
//!            n_i = I_i wd_i + w_i x I_i w_i + (c_i - o_i) x m_i a_ci
//!                  + n_(i+1) + (o_(i+1) - o_i) x f_(i+1)
//!            tau_i = z_i . n_i (revolute), z_i . f_i (prismatic)
//! ```

use crate::parse::{Convention, DhRow, JointKind, Robot};
use nalgebra::{DMatrix, DVector, Matrix3, Matrix4, Vector3, Vector6};

/// The DH matrix of one row with the joint variable added.
fn dh_matrix(row: &DhRow, kind: JointKind, q: f64, convention: Convention) -> Matrix4<f64> {
    let (theta, d) = match kind {
        JointKind::Revolute => (row.theta + q, row.d),
        JointKind::Prismatic => (row.theta, row.d + q),
    };
    let (st, ct) = theta.sin_cos();
    let (sa, ca) = row.alpha.sin_cos();
    let a = row.a;
    match convention {
        // Rz(theta) Tz(d) Tx(a) Rx(alpha)
        Convention::Standard => Matrix4::new(
            ct,
            -st * ca,
            st * sa,
            a * ct, //
            st,
            ct * ca,
            -ct * sa,
            a * st, //
            0.0,
            sa,
            ca,
            d, //
            0.0,
            0.0,
            0.0,
            1.0,
        ),
        // Rx(alpha) Tx(a) Rz(theta) Tz(d)
        Convention::Modified => Matrix4::new(
            ct,
            -st,
            0.0,
            a, //
            st * ca,
            ct * ca,
            -sa,
            -sa * d, //
            st * sa,
            ct * sa,
            ca,
            ca * d, //
            0.0,
            0.0,
            0.0,
            1.0,
        ),
    }
}

fn rotation(t: &Matrix4<f64>) -> Matrix3<f64> {
    t.fixed_view::<3, 3>(0, 0).into_owned()
}

fn origin(t: &Matrix4<f64>) -> Vector3<f64> {
    t.fixed_view::<3, 1>(0, 3).into_owned()
}

/// The frames, joint axes and centres of mass of one configuration.
struct Frames {
    /// Link frame i in the base frame (DH frame i of the convention).
    link: Vec<Matrix4<f64>>,
    /// Joint axis direction, base frame.
    axis: Vec<Vector3<f64>>,
    /// A point on the joint axis, base frame.
    axis_point: Vec<Vector3<f64>>,
    /// The tool frame in the base frame.
    tool: Matrix4<f64>,
}

fn frames(robot: &Robot, q: &DVector<f64>) -> Frames {
    let mut t = Matrix4::identity();
    let mut out = Frames {
        link: Vec::new(),
        axis: Vec::new(),
        axis_point: Vec::new(),
        tool: Matrix4::identity(),
    };
    for (i, joint) in robot.joints.iter().enumerate() {
        let previous = t;
        t = previous * dh_matrix(&joint.dh, joint.kind, q[i], robot.convention);
        let axis_frame = match robot.convention {
            Convention::Modified => t,
            Convention::Standard => previous,
        };
        out.axis.push(rotation(&axis_frame).column(2).into_owned());
        out.axis_point.push(origin(&axis_frame));
        out.link.push(t);
    }
    let tool = robot
        .tool
        .map(|row| dh_matrix(&row, JointKind::Revolute, 0.0, robot.convention))
        .unwrap_or_else(Matrix4::identity);
    out.tool = t * tool;
    out
}

/// The tool frame in the base frame.
pub fn forward_kinematics(robot: &Robot, q: &DVector<f64>) -> Matrix4<f64> {
    frames(robot, q).tool
}

/// The 6 x n geometric Jacobian of the tool origin (linear rows first), base frame.
pub fn jacobian(robot: &Robot, q: &DVector<f64>) -> DMatrix<f64> {
    let f = frames(robot, q);
    let tip = origin(&f.tool);
    let mut j = DMatrix::zeros(6, robot.dof());
    for (i, joint) in robot.joints.iter().enumerate() {
        let z = f.axis[i];
        let (linear, angular) = match joint.kind {
            JointKind::Revolute => (z.cross(&(tip - f.axis_point[i])), z),
            JointKind::Prismatic => (z, Vector3::zeros()),
        };
        j.fixed_view_mut::<3, 1>(0, i).copy_from(&linear);
        j.fixed_view_mut::<3, 1>(3, i).copy_from(&angular);
    }
    j
}

/// Velocities and accelerations of every link, base frame.
struct Motion {
    w: Vec<Vector3<f64>>,
    wd: Vec<Vector3<f64>>,
    /// Acceleration of each link frame's origin.
    origin_acc: Vec<Vector3<f64>>,
}

fn motion(
    f: &Frames,
    robot: &Robot,
    qd: &DVector<f64>,
    qdd: &DVector<f64>,
    base_acc: Vector3<f64>,
) -> Motion {
    let (mut w, mut wd, mut acc) = (Vector3::zeros(), Vector3::zeros(), base_acc);
    let mut previous_origin = Vector3::zeros();
    let mut out = Motion {
        w: Vec::new(),
        wd: Vec::new(),
        origin_acc: Vec::new(),
    };
    for (i, joint) in robot.joints.iter().enumerate() {
        let z = f.axis[i];
        let here = origin(&f.link[i]);
        let transfer = |acc: Vector3<f64>, w: Vector3<f64>, wd: Vector3<f64>, r: Vector3<f64>| {
            acc + wd.cross(&r) + w.cross(&w.cross(&r))
        };
        match joint.kind {
            JointKind::Revolute => {
                let w_new = w + z * qd[i];
                let wd_new = wd + z * qdd[i] + w.cross(&(z * qd[i]));
                // Through the axis point, which both links share.
                let axis_acc = transfer(acc, w, wd, f.axis_point[i] - previous_origin);
                acc = transfer(axis_acc, w_new, wd_new, here - f.axis_point[i]);
                w = w_new;
                wd = wd_new;
            }
            JointKind::Prismatic => {
                acc = transfer(acc, w, wd, here - previous_origin)
                    + 2.0 * w.cross(&(z * qd[i]))
                    + z * qdd[i];
            }
        }
        previous_origin = here;
        out.w.push(w);
        out.wd.push(wd);
        out.origin_acc.push(acc);
    }
    out
}

/// J-dot * qd: the tool's linear and angular acceleration at qdd = 0.
pub fn jacobian_dot_qd(robot: &Robot, q: &DVector<f64>, qd: &DVector<f64>) -> Vector6<f64> {
    let f = frames(robot, q);
    let zeros = DVector::zeros(robot.dof());
    let m = motion(&f, robot, qd, &zeros, Vector3::zeros());
    let n = robot.dof() - 1;
    let r = origin(&f.tool) - origin(&f.link[n]);
    let linear = m.origin_acc[n] + m.wd[n].cross(&r) + m.w[n].cross(&m.w[n].cross(&r));
    let mut out = Vector6::zeros();
    out.fixed_rows_mut::<3>(0).copy_from(&linear);
    out.fixed_rows_mut::<3>(3).copy_from(&m.wd[n]);
    out
}

/// Joint torques tau(q, qd, qdd), with or without gravity.
pub fn inverse_dynamics(
    robot: &Robot,
    q: &DVector<f64>,
    qd: &DVector<f64>,
    qdd: &DVector<f64>,
    with_gravity: bool,
) -> DVector<f64> {
    let f = frames(robot, q);
    let gravity = Vector3::from(robot.gravity);
    let base_acc = if with_gravity {
        -gravity
    } else {
        Vector3::zeros()
    };
    let m = motion(&f, robot, qd, qdd, base_acc);
    let n = robot.dof();
    let mut tau = DVector::zeros(n);
    let (mut force, mut moment) = (Vector3::zeros(), Vector3::zeros());
    for i in (0..n).rev() {
        let link = &robot.joints[i].link;
        let r = rotation(&f.link[i]);
        let com = origin(&f.link[i]) + r * Vector3::from(link.com);
        let inertia = r * Matrix3::from_fn(|a, b| link.inertia[a][b]) * r.transpose();
        let com_acc = {
            let arm = com - origin(&f.link[i]);
            m.origin_acc[i] + m.wd[i].cross(&arm) + m.w[i].cross(&m.w[i].cross(&arm))
        };
        let body_force = link.mass * com_acc;
        let body_moment = inertia * m.wd[i] + m.w[i].cross(&(inertia * m.w[i]));
        // Moments about this joint's axis point; the child's wrench acts at its own.
        let child_lever = if i + 1 < n {
            f.axis_point[i + 1] - f.axis_point[i]
        } else {
            Vector3::zeros()
        };
        moment = body_moment
            + (com - f.axis_point[i]).cross(&body_force)
            + moment
            + child_lever.cross(&force);
        force += body_force;
        tau[i] = match robot.joints[i].kind {
            JointKind::Revolute => f.axis[i].dot(&moment),
            JointKind::Prismatic => f.axis[i].dot(&force),
        };
    }
    tau
}

/// M(q), column i = tau(q, 0, e_i) without gravity.
pub fn mass_matrix(robot: &Robot, q: &DVector<f64>) -> DMatrix<f64> {
    let n = robot.dof();
    let zeros = DVector::zeros(n);
    let mut m = DMatrix::zeros(n, n);
    for i in 0..n {
        let unit = DVector::from_fn(n, |k, _| if k == i { 1.0 } else { 0.0 });
        m.set_column(i, &inverse_dynamics(robot, q, &zeros, &unit, false));
    }
    m
}

/// b(q, qd) = tau(q, qd, 0) without gravity.
pub fn coriolis(robot: &Robot, q: &DVector<f64>, qd: &DVector<f64>) -> DVector<f64> {
    inverse_dynamics(robot, q, qd, &DVector::zeros(robot.dof()), false)
}

/// g(q) = tau(q, 0, 0) with gravity.
pub fn gravity(robot: &Robot, q: &DVector<f64>) -> DVector<f64> {
    let zeros = DVector::zeros(robot.dof());
    inverse_dynamics(robot, q, &zeros, &zeros, true)
}
