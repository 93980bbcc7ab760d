//! Parameter identification: the base parameters that best explain measured
//! joint torques, by weighted least squares (Gautier 1990).
//!
//! ```text
//! W = [Y_b(x_1); ...; Y_b(x_S)],  y = [tau_1; ...; tau_S]   S samples
//! theta_ols = W^+ y,  rho_j = joint j's residuals
//! sigma_j^2 = |rho_j|^2 / (S - B)                            each joint's noise
//! G = diag(1 / sigma_j) W,  theta = G^+ (diag(1 / sigma_j) y)   weighted least squares
//! C = s^2 (G^T G)^-1,  s^2 = |G theta - y_w|^2 / (S N - B)
//! relative standard deviation of theta_i = 100 sqrt(C_ii) / |theta_i|  (%)
//! ```
//!
//! The base parameters are those of the generated model
//! (`projdyn::parameters`); data that does not excite them all (the
//! observation matrix loses rank) is refused with the names of those it
//! cannot separate.

use crate::regressor::{BaseRegressor, Linear};
use nalgebra::{DMatrix, DVector, SVector};
use projdyn::parameters::LinearInParameters;

/// One sample: the joint state and the torques measured at it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Observation<const N: usize> {
    /// Joint positions.
    pub q: SVector<f64, N>,
    /// Joint velocities.
    pub qd: SVector<f64, N>,
    /// Joint accelerations.
    pub qdd: SVector<f64, N>,
    /// Measured joint torques.
    pub tau: SVector<f64, N>,
    /// sgn(qd) as the torques see it: the regressor's Coulomb columns
    /// (`Fc1`..) take it. Where the torques are low-passed, the same
    /// low-pass of sgn(qd) (Gautier's parallel filtering: the step at a
    /// reversal smeared in both alike); else sgn(qd).
    pub coulomb: SVector<f64, N>,
}

impl<const N: usize> Observation<N> {
    /// A sample whose torques are as measured (not low-passed): its
    /// Coulomb columns take sgn(qd).
    pub fn new(
        q: SVector<f64, N>,
        qd: SVector<f64, N>,
        qdd: SVector<f64, N>,
        tau: SVector<f64, N>,
    ) -> Self {
        Observation {
            q,
            qd,
            qdd,
            tau,
            coulomb: qd.map(projdyn::friction::sign),
        }
    }
}

/// The identified base parameters and how well the data determines them.
#[derive(Clone, Debug, PartialEq)]
pub struct Fit {
    /// The base parameters' names, as the model gives them.
    pub names: Vec<String>,
    /// Their identified values.
    pub values: Vec<f64>,
    /// Each value's relative standard deviation (%).
    pub relative_std_dev: Vec<f64>,
    /// The condition number of the observation matrix W.
    pub condition: f64,
    /// Each joint's noise estimate sigma_j from the unweighted fit (its weight is 1 / sigma_j).
    pub joint_sigma: Vec<f64>,
    /// Each joint's RMS torque residual of the weighted fit.
    pub residual_rms: Vec<f64>,
    /// Each joint's rows left out of the fit (near its velocity reversals).
    pub left_out: Vec<usize>,
    /// The inverse of the values' covariance, `G^T G / s^2` (B x B): how
    /// far other values are from these, in the data's own measure
    /// (`d^T information d` is chi-squared with B degrees of freedom for
    /// the true values).
    pub information: DMatrix<f64>,
}

impl Fit {
    /// Each value's standard deviation, in its own units.
    pub fn std_dev(&self) -> Vec<f64> {
        self.values
            .iter()
            .zip(&self.relative_std_dev)
            .map(|(v, r)| v.abs() * r / 100.0)
            .collect()
    }
}

/// Why the data cannot be fitted.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum IdentifyError {
    /// Fewer samples than the weighting needs.
    #[error("{samples} samples are too few: {needed} at least for {parameters} base parameters")]
    TooFewSamples {
        /// Samples given.
        samples: usize,
        /// Samples needed.
        needed: usize,
        /// Base parameters to fit.
        parameters: usize,
    },
    /// A sample holds NaN or infinity.
    #[error("sample {sample}: {field} of joint {joint} is not finite")]
    NonFinite {
        /// 0-based sample index.
        sample: usize,
        /// `q`, `qd`, `qdd` or `tau`.
        field: &'static str,
        /// 1-based joint.
        joint: usize,
    },
    /// More samples than the observation matrix may hold.
    #[error("{samples} samples make an observation matrix of {megabytes} MiB, past {max} MiB; take every k-th sample (--decimate k with k at least {decimate})", max = MAX_OBSERVATION_BYTES >> 20)]
    TooManySamples {
        /// Samples given.
        samples: usize,
        /// The matrix they make, MiB.
        megabytes: usize,
        /// The smallest decimation that fits.
        decimate: usize,
    },
    /// A sample past [`MAX_MAGNITUDE`]: no robot's, and its regressor
    /// would overflow.
    #[error("sample {sample}: {field} of joint {joint} is {value:e}, past {max:e}: no robot moves or pushes so", max = MAX_MAGNITUDE)]
    TooLarge {
        /// 0-based sample index.
        sample: usize,
        /// `q`, `qd`, `qdd` or `tau`.
        field: &'static str,
        /// 1-based joint.
        joint: usize,
        /// The value.
        value: f64,
    },
    /// A sample's regressor overflows (its entries past
    /// [`MAX_REGRESSOR_ENTRY`], where W's products and norms stop being finite).
    #[error("sample {sample}: its regressor reaches {value:.3e} (row of joint {joint}), past {max:e}; the state q, qd, qdd is too large to fit", max = MAX_REGRESSOR_ENTRY)]
    Overflow {
        /// 0-based sample index.
        sample: usize,
        /// 1-based joint of the row.
        joint: usize,
        /// The largest entry's magnitude (may be infinite or NaN).
        value: f64,
    },
    /// The fit itself is not finite (the data's scale defeats double precision).
    #[error(
        "the fit is not finite ({name} = {value}); the data's magnitudes defeat double precision"
    )]
    NotFinite {
        /// The first base parameter that came out non-finite.
        name: String,
        /// Its value.
        value: f64,
    },
    /// The samples do not excite every base parameter.
    #[error("the data does not excite every base parameter (observation matrix rank {rank} of {parameters}); not identifiable from it: {names}")]
    NotIdentifiable {
        /// Numerical rank of the column-scaled observation matrix.
        rank: usize,
        /// Base parameters to fit.
        parameters: usize,
        /// The base parameters in the unexcited directions, comma separated.
        names: String,
    },
}

impl IdentifyError {
    /// The 0-based sample the error is about, where it is about one.
    pub fn sample(&self) -> Option<usize> {
        match self {
            IdentifyError::NonFinite { sample, .. }
            | IdentifyError::TooLarge { sample, .. }
            | IdentifyError::Overflow { sample, .. } => Some(*sample),
            _ => None,
        }
    }
}

/// The largest observation matrix W (samples x joints rows, base
/// parameters columns) a fit builds: the SVDs, the scaled and the weighted
/// copies hold about four of it at once, so about 1 GiB in all.
pub const MAX_OBSERVATION_BYTES: usize = 256 << 20;

/// The largest magnitude a sample's q, qd, qdd or tau may have.
pub const MAX_MAGNITUDE: f64 = 1e100;

/// The largest magnitude of an entry of W: its squares and the column
/// norms the SVD takes stay finite (1e150 squared times a million rows).
pub const MAX_REGRESSOR_ENTRY: f64 = 1e150;

/// A scaled singular value under this fraction of the largest counts as zero.
const RANK_TOLERANCE: f64 = 1e-9;

/// Fits `model`'s base parameters to `samples` (module docs).
///
/// # Errors
/// [`IdentifyError`] for too few samples, a non-finite value, or data that
/// does not excite every base parameter.
pub fn identify<R, const N: usize, const P: usize, const B: usize>(
    model: &R,
    samples: &[Observation<N>],
) -> Result<Fit, IdentifyError>
where
    R: LinearInParameters<N, P, B>,
{
    identify_base(&Linear::<R, P, B>(model), samples)
}

/// [`identify`] for any model with a base regressor ([`BaseRegressor`]):
/// a robot loaded at run time as well as a generated one.
///
/// # Errors
/// As [`identify`].
pub fn identify_base<R: BaseRegressor<N>, const N: usize>(
    model: &R,
    samples: &[Observation<N>],
) -> Result<Fit, IdentifyError> {
    identify_sliding(model, samples, &vec![[true; N]; samples.len()])
}

/// [`identify_base`] on prepared samples: each joint's rows near its
/// velocity reversals left out where the window was given, or where a
/// first fit over every row finds the joint's Coulomb friction (`Fc_j`
/// over 3 of its standard deviations and over the joint's noise sigma);
/// [`Fit::left_out`] says how many.
///
/// # Errors
/// As [`identify_sliding`].
pub fn identify_prepared<R: BaseRegressor<N>, const N: usize>(
    model: &R,
    prepared: &crate::measured::Prepared<N>,
) -> Result<Fit, IdentifyError> {
    let samples = &prepared.observations;
    if prepared.window_given {
        return identify_sliding(model, samples, &prepared.sliding);
    }
    let every_row = identify_base(model, samples)?;
    let sticks: Vec<bool> = (0..N)
        .map(|j| {
            coulomb_column(&every_row.names, j)
                // Above 3 of its deviations and above the joint's torque
                // noise: a friction under the noise neither sticks the fit
                // measurably nor is told from it (the deviations of
                // correlated samples, decimated under the default, run small).
                .is_some_and(|i| {
                    let (value, relative) = (every_row.values[i], every_row.relative_std_dev[i]);
                    value > every_row.joint_sigma[j]
                        && relative.is_finite()
                        && relative < 100.0 / 3.0
                })
        })
        .collect();
    if !sticks.contains(&true) {
        return Ok(every_row);
    }
    let sliding: Vec<[bool; N]> = prepared
        .sliding
        .iter()
        .map(|rows| std::array::from_fn(|j| rows[j] || !sticks[j]))
        .collect();
    identify_sliding(model, samples, &sliding)
}

/// [`identify_base`] on the rows where `sliding[s][j]`: each joint's rows
/// away from its velocity reversals ([`crate::measured`]), where its
/// friction is Fc sgn(qd) + Fv qd as the model has it.
///
/// # Errors
/// As [`identify`]; a joint left with no rows cannot excite its parameters
/// ([`IdentifyError::NotIdentifiable`]).
pub fn identify_sliding<R: BaseRegressor<N>, const N: usize>(
    model: &R,
    samples: &[Observation<N>],
    sliding: &[[bool; N]],
) -> Result<Fit, IdentifyError> {
    let names = model.base_names();
    check_samples(samples, names.len())?;
    let (w, y) = observations(model, samples);
    fit_rows(w, y, sliding, names)
}

/// Enough samples for `b` parameters, not too many, and every value finite.
pub(crate) fn check_samples<const N: usize>(
    samples: &[Observation<N>],
    b: usize,
) -> Result<(), IdentifyError> {
    let needed = b + 2;
    if samples.len() < needed {
        return Err(IdentifyError::TooFewSamples {
            samples: samples.len(),
            needed,
            parameters: b,
        });
    }
    let bytes = samples.len().saturating_mul(N * b * 8);
    if bytes > MAX_OBSERVATION_BYTES {
        return Err(IdentifyError::TooManySamples {
            samples: samples.len(),
            megabytes: bytes >> 20,
            decimate: bytes.div_ceil(MAX_OBSERVATION_BYTES),
        });
    }
    check_finite(samples)
}

/// The weighted least-squares fit (module docs) of parameters `names` to
/// `y = W theta` over the rows where `sliding[s][j]` (row `s N + j`).
pub(crate) fn fit_rows<const N: usize>(
    w: DMatrix<f64>,
    y: DVector<f64>,
    sliding: &[[bool; N]],
    names: Vec<String>,
) -> Result<Fit, IdentifyError> {
    let b = names.len();
    let samples = w.nrows() / N.max(1);
    // Before any SVD: nalgebra's never converges on NaN.
    check_regressor(&w, N)?;
    // The rows that enter the fit, and each one's joint.
    let rows: Vec<usize> = (0..w.nrows())
        .filter(|&r| sliding.get(r / N).map_or(true, |s| s[r % N]))
        .collect();
    let row_joint: Vec<usize> = rows.iter().map(|r| r % N).collect();
    let (w, y) = (w.select_rows(&rows), y.select_rows(&rows));
    check_rank(&w, &names)?;
    let condition = condition_number(&w);
    // Unweighted fit, then each joint's noise from its residuals.
    let ols = solve(&w, &y);
    let residual = &w * &ols - &y;
    let per_joint = |values, j| of_joint(values, &row_joint, j);
    let joint_sigma: Vec<f64> = (0..N)
        .map(|j| {
            let count = per_joint(&residual, j).count();
            let sum: f64 = per_joint(&residual, j).map(|r| r * r).sum();
            let scale = per_joint(&y, j).fold(0.0, |m: f64, t| m.max(t.abs()));
            let degrees = count.saturating_sub(b).max(1) as f64;
            // Noise-free data leaves rounding: a floor keeps the weights finite.
            (sum / degrees).sqrt().max(1e-15 * scale.max(1.0))
        })
        .collect();
    let weight = |r: usize| 1.0 / joint_sigma[row_joint[r]];
    let g = DMatrix::from_fn(w.nrows(), b, |r, c| w[(r, c)] * weight(r));
    let y_w = DVector::from_fn(y.len(), |r, _| y[r] * weight(r));
    let theta = solve(&g, &y_w);
    let weighted_residual = &g * &theta - &y_w;
    let s2 = weighted_residual.norm_squared() / (w.nrows().saturating_sub(b).max(1)) as f64;
    let gram = g.transpose() * &g;
    let information = &gram / s2.max(f64::MIN_POSITIVE);
    let covariance = gram
        .try_inverse()
        .unwrap_or_else(|| DMatrix::from_element(b, b, f64::NAN))
        * s2;
    let relative_std_dev = (0..b)
        .map(|i| 100.0 * covariance[(i, i)].max(0.0).sqrt() / theta[i].abs())
        .collect();
    if let Some(i) = theta.iter().position(|v| !v.is_finite()) {
        return Err(IdentifyError::NotFinite {
            name: names[i].clone(),
            value: theta[i],
        });
    }
    let fitted = &w * &theta - &y;
    let residual_rms = (0..N)
        .map(|j| {
            let count = per_joint(&fitted, j).count().max(1) as f64;
            (per_joint(&fitted, j).map(|r| r * r).sum::<f64>() / count).sqrt()
        })
        .collect();
    let left_out = (0..N)
        .map(|j| {
            (0..samples)
                .filter(|&s| !sliding.get(s).map_or(true, |r| r[j]))
                .count()
        })
        .collect();
    Ok(Fit {
        left_out,
        information,
        names,
        values: theta.iter().copied().collect(),
        relative_std_dev,
        condition,
        joint_sigma,
        residual_rms,
    })
}

/// The entries of `values` whose row is joint `j`'s.
fn of_joint<'a>(
    values: &'a DVector<f64>,
    row_joint: &'a [usize],
    j: usize,
) -> impl Iterator<Item = f64> + 'a {
    values
        .iter()
        .zip(row_joint)
        .filter(move |(_, &joint)| joint == j)
        .map(|(v, _)| *v)
}

fn check_finite<const N: usize>(samples: &[Observation<N>]) -> Result<(), IdentifyError> {
    for (sample, o) in samples.iter().enumerate() {
        for (field, v) in [("q", &o.q), ("qd", &o.qd), ("qdd", &o.qdd), ("tau", &o.tau)] {
            if let Some(j) = v.iter().position(|x| !x.is_finite()) {
                return Err(IdentifyError::NonFinite {
                    sample,
                    field,
                    joint: j + 1,
                });
            }
            if let Some(j) = v.iter().position(|x| x.abs() > MAX_MAGNITUDE) {
                return Err(IdentifyError::TooLarge {
                    sample,
                    field,
                    joint: j + 1,
                    value: v[j],
                });
            }
        }
    }
    Ok(())
}

/// Every entry of W finite and within [`MAX_REGRESSOR_ENTRY`], or the
/// first sample (of `n` rows each) where it is not.
fn check_regressor(w: &DMatrix<f64>, n: usize) -> Result<(), IdentifyError> {
    for (c, column) in w.column_iter().enumerate() {
        if let Some(r) = column
            .iter()
            .position(|x| x.is_nan() || x.abs() > MAX_REGRESSOR_ENTRY)
        {
            // The sample's worst entry over every column, for the message.
            let sample = r / n;
            let value = (0..w.ncols())
                .flat_map(|k| (0..n).map(move |j| (k, j)))
                .map(|(k, j)| w[(sample * n + j, k)].abs())
                .fold(
                    w[(r, c)].abs(),
                    |m, x| if x.is_nan() || x > m { x } else { m },
                );
            return Err(IdentifyError::Overflow {
                sample,
                joint: r % n + 1,
                value,
            });
        }
    }
    Ok(())
}

/// The base parameter of joint `j`'s (0-based) Coulomb friction, `Fc{j+1}`
/// as the generator names it, where it is one.
fn coulomb_column(names: &[String], j: usize) -> Option<usize> {
    let name = format!("Fc{}", j + 1);
    names.iter().position(|n| *n == name)
}

/// W and y, sample by sample (row `s N + j` is joint j of sample s), the
/// Coulomb columns `Fc1`.. (sgn(qd_j) on joint j's row, nothing on the
/// others) from each sample's [`Observation::coulomb`].
fn observations<R: BaseRegressor<N>, const N: usize>(
    model: &R,
    samples: &[Observation<N>],
) -> (DMatrix<f64>, DVector<f64>) {
    let mut w = base_observation_matrix(model, samples.iter().map(|o| (o.q, o.qd, o.qdd)));
    let names = model.base_names();
    for j in 0..N {
        if let Some(c) = coulomb_column(&names, j) {
            for (s, o) in samples.iter().enumerate() {
                w[(s * N + j, c)] = o.coulomb[j];
            }
        }
    }
    let mut y = DVector::zeros(samples.len() * N);
    for (s, o) in samples.iter().enumerate() {
        y.rows_mut(s * N, N).copy_from(&o.tau);
    }
    (w, y)
}

/// W, the base regressor stacked over `states` (q, qd, qdd): row `s N + j`
/// is joint j of state s.
pub fn observation_matrix<R, const N: usize, const P: usize, const B: usize>(
    model: &R,
    states: impl ExactSizeIterator<Item = (SVector<f64, N>, SVector<f64, N>, SVector<f64, N>)>,
) -> DMatrix<f64>
where
    R: LinearInParameters<N, P, B>,
{
    base_observation_matrix(&Linear::<R, P, B>(model), states)
}

/// [`observation_matrix`] for any [`BaseRegressor`].
pub fn base_observation_matrix<R: BaseRegressor<N>, const N: usize>(
    model: &R,
    states: impl ExactSizeIterator<Item = (SVector<f64, N>, SVector<f64, N>, SVector<f64, N>)>,
) -> DMatrix<f64> {
    let b = model.base_names().len();
    let mut w = DMatrix::zeros(states.len() * N, b);
    let mut block = vec![0.0; N * b];
    for (s, (q, qd, qdd)) in states.enumerate() {
        model.fill_base_regressor(&q, &qd, &qdd, &mut block);
        for c in 0..b {
            for r in 0..N {
                w[(s * N + r, c)] = block[c * N + r];
            }
        }
    }
    w
}

/// W with unit columns: how independent the columns are, whatever their units.
fn scaled(w: &DMatrix<f64>) -> DMatrix<f64> {
    let mut scaled = w.clone();
    for mut column in scaled.column_iter_mut() {
        let norm = column.norm();
        if norm > 0.0 {
            column /= norm;
        }
    }
    scaled
}

/// Refuses data whose scaled W loses rank, naming the base parameters of
/// the unexcited directions (those a null vector weighs at 10 % or more).
fn check_rank(w: &DMatrix<f64>, names: &[String]) -> Result<(), IdentifyError> {
    let svd = scaled(w).svd(false, true);
    let largest = svd.singular_values.max();
    let v_t = svd.v_t.unwrap_or_else(|| DMatrix::zeros(0, 0));
    let weak: Vec<usize> = (0..svd.singular_values.len())
        .filter(|&i| svd.singular_values[i] <= RANK_TOLERANCE * largest)
        .collect();
    if weak.is_empty() {
        return Ok(());
    }
    let mut unexcited: Vec<&str> = Vec::new();
    for &i in &weak {
        for (k, name) in names.iter().enumerate() {
            if i < v_t.nrows() && v_t[(i, k)].abs() >= 0.1 && !unexcited.contains(&name.as_str()) {
                unexcited.push(name);
            }
        }
    }
    Err(IdentifyError::NotIdentifiable {
        rank: names.len() - weak.len(),
        parameters: names.len(),
        names: unexcited.join(", "),
    })
}

/// sigma_max / sigma_min of W.
/// sigma_max / sigma_min of W; infinite where W loses rank or holds NaN.
pub fn condition_number(w: &DMatrix<f64>) -> f64 {
    let sigma = w.clone().singular_values();
    let condition = sigma.max() / sigma.min();
    if condition.is_finite() {
        condition
    } else {
        f64::INFINITY
    }
}

/// The least-squares solution of `a x = b` (full column rank, checked).
fn solve(a: &DMatrix<f64>, b: &DVector<f64>) -> DVector<f64> {
    a.clone()
        .svd(true, true)
        .solve(b, 0.0)
        .unwrap_or_else(|_| DVector::from_element(a.ncols(), f64::NAN))
}
