//! A payload set at run time: a rigid body fixed to the tool frame, added to
//! a generated robot's dynamics.
//!
//! The payload's 10 parameters, in the standard order of a body's first ten
//! (`projdyn::parameters`): XXp, XYp, XZp, YYp, YZp, ZZp (inertia about the
//! tool-frame origin, tool axes), MXp, MYp, MZp (first moment m c, tool
//! frame), Mp (mass). Its contribution is linear in them; the generated
//! `payload_regressor` gives tau_p = Y_p(q, qd, qdd) pi in closed form.
//! [`WithPayload`] adds M_p, b_p and g_p from the tool's kinematics, all
//! quantities in the base frame, at the tool origin o:
//!
//! ```text
//! R, J = [J_v; J_w], Jd qd = [c_v; c_w]   the tool's pose and Jacobian
//! h = R (m c),  I = R I_o R^T              the payload in base axes
//! F(a, al) = m a - h x al,  N(a, al) = I al + h x a   (linear in the accelerations)
//! M_p = J_v^T (m J_v - [h]x J_w) + J_w^T ([h]x J_v + I J_w)
//! b_p = J_v^T (F(c_v, c_w) + w x (w x h)) + J_w^T (N(c_v, c_w) + w x (I w)),  w = J_w qd
//! g_p = -J_v^T m gravity - J_w^T h x gravity
//! ```

use crate::model::{Dynamics, Kinematics};
use crate::RobotModel;
use nalgebra::{Matrix3, Matrix4, SMatrix, SVector, Vector3, Vector6};

/// A robot whose generated code carries the payload's closed form.
pub trait CarriesPayload<const N: usize>: RobotModel<N> {
    /// Y_p(q, qd, qdd) (N x 10): the torques of a payload per unit of each
    /// of its parameters, so tau_p = Y_p pi.
    fn payload_regressor(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
    ) -> SMatrix<f64, N, 10>;

    /// The gravitational acceleration in the base frame (m/s^2).
    fn gravity_acceleration(&self) -> Vector3<f64>;
}

/// A payload's inertial parameters in the tool frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Payload {
    /// Mass (kg).
    pub mass: f64,
    /// First moment m c in the tool frame (kg m).
    pub first_moment: Vector3<f64>,
    /// Inertia about the tool-frame origin, tool axes (kg m^2).
    pub inertia: Matrix3<f64>,
}

impl Payload {
    /// No payload.
    pub const NONE: Payload = Payload {
        mass: 0.0,
        first_moment: Vector3::new(0.0, 0.0, 0.0),
        inertia: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };

    /// A body of `mass` with its centre of mass at `com` (tool frame) and
    /// inertia `about_com` about it (tool axes).
    #[must_use]
    pub fn from_com(mass: f64, com: Vector3<f64>, about_com: Matrix3<f64>) -> Self {
        let parallel_axis = Matrix3::identity() * com.norm_squared() - com * com.transpose();
        Payload {
            mass,
            first_moment: com * mass,
            inertia: about_com + parallel_axis * mass,
        }
    }

    /// A payload a body can be: every number finite, the mass not
    /// negative, the inertia symmetric with a diagonal not negative.
    ///
    /// # Errors
    /// [`crate::Error::Invalid`] naming what is wrong.
    pub fn check(&self) -> Result<(), crate::Error> {
        let finite = self.mass.is_finite()
            && self.first_moment.iter().all(|x| x.is_finite())
            && self.inertia.iter().all(|x| x.is_finite());
        let invalid = |what| Err(crate::Error::Invalid { what });
        if !finite {
            return invalid("a payload's mass, first moment and inertia must be finite");
        }
        if self.mass < 0.0 {
            return invalid("a payload's mass must not be negative");
        }
        let i = &self.inertia;
        let scale = i.amax();
        let asymmetric = (i - i.transpose()).amax() > 1e-12 * scale;
        if asymmetric || (0..3).any(|k| i[(k, k)] < 0.0) {
            return invalid("a payload's inertia must be symmetric with a diagonal not negative");
        }
        Ok(())
    }

    /// The 10 parameters XXp, XYp, XZp, YYp, YZp, ZZp, MXp, MYp, MZp, Mp.
    #[must_use]
    pub fn parameters(&self) -> SVector<f64, 10> {
        let (i, h) = (&self.inertia, &self.first_moment);
        SVector::from([
            i[(0, 0)],
            i[(0, 1)],
            i[(0, 2)],
            i[(1, 1)],
            i[(1, 2)],
            i[(2, 2)],
            h.x,
            h.y,
            h.z,
            self.mass,
        ])
    }
}

/// A robot carrying a payload: M, b, g, inverse dynamics and `dynamics`
/// include it; the kinematics are the robot's. The other methods (forward
/// dynamics, M^-1, the derivatives) are `RobotModel`'s defaults, computed
/// from these.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WithPayload<R> {
    /// The robot.
    pub robot: R,
    /// What it carries, set at run time.
    pub payload: Payload,
}

impl<R> WithPayload<R> {
    /// `robot` carrying `payload`.
    ///
    /// # Errors
    /// A payload [`Payload::check`] refuses.
    pub fn new(robot: R, payload: Payload) -> Result<Self, crate::Error> {
        payload.check()?;
        Ok(WithPayload { robot, payload })
    }
}

/// The payload's terms at one state.
struct PayloadTerms<const N: usize> {
    mass_matrix: SMatrix<f64, N, N>,
    coriolis: SVector<f64, N>,
    gravity: SVector<f64, N>,
}

impl<R> WithPayload<R> {
    /// M_p, b_p and g_p at the state of `kinematics` (module docs).
    fn terms<const N: usize>(
        &self,
        kinematics: &Kinematics<N>,
        qd: &SVector<f64, N>,
    ) -> PayloadTerms<N>
    where
        R: CarriesPayload<N>,
    {
        let p = &self.payload;
        let rotation = kinematics.pose.fixed_view::<3, 3>(0, 0).into_owned();
        let h = rotation * p.first_moment;
        let inertia = rotation * p.inertia * rotation.transpose();
        let j_v = kinematics.jacobian.fixed_rows::<3>(0).into_owned();
        let j_w = kinematics.jacobian.fixed_rows::<3>(3).into_owned();
        let h_cross = h.cross_matrix();
        let mass_matrix = j_v.transpose() * (j_v * p.mass - h_cross * j_w)
            + j_w.transpose() * (h_cross * j_v + inertia * j_w);
        let c_v = kinematics.jacobian_dot_qd.fixed_rows::<3>(0).into_owned();
        let c_w = kinematics.jacobian_dot_qd.fixed_rows::<3>(3).into_owned();
        let w = j_w * qd;
        let force = c_v * p.mass - h.cross(&c_w) + w.cross(&w.cross(&h));
        let moment = inertia * c_w + h.cross(&c_v) + w.cross(&(inertia * w));
        let coriolis = j_v.transpose() * force + j_w.transpose() * moment;
        let gravity_acceleration = self.robot.gravity_acceleration();
        let gravity = -(j_v.transpose() * (gravity_acceleration * p.mass)
            + j_w.transpose() * h.cross(&gravity_acceleration));
        PayloadTerms {
            mass_matrix,
            coriolis,
            gravity,
        }
    }
}

impl<const N: usize, R: CarriesPayload<N>> RobotModel<N> for WithPayload<R> {
    fn name(&self) -> &str {
        self.robot.name()
    }

    fn joint_names(&self) -> [&str; N] {
        self.robot.joint_names()
    }
    fn forward_kinematics(&self, q: &SVector<f64, N>) -> Matrix4<f64> {
        self.robot.forward_kinematics(q)
    }
    fn jacobian(&self, q: &SVector<f64, N>) -> SMatrix<f64, 6, N> {
        self.robot.jacobian(q)
    }
    fn jacobian_dot_qd(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> Vector6<f64> {
        self.robot.jacobian_dot_qd(q, qd)
    }
    fn jacobian_derivative(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> SMatrix<f64, 6, N> {
        self.robot.jacobian_derivative(q, qd)
    }
    fn kinematics(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> Kinematics<N> {
        self.robot.kinematics(q, qd)
    }
    fn mass_matrix(&self, q: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        let kinematics = self.robot.kinematics(q, &SVector::zeros());
        self.robot.mass_matrix(q) + self.terms(&kinematics, &SVector::zeros()).mass_matrix
    }
    fn coriolis(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> SVector<f64, N> {
        let kinematics = self.robot.kinematics(q, qd);
        self.robot.coriolis(q, qd) + self.terms(&kinematics, qd).coriolis
    }
    fn gravity(&self, q: &SVector<f64, N>) -> SVector<f64, N> {
        let kinematics = self.robot.kinematics(q, &SVector::zeros());
        self.robot.gravity(q) + self.terms(&kinematics, &SVector::zeros()).gravity
    }
    fn friction(&self, qd: &SVector<f64, N>) -> SVector<f64, N> {
        self.robot.friction(qd)
    }
    fn friction_parameters(&self) -> [crate::friction::JointFriction; N] {
        self.robot.friction_parameters()
    }
    fn position_limits(&self) -> [(f64, f64); N] {
        self.robot.position_limits()
    }
    fn velocity_limits(&self) -> [f64; N] {
        self.robot.velocity_limits()
    }
    fn effort_limits(&self) -> [f64; N] {
        self.robot.effort_limits()
    }
    /// The robot's inverse dynamics plus the payload's closed form Y_p pi.
    fn inverse_dynamics(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
    ) -> SVector<f64, N> {
        self.robot.inverse_dynamics(q, qd, qdd)
            + self.robot.payload_regressor(q, qd, qdd) * self.payload.parameters()
    }
    fn dynamics(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> Dynamics<N> {
        let robot = self.robot.dynamics(q, qd);
        let terms = self.terms(&self.robot.kinematics(q, qd), qd);
        Dynamics {
            mass_matrix: robot.mass_matrix + terms.mass_matrix,
            coriolis: robot.coriolis + terms.coriolis,
            gravity: robot.gravity + terms.gravity,
            friction: robot.friction,
        }
    }
}
