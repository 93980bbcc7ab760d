//! Numeric reference dynamics, evaluated directly on a [`Chain`] at run time
//! (dynamic sizes). It shares no code with the symbolic derivation: it
//! composes the bodies' frames in the base frame per call (nalgebra's
//! axis-angle rotation for the joint motion) and runs Newton-Euler in the base
//! frame with the inertia about the centre of mass, so an error in either path
//! shows as a disagreement. For tests and benchmarks only.
//!
//! ```text
//! frames:    joint frame i = body frame (i-1) . placement_i
//!            body frame i  = joint frame i . Rot(axis_i, q_i)  or  . Trans(axis_i q_i)
//! axis:      z_i = R_joint_i axis_i, through point o_i (the joint frame's origin)
//! forward:   w_i  = w_(i-1) + z_i qd_i                              (revolute)
//!            wd_i = wd_(i-1) + z_i qdd_i + w_(i-1) x z_i qd_i
//!            a(O_i) from a(O_(i-1)) through the joint axis point (rigid-body transfer,
//!            plus 2 w x z qd + z qdd for prismatic joints)
//!            a_ci = a(O_i) + wd_i x (c_i - O_i) + w_i x (w_i x (c_i - O_i))
//! backward:  f_i = m_i a_ci + f_(i+1)
//!            n_i = I_i wd_i + w_i x I_i w_i + (c_i - o_i) x m_i a_ci
//!                  + n_(i+1) + (o_(i+1) - o_i) x f_(i+1)
//!            tau_i = z_i . n_i (revolute), z_i . f_i (prismatic), + armature_i qdd_i
//! friction:  viscous qd + coulomb sgn(qd) + offset, sgn(0) = 0
//! ```

use crate::chain::{Chain, JointKind, Placement};
use nalgebra::{DMatrix, DVector, Matrix3, Matrix4, Rotation3, Unit, Vector3, Vector6};

/// A rigid transform in the base frame.
#[derive(Clone, Copy)]
struct Frame {
    rotation: Matrix3<f64>,
    origin: Vector3<f64>,
}

impl Frame {
    fn then(&self, placement: &Placement) -> Frame {
        let r = Matrix3::from_fn(|i, j| placement.rotation[i][j]);
        let p = Vector3::from(placement.translation);
        Frame {
            rotation: self.rotation * r,
            origin: self.origin + self.rotation * p,
        }
    }

    fn homogeneous(&self) -> Matrix4<f64> {
        let mut t = Matrix4::identity();
        t.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rotation);
        t.fixed_view_mut::<3, 1>(0, 3).copy_from(&self.origin);
        t
    }
}

/// The frames, joint axes and axis points of one configuration, base frame.
struct Frames {
    /// Body frame i.
    body: Vec<Frame>,
    /// Joint axis direction.
    axis: Vec<Vector3<f64>>,
    /// A point on the joint axis.
    axis_point: Vec<Vector3<f64>>,
    /// The tool frame.
    tool: Frame,
}

fn frames(chain: &Chain, q: &DVector<f64>) -> Frames {
    let mut current = Frame {
        rotation: Matrix3::identity(),
        origin: Vector3::zeros(),
    };
    let mut out = Frames {
        body: Vec::new(),
        axis: Vec::new(),
        axis_point: Vec::new(),
        tool: current,
    };
    for (i, body) in chain.bodies.iter().enumerate() {
        let joint = current.then(&body.placement);
        let local_axis = Vector3::from(body.axis);
        current = match body.kind {
            JointKind::Revolute => {
                let motion = Rotation3::from_axis_angle(&Unit::new_unchecked(local_axis), q[i]);
                Frame {
                    rotation: joint.rotation * motion.matrix(),
                    origin: joint.origin,
                }
            }
            JointKind::Prismatic => Frame {
                rotation: joint.rotation,
                origin: joint.origin + joint.rotation * local_axis * q[i],
            },
        };
        out.axis.push(joint.rotation * local_axis);
        out.axis_point.push(joint.origin);
        out.body.push(current);
    }
    out.tool = current.then(&chain.tool);
    out
}

/// The tool frame in the base frame.
pub fn forward_kinematics(chain: &Chain, q: &DVector<f64>) -> Matrix4<f64> {
    frames(chain, q).tool.homogeneous()
}

/// The 6 x n geometric Jacobian of the tool origin (linear rows first), base frame.
pub fn jacobian(chain: &Chain, q: &DVector<f64>) -> DMatrix<f64> {
    let f = frames(chain, q);
    let tip = f.tool.origin;
    let mut j = DMatrix::zeros(6, chain.dof());
    for (i, body) in chain.bodies.iter().enumerate() {
        let z = f.axis[i];
        let (linear, angular) = match body.kind {
            JointKind::Revolute => (z.cross(&(tip - f.axis_point[i])), z),
            JointKind::Prismatic => (z, Vector3::zeros()),
        };
        j.fixed_view_mut::<3, 1>(0, i).copy_from(&linear);
        j.fixed_view_mut::<3, 1>(3, i).copy_from(&angular);
    }
    j
}

/// Velocities and accelerations of every body, base frame.
struct Motion {
    w: Vec<Vector3<f64>>,
    wd: Vec<Vector3<f64>>,
    /// Acceleration of each body frame's origin.
    origin_acc: Vec<Vector3<f64>>,
}

fn motion(
    f: &Frames,
    chain: &Chain,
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
    let transfer = |acc: Vector3<f64>, w: Vector3<f64>, wd: Vector3<f64>, r: Vector3<f64>| {
        acc + wd.cross(&r) + w.cross(&w.cross(&r))
    };
    for (i, body) in chain.bodies.iter().enumerate() {
        let z = f.axis[i];
        let here = f.body[i].origin;
        match body.kind {
            JointKind::Revolute => {
                let w_new = w + z * qd[i];
                let wd_new = wd + z * qdd[i] + w.cross(&(z * qd[i]));
                // Through the axis point, which both bodies share.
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
pub fn jacobian_dot_qd(chain: &Chain, q: &DVector<f64>, qd: &DVector<f64>) -> Vector6<f64> {
    let f = frames(chain, q);
    let zeros = DVector::zeros(chain.dof());
    let m = motion(&f, chain, qd, &zeros, Vector3::zeros());
    let n = chain.dof() - 1;
    let r = f.tool.origin - f.body[n].origin;
    let linear = m.origin_acc[n] + m.wd[n].cross(&r) + m.w[n].cross(&m.w[n].cross(&r));
    let mut out = Vector6::zeros();
    out.fixed_rows_mut::<3>(0).copy_from(&linear);
    out.fixed_rows_mut::<3>(3).copy_from(&m.wd[n]);
    out
}

/// The torques of the rigid bodies and the armature, without friction, with
/// or without gravity.
fn rigid_body_torques(
    chain: &Chain,
    q: &DVector<f64>,
    qd: &DVector<f64>,
    qdd: &DVector<f64>,
    with_gravity: bool,
) -> DVector<f64> {
    let f = frames(chain, q);
    let base_acc = if with_gravity {
        -Vector3::from(chain.gravity)
    } else {
        Vector3::zeros()
    };
    let m = motion(&f, chain, qd, qdd, base_acc);
    let n = chain.dof();
    let mut tau = DVector::zeros(n);
    let (mut force, mut moment) = (Vector3::zeros(), Vector3::zeros());
    for i in (0..n).rev() {
        let body = &chain.bodies[i];
        let inertia = &body.inertia;
        let frame = &f.body[i];
        let r = frame.rotation;
        let com = frame.origin + r * Vector3::from(inertia.com);
        let about_com = r * Matrix3::from_fn(|a, b| inertia.about_com[a][b]) * r.transpose();
        let com_acc = {
            let arm = com - frame.origin;
            m.origin_acc[i] + m.wd[i].cross(&arm) + m.w[i].cross(&m.w[i].cross(&arm))
        };
        let body_force = inertia.mass * com_acc;
        let body_moment = about_com * m.wd[i] + m.w[i].cross(&(about_com * m.w[i]));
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
        tau[i] = match body.kind {
            JointKind::Revolute => f.axis[i].dot(&moment),
            JointKind::Prismatic => f.axis[i].dot(&force),
        } + body.actuator.armature * qdd[i];
    }
    tau
}

/// Joint friction: viscous qd + coulomb sgn(qd) + offset, with sgn(0) = 0.
pub fn friction(chain: &Chain, qd: &DVector<f64>) -> DVector<f64> {
    DVector::from_fn(chain.dof(), |i, _| {
        let f = &chain.bodies[i].actuator.friction;
        let sign = if qd[i] > 0.0 {
            1.0
        } else if qd[i] < 0.0 {
            -1.0
        } else {
            0.0
        };
        f.viscous * qd[i] + f.coulomb * sign + f.offset
    })
}

/// Joint torques tau = M(q) qdd + b(q, qd) + g(q) + friction(qd).
pub fn inverse_dynamics(
    chain: &Chain,
    q: &DVector<f64>,
    qd: &DVector<f64>,
    qdd: &DVector<f64>,
) -> DVector<f64> {
    rigid_body_torques(chain, q, qd, qdd, true) + friction(chain, qd)
}

/// M(q) with the armature on its diagonal: column i = the rigid-body torques
/// at (q, 0, e_i) without gravity.
pub fn mass_matrix(chain: &Chain, q: &DVector<f64>) -> DMatrix<f64> {
    let n = chain.dof();
    let zeros = DVector::zeros(n);
    let mut m = DMatrix::zeros(n, n);
    for i in 0..n {
        let unit = DVector::from_fn(n, |k, _| if k == i { 1.0 } else { 0.0 });
        m.set_column(i, &rigid_body_torques(chain, q, &zeros, &unit, false));
    }
    m
}

/// b(q, qd): the rigid-body torques at qdd = 0 without gravity.
pub fn coriolis(chain: &Chain, q: &DVector<f64>, qd: &DVector<f64>) -> DVector<f64> {
    rigid_body_torques(chain, q, qd, &DVector::zeros(chain.dof()), false)
}

/// g(q): the rigid-body torques at rest.
pub fn gravity(chain: &Chain, q: &DVector<f64>) -> DVector<f64> {
    let zeros = DVector::zeros(chain.dof());
    rigid_body_torques(chain, q, &zeros, &zeros, true)
}
