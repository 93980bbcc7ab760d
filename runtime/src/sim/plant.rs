//! The simulation plant: constrained forward dynamics by Lagrange
//! multipliers (the KKT system of spec 3), independent of the projection
//! machinery the controllers use, with Baumgarte stabilisation.
//!
//! ```text
//!   [ M   Jc^T ] [ qdd    ]   [ Gamma - h                              ]
//!   [ Jc  0    ] [ lambda ] = [ -Jcd qd - 2 alpha Jc qd - alpha^2 phi  ]
//!
//!   solved through M = L L^T and G = Jc L^-T:
//!   y = L^-1 (Gamma - h),  r = G y - a_ref,  L^T qdd = y - pinv(G) r,
//!   lambda = pinv(G)^T pinv(G) r   (min norm, redundant rows allowed)
//! ```
//!
//! Gamma_c = Jc^T lambda is the force of the robot on the environment.

use crate::constraint::{Constraint, ConstraintState};
use crate::error::ensure_finite;
use crate::kinematics::ToolKinematics;
use crate::linalg::{Svd, Tolerance};
use crate::{Error, RobotModel};
use nalgebra::{SMatrix, SVector};

/// Joint acceleration and contact multiplier of the constrained plant.
#[allow(non_snake_case)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlantAcceleration<const N: usize, const K: usize> {
    /// qdd (n).
    pub qdd: SVector<f64, N>,
    /// lambda (k), the min-norm multiplier.
    pub lambda: SVector<f64, K>,
    /// Gamma_c = Jc^T lambda (n).
    pub Gamma_c: SVector<f64, N>,
}

/// Solves the KKT system at `(q, qd)` for the applied torque `Gamma`, with
/// Baumgarte rate `alpha` (1/s; 0 for the exact acceleration constraint).
///
/// # Errors
/// [`Error::NonFinite`] for a non-finite state or result, [`Error::Unsolvable`]
/// if M is not numerically positive definite.
#[allow(non_snake_case)]
pub fn constrained_acceleration<
    R: RobotModel<N>,
    C: Constraint<N>,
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
    ensure_finite("q", q.iter())?;
    ensure_finite("qd", qd.iter())?;
    let tool = ToolKinematics::evaluate(model, q, qd);
    let c = ConstraintState::<N, K>::evaluate(constraint, &tool);
    let dynamics = model.dynamics(q, qd);
    let M = dynamics.mass_matrix;
    let h = dynamics.nonlinear_effects();
    ensure_finite("the model's M", M.iter())?;
    ensure_finite("the model's h = b + g + friction", h.iter())?;
    ensure_finite("the constraint Jacobian Jc", c.Jc.iter())?;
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
    let G = c.Jc * L_inv.transpose();
    let a_ref = -c.Jcd_qd - c.Jc * qd * (2.0 * alpha) - c.phi * (alpha * alpha);
    let y = L_inv * (Gamma - h);
    let G_pinv = Svd::new(&G, tolerance).pseudo_inverse();
    let correction = G_pinv * (G * y - a_ref);
    let qdd = L_inv.transpose() * (y - correction);
    let lambda = G_pinv.transpose() * correction;
    let result = PlantAcceleration {
        qdd,
        lambda,
        Gamma_c: c.Jc.transpose() * lambda,
    };
    ensure_finite(
        "plant acceleration",
        result.qdd.iter().chain(result.lambda.iter()),
    )?;
    Ok(result)
}

/// Moves `(q, qd)` back onto the constraint: up to `iterations`
/// Gauss-Newton steps q <- q - pinv(Jc) phi, then qd <- qd - pinv(Jc) Jc qd
/// (the nearest admissible velocity). Returns the remaining |phi|, NaN if
/// the state was not finite.
#[allow(non_snake_case)]
pub fn project_onto_constraint<
    R: RobotModel<N>,
    C: Constraint<N>,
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
    let mut violation = 0.0;
    for iteration in 0..=iterations {
        let tool = ToolKinematics::evaluate(model, q, qd);
        let c = ConstraintState::<N, K>::evaluate(constraint, &tool);
        let Jc_pinv = Svd::new(&c.Jc.transpose(), tolerance)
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
