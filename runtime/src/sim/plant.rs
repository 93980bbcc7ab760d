//! The simulation plant: constrained forward dynamics by Lagrange
//! multipliers (the KKT system of control.md §3), independent of the projection
//! machinery the controllers use, with Baumgarte stabilisation and joint
//! friction that can hold a joint at rest.
//!
//! ```text
//!   [ M   Jc^T ] [ qdd    ]   [ Gamma - b - g - f                      ]
//!   [ Jc  0    ] [ lambda ] = [ -Jcd qd - 2 alpha Jc qd - alpha^2 phi  ]
//!
//!   solved through M = L L^T and G = Jc L^-T:
//!   y = L^-1 (Gamma - b - g - f),  r = G y - a_ref,  L^T qdd = y - pinv(G) r,
//!   lambda = pinv(G)^T pinv(G) r   (min norm, redundant rows allowed)
//!
//!   friction f_i = Fv qd_i + Fc s_i + Fo, s_i the sign the joint slides with;
//!   a stuck joint (qd_i = 0, |f_i - Fo| <= Fc) is one more constraint row
//!   qdd_i = 0, and f_i is whatever holds it (solved by eliminating the joint)
//! ```
//!
//! Gamma_c = Jc^T lambda is the force of the robot on the environment.

use crate::constraint::{Constraint, ConstraintState};
use crate::error::ensure_finite;
use crate::friction::{sign, JointFriction};
use crate::kinematics::ToolKinematics;
use crate::linalg::{Svd, Tolerance};
use crate::{Error, RobotModel};
use nalgebra::Const;
use nalgebra::{SMatrix, SVector};

/// Joint acceleration, contact multiplier and friction of the constrained plant.
#[allow(non_snake_case)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlantAcceleration<const N: usize, const K: usize> {
    /// qdd (n).
    pub qdd: SVector<f64, N>,
    /// lambda (k), the min-norm multiplier.
    pub lambda: SVector<f64, K>,
    /// Gamma_c = Jc^T lambda (n).
    pub Gamma_c: SVector<f64, N>,
    /// The joint friction torque f (n); on a stuck joint, the torque that holds it.
    pub friction: SVector<f64, N>,
}

/// How each joint's friction acts over one integration step: held at rest
/// (stuck), or sliding with its Coulomb torque's sign fixed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrictionModes<const N: usize> {
    /// Joints at rest that static friction holds: qd_i = qdd_i = 0.
    pub stuck: [bool; N],
    /// s_i, the sign of each sliding joint's Coulomb torque (0 where it has none).
    pub sign: [f64; N],
}

impl<const N: usize> FrictionModes<N> {
    /// Every joint sliding as its velocity says, sgn(0) = 0: the friction the
    /// generated `friction(qd)` computes.
    pub fn sliding(qd: &SVector<f64, N>) -> Self {
        FrictionModes {
            stuck: [false; N],
            sign: core::array::from_fn(|i| sign(qd[i])),
        }
    }
}

/// Solves the KKT system at `(q, qd)` for the applied torque `Gamma`, with
/// the model's own friction (`friction(qd)`, no stiction) and Baumgarte rate
/// `alpha` (1/s; 0 for the exact acceleration constraint).
///
/// # Errors
/// [`Error::NonFinite`] for a non-finite state or result, [`Error::Unsolvable`]
/// if M is not numerically positive definite.
#[allow(non_snake_case)]
pub fn constrained_acceleration<
    R: RobotModel<N>,
    C: Constraint<N, Rows = Const<K>>,
    const N: usize,
    const K: usize,
>(
    model: &R,
    constraint: &C,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
    Gamma: &SVector<f64, N>,
    alpha: f64,
    tolerance: &Tolerance,
) -> Result<PlantAcceleration<N, K>, Error> {
    let mut plant = Plant::<N, K>::evaluate(model, constraint, q, qd, alpha)?;
    plant.friction_torque = model.friction(qd);
    plant.solve(Gamma, &[false; N], tolerance)
}

/// The plant at one state, ready to be solved for any torque and set of
/// stuck joints: what one RK4 stage or one stiction check needs.
#[allow(non_snake_case)]
#[derive(Clone, Copy)]
pub(crate) struct Plant<const N: usize, const K: usize> {
    M: SMatrix<f64, N, N>,
    /// b + g, without friction.
    bias: SVector<f64, N>,
    Jc: SMatrix<f64, K, N>,
    a_ref: SVector<f64, K>,
    /// M^-1 of a free robot (k = 0), from the model's closed form: with no
    /// joint held, qdd = M^-1 rhs, no factorisation.
    M_inverse: Option<SMatrix<f64, N, N>>,
    /// f of the sliding joints at this velocity.
    pub(crate) friction_torque: SVector<f64, N>,
}

#[allow(non_snake_case)]
impl<const N: usize, const K: usize> Plant<N, K> {
    pub(crate) fn evaluate<R: RobotModel<N>, C: Constraint<N, Rows = Const<K>>>(
        model: &R,
        constraint: &C,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        alpha: f64,
    ) -> Result<Self, Error> {
        ensure_finite("q", q.iter())?;
        ensure_finite("qd", qd.iter())?;
        let tool = ToolKinematics::evaluate(model, q, qd);
        let c = ConstraintState::<N, K>::evaluate(constraint, &tool);
        let dynamics = model.dynamics(q, qd);
        let M = dynamics.mass_matrix;
        let bias = dynamics.coriolis + dynamics.gravity;
        ensure_finite("the model's M", M.iter())?;
        ensure_finite("the model's b + g", bias.iter())?;
        ensure_finite("the constraint Jacobian Jc", c.Jc.iter())?;
        let a_ref = -c.Jcd_qd - c.Jc * qd * (2.0 * alpha) - c.phi * (alpha * alpha);
        let M_inverse = if K == 0 {
            let M_inverse = model.mass_matrix_inverse(q);
            // The default inverse is NaN where M is not positive definite.
            if !M_inverse.iter().all(|x| x.is_finite()) {
                return Err(Error::Unsolvable {
                    what: "mass matrix is not positive definite",
                    residual: 0.0,
                });
            }
            Some(M_inverse)
        } else {
            None
        };
        Ok(Plant {
            M,
            bias,
            Jc: c.Jc,
            a_ref,
            M_inverse,
            friction_torque: SVector::zeros(),
        })
    }

    /// Sets the sliding friction Fv qd + Fc s + Fo of `modes` at speed `qd`.
    pub(crate) fn with_friction(
        mut self,
        friction: &[JointFriction; N],
        modes: &FrictionModes<N>,
        qd: &SVector<f64, N>,
    ) -> Self {
        self.friction_torque = SVector::from_fn(|i, _| {
            let f = &friction[i];
            f.viscous * qd[i] + f.coulomb * modes.sign[i] + f.offset
        });
        self
    }

    /// qdd and lambda for `Gamma` with the `stuck` joints held (qdd_i = 0).
    pub(crate) fn solve(
        &self,
        Gamma: &SVector<f64, N>,
        stuck: &[bool; N],
        tolerance: &Tolerance,
    ) -> Result<PlantAcceleration<N, K>, Error> {
        let rhs = Gamma - self.bias - self.friction_torque;
        let (qdd, mut lambda) = self.solve_held(rhs, &self.a_ref, stuck, tolerance)?;
        if stuck.iter().any(|s| *s) {
            lambda += self.contact_share(Gamma, &qdd, &lambda, stuck, tolerance);
        }
        let Gamma_c = self.Jc.transpose() * lambda;
        // A stuck joint's own equation: f_i = (Gamma - b - g - M qdd - Gamma_c)_i.
        let holding = Gamma - self.bias - self.M * qdd - Gamma_c;
        let friction = SVector::from_fn(|i, _| {
            if stuck[i] {
                holding[i]
            } else {
                self.friction_torque[i]
            }
        });
        let result = PlantAcceleration {
            qdd,
            lambda,
            Gamma_c,
            friction,
        };
        ensure_finite(
            "plant acceleration",
            result.qdd.iter().chain(result.lambda.iter()),
        )?;
        Ok(result)
    }

    /// Where joints are stuck the contact force is not determined by the
    /// motion alone: multipliers lambda + z with Jc_F^T z = 0 (no effect on
    /// the free joints) give the same accelerations, and the stuck joints'
    /// friction takes the rest. The contact takes what it can: z is the
    /// least-squares choice that leaves the stuck joints the least friction
    /// torque (with every joint stuck, the contact alone would otherwise
    /// carry nothing and friction everything).
    fn contact_share(
        &self,
        Gamma: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
        lambda: &SVector<f64, K>,
        stuck: &[bool; N],
        tolerance: &Tolerance,
    ) -> SVector<f64, K> {
        let held = selector(stuck, true);
        let free = selector(stuck, false);
        // Z: the projector onto null(Jc_F^T), the multipliers the free joints do not feel.
        let Jc_F_T = free * self.Jc.transpose();
        let Z =
            SMatrix::<f64, K, K>::identity() - Svd::new(&Jc_F_T, tolerance).row_space_projector();
        let holding = held * (Gamma - self.bias - self.M * qdd - self.Jc.transpose() * lambda);
        let A = held * self.Jc.transpose() * Z;
        Z * (Svd::new(&A, tolerance).pseudo_inverse() * holding)
    }

    /// The velocity after friction impulses stop the `held` joints: the
    /// admissible velocity with those joints at rest nearest `qd` in the
    /// kinetic-energy metric, argmin (v - qd)^T M (v - qd). It is what
    /// impulses on the held joints alone (and the contact's) give, and it
    /// never adds kinetic energy, which zeroing the entries could.
    pub(crate) fn stop(
        &self,
        qd: &SVector<f64, N>,
        held: &[bool; N],
        tolerance: &Tolerance,
    ) -> Result<SVector<f64, N>, Error> {
        let (v, _) = self.solve_held(self.M * qd, &SVector::zeros(), held, tolerance)?;
        ensure_finite("velocity after a stop", v.iter())?;
        Ok(v)
    }

    /// Solves M x + Jc^T lambda = rhs, Jc x = a_ref with x_i = 0 for the
    /// `held` joints.
    ///
    /// A held joint is eliminated: its row and column of M become the
    /// identity's, its column of Jc zero, its right-hand side zero, so the
    /// same Cholesky-and-SVD solve gives x_i = 0 and the free joints'
    /// constrained solution.
    fn solve_held(
        &self,
        mut rhs: SVector<f64, N>,
        a_ref: &SVector<f64, K>,
        held: &[bool; N],
        tolerance: &Tolerance,
    ) -> Result<(SVector<f64, N>, SVector<f64, K>), Error> {
        if let (Some(M_inverse), false) = (&self.M_inverse, held.iter().any(|h| *h)) {
            return Ok((M_inverse * rhs, SVector::zeros()));
        }
        let mut M = self.M;
        for i in (0..N).filter(|i| held[*i]) {
            M.row_mut(i).fill(0.0);
            M.column_mut(i).fill(0.0);
            M[(i, i)] = 1.0;
            rhs[i] = 0.0;
        }
        let Jc = self.Jc * selector(held, false);
        let L_inv = M
            .cholesky()
            .and_then(|chol| {
                chol.l()
                    .solve_lower_triangular(&SMatrix::<f64, N, N>::identity())
            })
            .ok_or(Error::Unsolvable {
                what: "mass matrix is not positive definite",
                residual: 0.0,
            })?;
        let G = Jc * L_inv.transpose();
        let y = L_inv * rhs;
        let G_pinv = Svd::new(&G, tolerance).pseudo_inverse();
        let correction = G_pinv * (G * y - a_ref);
        let x = L_inv.transpose() * (y - correction);
        let lambda = G_pinv.transpose() * correction;
        Ok((x, lambda))
    }
}

/// The diagonal 0/1 matrix that keeps the joints whose flag is `which`
/// (`selector(stuck, false)` keeps the free joints).
fn selector<const N: usize>(flags: &[bool; N], which: bool) -> SMatrix<f64, N, N> {
    SMatrix::from_diagonal(&SVector::from_fn(
        |i, _| {
            if flags[i] == which {
                1.0
            } else {
                0.0
            }
        },
    ))
}

/// The friction modes at rest-or-moving state `(q, qd)` for torque `Gamma`
/// and the plant's solution with them. Joints at rest with Coulomb friction
/// start stuck; while one needs more holding torque than its Coulomb bound,
/// the one that exceeds it most is released to slide the way it is pushed
/// (at most n rounds, each a KKT solve).
///
/// # Errors
/// As [`constrained_acceleration`].
#[allow(non_snake_case, clippy::too_many_arguments)]
pub fn friction_modes<
    R: RobotModel<N>,
    C: Constraint<N, Rows = Const<K>>,
    const N: usize,
    const K: usize,
>(
    model: &R,
    constraint: &C,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
    Gamma: &SVector<f64, N>,
    friction: &[JointFriction; N],
    alpha: f64,
    tolerance: &Tolerance,
) -> Result<(FrictionModes<N>, PlantAcceleration<N, K>), Error> {
    let plant = Plant::<N, K>::evaluate(model, constraint, q, qd, alpha)?;
    let mut modes = FrictionModes::sliding(qd);
    for i in 0..N {
        modes.stuck[i] = qd[i] == 0.0 && friction[i].coulomb > 0.0;
    }
    loop {
        let plant = plant.with_friction(friction, &modes, qd);
        let solved = plant.solve(Gamma, &modes.stuck, tolerance)?;
        let slipping = (0..N)
            .filter(|i| modes.stuck[*i])
            .map(|i| {
                let excess = (solved.friction[i] - friction[i].offset).abs() - friction[i].coulomb;
                (i, excess / friction[i].coulomb)
            })
            .filter(|(_, excess)| *excess > 0.0)
            .max_by(|a, b| a.1.total_cmp(&b.1));
        let Some((i, _)) = slipping else {
            return Ok((modes, solved));
        };
        modes.stuck[i] = false;
        modes.sign[i] = sign(solved.friction[i] - friction[i].offset);
    }
}

/// Moves `(q, qd)` back onto the constraint: up to `iterations`
/// Gauss-Newton steps q <- q - pinv(Jc) phi, then qd <- qd - pinv(Jc) Jc qd
/// (the nearest admissible velocity). Returns the remaining |phi|, NaN if
/// the state was not finite.
#[allow(non_snake_case)]
pub fn project_onto_constraint<
    R: RobotModel<N>,
    C: Constraint<N, Rows = Const<K>>,
    const N: usize,
    const K: usize,
>(
    model: &R,
    constraint: &C,
    q: &mut SVector<f64, N>,
    qd: &mut SVector<f64, N>,
    tolerance: &Tolerance,
    iterations: usize,
) -> f64 {
    project_holding::<R, C, N, K>(model, constraint, q, qd, &[false; N], tolerance, iterations)
}

/// [`project_onto_constraint`] moving only the joints not `held` (joints
/// that static friction holds stay where they are): Jc's held columns are
/// left out of every pseudo-inverse.
#[allow(non_snake_case)]
pub fn project_holding<
    R: RobotModel<N>,
    C: Constraint<N, Rows = Const<K>>,
    const N: usize,
    const K: usize,
>(
    model: &R,
    constraint: &C,
    q: &mut SVector<f64, N>,
    qd: &mut SVector<f64, N>,
    held: &[bool; N],
    tolerance: &Tolerance,
    iterations: usize,
) -> f64 {
    let free = selector(held, false);
    let mut violation = 0.0;
    for iteration in 0..=iterations {
        let tool = ToolKinematics::evaluate(model, q, qd);
        let c = ConstraintState::<N, K>::evaluate(constraint, &tool);
        let Jc_pinv = Svd::new(&(c.Jc * free).transpose(), tolerance)
            .pseudo_inverse()
            .transpose();
        violation = c.phi.norm();
        if violation <= 1e-15 || iteration == iterations || !violation.is_finite() {
            *qd -= Jc_pinv * (c.Jc * *qd);
            break;
        }
        *q -= Jc_pinv * c.phi;
    }
    violation
}
