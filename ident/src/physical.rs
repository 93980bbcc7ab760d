//! Physically consistent parameters: the standard parameters nearest a fit
//! that rigid bodies and motors can have (Wensing, Kim and Slotine 2017),
//! with the entropic prior of Rucker and Wensing (2022).
//!
//! ```text
//! body j's pseudo-inertia  J = [ Sigma  h ]    Sigma = ∫ r r^T dm = tr(I)/2 1 - I   (about the body origin)
//!                              [ h^T    m ]    h = m c;  a rigid body  <=>  J positive definite
//!
//! minimise over theta (14 per joint)
//!     (K theta - theta_b)^T C^-1 (K theta - theta_b)          the fit's own chi-squared: how far, in
//!                                                             the data's measure, from the estimate
//!   + lambda sum_j [-log det(J0_j^-1 J_j) + tr(J0_j^-1 J_j) - 4]   each body's entropic divergence from the
//!                                                             file's body J0: a weak pull for what the data
//!                                                             cannot see, infinite as J nears the boundary
//!   + lambda sum [x/x0 - log(x/x0) - 1]  for Ia, Fv, Fc       the same for the actuators (x > 0)
//!   + gamma^2 |(Fo - Fo0) / s|^2                              the friction offset's pull to the file
//! by damped Newton, each step halved until every body stays a body
//! ```
//!
//! K maps standard parameters to base parameters, theta_b and C are the
//! fit's estimate and covariance ([`Fit::information`] is C^-1). The
//! problem is convex (a quadratic, and log-determinant barriers that are
//! self-concordant), so damped Newton finds its one minimum from any
//! consistent start, in tens to hundreds of steps. The data sees only K theta; the
//! divergence picks, among the standard parameters with the same base
//! parameters, the consistent ones nearest the file's, and keeps every body
//! strictly inside the cone (the log-Cholesky parametrization of the same
//! paper reaches the same minimum, slowly: its coordinates bend the flat
//! directions the data leaves, measured at hundreds of steps on the Panda).

use crate::identify::Fit;
use crate::regressor::BaseRegressor;
use nalgebra::{DMatrix, DVector, Matrix3, Matrix4};

/// Standard parameters per joint ([`projdyn::parameters`] order).
const PER_JOINT: usize = 14;

/// lambda: each divergence's weight. Near its minimum a change of x % in
/// a body or actuator costs about lambda (x/100)^2, against 1 per standard
/// deviation of the data: the file decides only what the data does not.
const LAMBDA: f64 = 1e-3;

/// gamma: the friction offset's pull to the file, per its scale.
const GAMMA: f64 = 1e-3;

/// Newton's most steps.
const MAX_STEPS: usize = 2000;

/// Physically consistent standard parameters and how far they are from the fit.
#[derive(Clone, Debug, PartialEq)]
pub struct Consistent {
    /// The standard parameters, 14 per joint: every body's pseudo-inertia
    /// positive definite, armature and viscous and Coulomb friction > 0.
    pub standard: Vec<f64>,
    /// Their base parameters, in the fit's order.
    pub base: Vec<f64>,
    /// `(base - fit)^T C^-1 (base - fit)`: about 0 when the fit is
    /// consistent already; for data from a rigid-body robot, about the base
    /// parameter count or less (the truth is consistent and lies that far).
    pub chi_squared: f64,
    /// The same measure for the robot file's own base parameters.
    pub file_chi_squared: f64,
    /// Newton steps taken.
    pub steps: usize,
    /// Whether the Newton decrement fell under its tolerance (else the
    /// parameters are consistent but maybe not the nearest).
    pub converged: bool,
}

impl Consistent {
    /// Each base parameter's distance from the fit, in its standard deviations.
    pub fn std_devs_from_fit(&self, fit: &Fit) -> Vec<f64> {
        self.base
            .iter()
            .zip(&fit.values)
            .zip(fit.std_dev())
            .map(|((b, v), sd)| if sd > 0.0 { (b - v) / sd } else { 0.0 })
            .collect()
    }
}

/// Why no consistent parameters were found.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PhysicalError {
    /// The fit is not of this model.
    #[error("the fit has {fit} base parameters and the model {model}: it is another robot's")]
    Mismatch {
        /// The fit's count.
        fit: usize,
        /// The model's count.
        model: usize,
    },
    /// The search left finite numbers.
    #[error("the search for consistent parameters left finite numbers (the fit's scale defeats double precision)")]
    NotFinite,
}

/// The physical standard parameters nearest `fit` of `model` (module docs),
/// the model file's values as the prior.
///
/// # Errors
/// [`PhysicalError`]: a fit of another model, or a search that fails.
pub fn consistent<R: BaseRegressor<N>, const N: usize>(
    model: &R,
    fit: &Fit,
) -> Result<Consistent, PhysicalError> {
    consistent_with(fit, &model.standard_values(), &model.base_combinations())
}

/// [`consistent`] for standard parameters `prior` (14 per joint) whose base
/// parameters are `combinations` of them.
///
/// # Errors
/// As [`consistent`].
pub fn consistent_with(
    fit: &Fit,
    prior: &[f64],
    combinations: &[Vec<(usize, f64)>],
) -> Result<Consistent, PhysicalError> {
    let (b, p) = (fit.values.len(), prior.len());
    if combinations.len() != b || fit.information.shape() != (b, b) || p % PER_JOINT != 0 {
        return Err(PhysicalError::Mismatch {
            fit: b,
            model: combinations.len(),
        });
    }
    let mut k = DMatrix::zeros(b, p);
    for (i, terms) in combinations.iter().enumerate() {
        for &(s, c) in terms.iter().filter(|(s, _)| *s < p) {
            k[(i, s)] += c;
        }
    }
    let problem = Problem::new(fit, prior, k, combinations);
    let (theta, steps, converged) = problem.minimise(problem.start());
    if theta.iter().any(|v| !v.is_finite()) {
        return Err(PhysicalError::NotFinite);
    }
    Ok(Consistent {
        chi_squared: problem.chi_squared(&theta),
        file_chi_squared: problem.chi_squared(&DVector::from_column_slice(prior)),
        base: (&problem.k * &theta).iter().copied().collect(),
        standard: theta.iter().copied().collect(),
        steps,
        converged,
    })
}

/// Whether standard parameters (14 per joint) are physical, else the first
/// joint (1-based) that is not and why.
pub fn check_physical(standard: &[f64]) -> Result<(), (usize, &'static str)> {
    for (j, p) in standard.chunks(PER_JOINT).enumerate() {
        if pseudo_inertia(p).cholesky().is_none() {
            return Err((j + 1, "its pseudo-inertia is not positive definite"));
        }
        if p.len() == PER_JOINT && (p[10] < 0.0 || p[11] < 0.0 || p[12] < 0.0) {
            return Err((j + 1, "its armature or friction is negative"));
        }
    }
    Ok(())
}

/// The objective of the module docs, its pieces precomputed.
struct Problem<'a> {
    /// Base parameters from standard ones (B x P).
    k: DMatrix<f64>,
    /// C^-1.
    information: &'a DMatrix<f64>,
    /// The fit's base parameters.
    estimate: DVector<f64>,
    prior: &'a [f64],
    /// Each body's prior pseudo-inertia (made a body where the file's is not), inverted.
    prior_inverse: Vec<Matrix4<f64>>,
    /// Their log-determinants.
    prior_log_det: Vec<f64>,
    /// Each joint's x0 for Ia, Fv, Fc, and the scale s of Fo.
    actuator_prior: Vec<[f64; 4]>,
    /// Where the search starts: a consistent point.
    start: DVector<f64>,
}

impl<'a> Problem<'a> {
    fn new(
        fit: &'a Fit,
        prior: &'a [f64],
        k: DMatrix<f64>,
        combinations: &[Vec<(usize, f64)>],
    ) -> Self {
        let own = own_values(fit, combinations, prior.len());
        let scale = kind_scales(prior, &own);
        // scale[2] is a hundredth of the heaviest body.
        let least = 1e-3 * (100.0 * scale[2]).max(1.0);
        let mut start = DVector::from_column_slice(prior);
        let (mut prior_inverse, mut prior_log_det, mut actuator_prior) = (vec![], vec![], vec![]);
        for (j, p) in prior.chunks(PER_JOINT).enumerate() {
            let body = Some(pseudo_inertia(p))
                .filter(|m| m.cholesky().is_some())
                .unwrap_or_else(|| made_physical(p, least));
            let inertial = inertial(&body);
            start.rows_mut(j * PER_JOINT, 10).copy_from_slice(&inertial);
            prior_log_det.push(log_det(&body).unwrap_or(0.0));
            prior_inverse.push(body.try_inverse().unwrap_or_else(Matrix4::identity));
            let x0: [f64; 4] = std::array::from_fn(|i| {
                let floor = scale[3 + i];
                if i == 3 {
                    p[13].abs().max(floor)
                } else {
                    p[10 + i].max(floor)
                }
            });
            // The actuators start at the fit's value where it is theirs
            // alone (and positive), the nearest consistent guess.
            for i in 0..3 {
                let k = j * PER_JOINT + 10 + i;
                start[k] = own[k].unwrap_or(p[10 + i]).max(x0[i]);
            }
            start[j * PER_JOINT + 13] = own[j * PER_JOINT + 13].unwrap_or(p[13]);
            actuator_prior.push(x0);
        }
        Problem {
            k,
            information: &fit.information,
            estimate: DVector::from_column_slice(&fit.values),
            prior,
            prior_inverse,
            prior_log_det,
            actuator_prior,
            start,
        }
    }

    fn start(&self) -> DVector<f64> {
        self.start.clone()
    }

    /// (K theta - theta_b)^T C^-1 (K theta - theta_b).
    fn chi_squared(&self, theta: &DVector<f64>) -> f64 {
        let d = &self.k * theta - &self.estimate;
        d.dot(&(self.information * &d))
    }

    /// The objective, or `None` outside its domain (a body that is not one,
    /// an actuator parameter at or below zero).
    fn value(&self, theta: &DVector<f64>) -> Option<f64> {
        let mut f = self.chi_squared(theta);
        for (j, p) in theta.as_slice().chunks(PER_JOINT).enumerate() {
            let body = pseudo_inertia(p);
            let divergence = self.prior_log_det[j] - log_det(&body)?
                + (self.prior_inverse[j] * body).trace()
                - 4.0;
            f += LAMBDA * divergence;
            let x0 = &self.actuator_prior[j];
            for i in 0..3 {
                let ratio = p[10 + i] / x0[i];
                if ratio.is_nan() || ratio <= 0.0 {
                    return None;
                }
                f += LAMBDA * (ratio - ratio.ln() - 1.0);
            }
            f += (GAMMA * (p[13] - self.prior[j * PER_JOINT + 13]) / x0[3]).powi(2);
        }
        f.is_finite().then_some(f)
    }

    /// The objective's gradient and Hessian at a point of its domain.
    fn derivatives(&self, theta: &DVector<f64>) -> (DVector<f64>, DMatrix<f64>) {
        let d = &self.k * theta - &self.estimate;
        let weighted = self.k.transpose() * self.information;
        let mut gradient = &weighted * d * 2.0;
        let mut hessian = &weighted * &self.k * 2.0;
        let basis = pseudo_inertia_basis();
        for (j, p) in theta.as_slice().chunks(PER_JOINT).enumerate() {
            let at = j * PER_JOINT;
            let inverse = pseudo_inertia(p)
                .try_inverse()
                .unwrap_or_else(Matrix4::zeros);
            // d(-log det J) = -tr(J^-1 dJ); d^2 = tr(J^-1 dJ_a J^-1 dJ_b).
            let products: Vec<Matrix4<f64>> = basis.iter().map(|m| inverse * m).collect();
            for a in 0..10 {
                gradient[at + a] +=
                    LAMBDA * (-products[a].trace() + (self.prior_inverse[j] * basis[a]).trace());
                for b in 0..10 {
                    hessian[(at + a, at + b)] += LAMBDA * (products[a] * products[b]).trace();
                }
            }
            let x0 = &self.actuator_prior[j];
            for i in 0..3 {
                let x = p[10 + i];
                gradient[at + 10 + i] += LAMBDA * (1.0 / x0[i] - 1.0 / x);
                hessian[(at + 10 + i, at + 10 + i)] += LAMBDA / (x * x);
            }
            let w = (GAMMA / x0[3]).powi(2);
            gradient[at + 13] += 2.0 * w * (p[13] - self.prior[at + 13]);
            hessian[(at + 13, at + 13)] += 2.0 * w;
        }
        (gradient, hessian)
    }

    /// Damped Newton from `theta` (a point of the domain): the minimum,
    /// the steps taken, and whether the decrement met its tolerance.
    fn minimise(&self, mut theta: DVector<f64>) -> (DVector<f64>, usize, bool) {
        let Some(mut f) = self.value(&theta) else {
            return (theta, 0, false);
        };
        for step in 0..MAX_STEPS {
            let (g, h) = self.derivatives(&theta);
            let Some(direction) = newton_direction(&h, &g) else {
                return (theta, step, false);
            };
            // Half the squared Newton decrement: what the step would gain.
            let decrement = -g.dot(&direction);
            if decrement < 1e-12 * (1.0 + f.abs()) {
                return (theta, step, true);
            }
            let mut t = 1.0;
            loop {
                let trial = &theta + &direction * t;
                match self.value(&trial) {
                    Some(value) if value <= f - 0.25 * t * decrement => {
                        (theta, f) = (trial, value);
                        break;
                    }
                    _ if t < 1e-14 => return (theta, step, false),
                    _ => t *= 0.5,
                }
            }
        }
        (theta, MAX_STEPS, false)
    }
}

/// -H^-1 g by Cholesky of H scaled to a unit diagonal (H spans many
/// orders of magnitude: inertias of grams and masses of kilograms).
fn newton_direction(h: &DMatrix<f64>, g: &DVector<f64>) -> Option<DVector<f64>> {
    let scale = h.diagonal().map(|d| 1.0 / d.max(f64::MIN_POSITIVE).sqrt());
    let scaled = DMatrix::from_fn(h.nrows(), h.ncols(), |r, c| h[(r, c)] * scale[r] * scale[c]);
    let solved = scaled.cholesky()?.solve(&-g.component_mul(&scale));
    let direction = solved.component_mul(&scale);
    direction.iter().all(|v| v.is_finite()).then_some(direction)
}

/// log det of a positive definite matrix, `None` for any other.
fn log_det(m: &Matrix4<f64>) -> Option<f64> {
    let l = m.cholesky()?.l();
    let value = 2.0 * (0..4).map(|i| l[(i, i)].ln()).sum::<f64>();
    value.is_finite().then_some(value)
}

/// Where a base parameter is one standard parameter alone (coefficient 1),
/// the fit's value of it, by standard index.
fn own_values(fit: &Fit, combinations: &[Vec<(usize, f64)>], p: usize) -> Vec<Option<f64>> {
    let mut own = vec![None; p];
    for (terms, value) in combinations.iter().zip(&fit.values) {
        if let [(k, c)] = terms.as_slice() {
            if *c == 1.0 && *k < p {
                own[*k] = Some(*value);
            }
        }
    }
    own
}

/// A floor for each kind of parameter (inertia, first moment, mass,
/// armature, viscous, Coulomb, offset): a hundredth of the largest of its
/// kind among the prior and the fit's own values, 1e-6 where all are zero.
/// A zero in the file is pulled toward this, as weakly as the rest.
fn kind_scales(prior: &[f64], own: &[Option<f64>]) -> [f64; 7] {
    let kind = |i: usize| match i % PER_JOINT {
        0..=5 => 0,
        6..=8 => 1,
        9 => 2,
        10 => 3,
        11 => 4,
        12 => 5,
        _ => 6,
    };
    let mut largest = [0.0_f64; 7];
    for (i, v) in prior.iter().enumerate() {
        let of_fit = own.get(i).copied().flatten().unwrap_or(0.0);
        largest[kind(i)] = largest[kind(i)].max(v.abs()).max(of_fit.abs());
    }
    largest.map(|l| if l > 0.0 { 1e-2 * l } else { 1e-6 })
}

/// The ten inertial standard parameters (XX XY XZ YY YZ ZZ MX MY MZ M) of a
/// pseudo-inertia.
fn inertial(j: &Matrix4<f64>) -> [f64; 10] {
    let s = |a: usize, b: usize| j[(a, b)];
    [
        s(1, 1) + s(2, 2),
        -s(0, 1),
        -s(0, 2),
        s(0, 0) + s(2, 2),
        -s(1, 2),
        s(0, 0) + s(1, 1),
        s(0, 3),
        s(1, 3),
        s(2, 3),
        s(3, 3),
    ]
}

/// The pseudo-inertia of a joint's standard parameters (linear in them).
fn pseudo_inertia(p: &[f64]) -> Matrix4<f64> {
    let v = |i: usize| p.get(i).copied().unwrap_or(0.0);
    let inertia = Matrix3::new(v(0), v(1), v(2), v(1), v(3), v(4), v(2), v(4), v(5));
    let sigma = Matrix3::identity() * (inertia.trace() / 2.0) - inertia;
    let mut j = Matrix4::zeros();
    j.fixed_view_mut::<3, 3>(0, 0).copy_from(&sigma);
    for a in 0..3 {
        j[(a, 3)] = v(6 + a);
        j[(3, a)] = v(6 + a);
    }
    j[(3, 3)] = v(9);
    j
}

/// dJ / d theta_a for each of the ten inertial parameters.
fn pseudo_inertia_basis() -> [Matrix4<f64>; 10] {
    std::array::from_fn(|a| {
        let mut p = [0.0; 10];
        p[a] = 1.0;
        pseudo_inertia(&p)
    })
}

/// A body near joint parameters `p` that are not one: their mass (at
/// least `least`) at their centre of mass, spread over a sphere of 5 cm.
fn made_physical(p: &[f64], least: f64) -> Matrix4<f64> {
    let v = |i: usize| p.get(i).copied().unwrap_or(0.0);
    let m = v(9).max(least);
    let c = if v(9) > 0.0 {
        [v(6) / v(9), v(7) / v(9), v(8) / v(9)]
    } else {
        [0.0; 3]
    };
    let spread = 0.05 * 0.05;
    // m (c c^T + spread 1) - m c c^T is positive definite.
    Matrix4::from_fn(|a, b| {
        let (ca, cb) = (
            if a < 3 { c[a] } else { 1.0 },
            if b < 3 { c[b] } else { 1.0 },
        );
        m * (ca * cb + if a == b && a < 3 { spread } else { 0.0 })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A body of the Panda's link 4 size (kg, m, kg m^2 about its origin).
    fn body() -> [f64; 14] {
        [
            0.05, -0.004, 0.002, 0.04, 0.003, 0.02, 0.09, 0.12, -0.03, 3.58, 0.1, 0.2, 0.5, -0.05,
        ]
    }

    #[test]
    fn the_pseudo_inertia_gives_back_the_parameters_it_came_from() {
        let p = body();
        let back = inertial(&pseudo_inertia(&p));
        for (a, b) in back.iter().zip(p) {
            assert!((a - b).abs() < 1e-15, "{a} against {b}");
        }
    }

    /// The objective's gradient and Hessian against central differences,
    /// on one joint with an arbitrary information matrix.
    #[test]
    fn the_derivatives_agree_with_central_differences() {
        let prior = body();
        let b = 14;
        let information = DMatrix::from_fn(b, b, |r, c| {
            let (r, c) = (r as f64, c as f64);
            (if r == c { 50.0 } else { 0.0 }) + (0.3 * (r + 1.0) * (c + 1.0)).cos()
        });
        let fit = Fit {
            names: (0..b).map(|i| format!("p{i}")).collect(),
            values: prior.iter().map(|v| v * 1.05 + 1e-3).collect(),
            relative_std_dev: vec![1.0; b],
            condition: 1.0,
            joint_sigma: vec![1.0],
            residual_rms: vec![1.0],
            left_out: vec![0],
            information,
        };
        let combinations: Vec<Vec<(usize, f64)>> = (0..b).map(|i| vec![(i, 1.0)]).collect();
        let k = DMatrix::identity(b, b);
        let problem = Problem::new(&fit, &prior, k, &combinations);
        let mut theta = DVector::from_column_slice(&prior);
        theta[0] += 0.003;
        theta[11] = 0.25;
        let (g, h) = problem.derivatives(&theta);
        let h_step = 1e-7;
        for i in 0..b {
            let (mut up, mut down) = (theta.clone(), theta.clone());
            up[i] += h_step;
            down[i] -= h_step;
            let numeric =
                (problem.value(&up).unwrap() - problem.value(&down).unwrap()) / (2.0 * h_step);
            assert!(
                (numeric - g[i]).abs() < 1e-5 * (1.0 + g[i].abs()),
                "gradient {i}: {numeric} against {}",
                g[i]
            );
            let (gu, _) = problem.derivatives(&up);
            let (gd, _) = problem.derivatives(&down);
            for j in 0..b {
                let numeric = (gu[j] - gd[j]) / (2.0 * h_step);
                assert!(
                    (numeric - h[(j, i)]).abs() < 1e-4 * (1.0 + h[(j, i)].abs()),
                    "Hessian {j} {i}: {numeric} against {}",
                    h[(j, i)]
                );
            }
        }
    }

    #[test]
    fn a_body_breaking_the_triangle_inequality_is_not_physical() {
        // Point mass at the origin with I = diag(1, 1, 3): Sigma_zz < 0.
        let mut p = [0.0; 14];
        p[0] = 1.0;
        p[3] = 1.0;
        p[5] = 3.0;
        p[9] = 1.0;
        assert_eq!(
            check_physical(&p),
            Err((1, "its pseudo-inertia is not positive definite"))
        );
        assert_eq!(check_physical(&body()), Ok(()));
    }
}
