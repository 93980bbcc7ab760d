//! Base parameters: the combinations of standard parameters that the joint
//! torques determine (Gautier 1990; Khalil and Dombre 14.5), found from the
//! regressor itself, so for any axes and joint types.
//!
//! ```text
//! W = [Y(x_1); ...; Y(x_S)]           the regressor at S random states
//! scan W's columns in parameter order; keep a column unless it is a
//!   combination of those kept (Gram-Schmidt residual under 1e-7 of its norm)
//! W_dependent = W_kept beta           (least squares; the residual is rounding)
//! theta_base = theta_kept + beta theta_dependent
//! ```
//!
//! Scanning in order keeps the earlier joint's parameter where two combine
//! (ZZ1R = ZZ1 + YY2 + ...), the names of Khalil's grouping. The states are
//! seeded, so generation is deterministic.

use crate::graph::{Graph, Id};
use nalgebra::{DMatrix, DVector};

/// The base parameters of a regressor.
#[derive(Clone, Debug, PartialEq)]
pub struct BaseParameters {
    /// Index of each base parameter's own standard parameter (its column of
    /// the regressor is the base regressor's), ascending.
    pub columns: Vec<usize>,
    /// Each base parameter as `(standard index, coefficient)` terms, its own
    /// first with coefficient 1.
    pub combinations: Vec<Vec<(usize, f64)>>,
    /// Their values for the robot file's standard parameters.
    pub values: Vec<f64>,
}

/// A column whose norm is under this fraction of the largest is zero.
const NEGLIGIBLE: f64 = 1e-12;

/// Relative Gram-Schmidt residual under which a column counts as dependent.
const DEPENDENT: f64 = 1e-7;

/// The base parameters of the regressor `columns` (one per standard
/// parameter, each `n` entries, reading the first `3 n` symbols q, qd,
/// qdd) for the standard values `standard`.
pub fn base_parameters(graph: &Graph, columns: &[Vec<Id>], standard: &[f64]) -> BaseParameters {
    let w = stacked_regressor(graph, columns);
    // A column this small is rounding: products that cancel but that the
    // graph does not fold (c2 (9.81 s2) - s2 (9.81 c2)).
    let negligible = NEGLIGIBLE * w.column_iter().map(|c| c.norm()).fold(0.0, f64::max);
    let mut kept = independent_columns(&w, negligible);
    loop {
        match combinations(&w, &kept, negligible) {
            Ok(combinations) => {
                let values = combinations
                    .iter()
                    .map(|terms| terms.iter().map(|&(k, c)| c * standard[k]).sum())
                    .collect();
                return BaseParameters {
                    columns: kept,
                    combinations,
                    values,
                };
            }
            // Not a combination after all (a residual near the threshold):
            // it is a base parameter of its own.
            Err(column) => {
                kept.push(column);
                kept.sort_unstable();
            }
        }
    }
}

/// Each kept column's combination, or the first dependent column that the
/// kept ones do not reproduce to rounding.
fn combinations(
    w: &DMatrix<f64>,
    kept: &[usize],
    negligible: f64,
) -> Result<Vec<Vec<(usize, f64)>>, usize> {
    let w_kept = DMatrix::from_fn(w.nrows(), kept.len(), |r, c| w[(r, kept[c])]);
    // Solved with unit columns: the columns' scales span orders of
    // magnitude (a wrist's inertia beside a base's mass), and equilibrating
    // them keeps the coefficients' rounding near the columns' own.
    let norms: Vec<f64> = w_kept.column_iter().map(|c| c.norm()).collect();
    let unit = DMatrix::from_fn(w_kept.nrows(), kept.len(), |r, c| w_kept[(r, c)] / norms[c]);
    let svd = unit.svd(true, true);
    let mut combinations: Vec<Vec<(usize, f64)>> = kept.iter().map(|&k| vec![(k, 1.0)]).collect();
    for column in (0..w.ncols()).filter(|c| !kept.contains(c)) {
        let target = w.column(column).into_owned();
        let scale = target.norm();
        if scale <= negligible {
            continue; // a parameter the torques never see
        }
        let scaled_beta = svd.solve(&target, 1e-14).map_err(|_| column)?;
        let beta = DVector::from_fn(kept.len(), |i, _| scaled_beta[i] / norms[i]);
        let residual = (&w_kept * &beta - &target).norm() / scale;
        if residual.is_nan() || residual > 1e-8 {
            return Err(column);
        }
        for (i, &b) in beta.iter().enumerate() {
            if b.abs() > 1e-11 {
                combinations[i].push((column, b));
            }
        }
    }
    Ok(combinations)
}

/// Y at seeded random states, stacked: row `s n + i`, column k.
fn stacked_regressor(graph: &Graph, columns: &[Vec<Id>]) -> DMatrix<f64> {
    let n = columns.first().map_or(0, Vec::len);
    let p = columns.len();
    let states = (3 * p).div_ceil(n.max(1)) + 10;
    let mut seed = 0x5eed_ba5e_u64;
    let mut next = move || {
        // SplitMix64, uniform in [-1, 1).
        seed = seed.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = seed;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    };
    let mut w = DMatrix::zeros(states * n, p);
    for s in 0..states {
        let symbols: Vec<f64> = (0..3 * n)
            .map(|i| if i < n { 3.0 * next() } else { 2.0 * next() })
            .collect();
        let values = graph.evaluate(&symbols);
        for (k, column) in columns.iter().enumerate() {
            for (i, id) in column.iter().enumerate() {
                w[(s * n + i, k)] = values[id.index()];
            }
        }
    }
    w
}

/// The columns of `w` that are not combinations of earlier kept ones, in order.
fn independent_columns(w: &DMatrix<f64>, negligible: f64) -> Vec<usize> {
    let mut basis: Vec<DVector<f64>> = Vec::new();
    let mut kept = Vec::new();
    for (k, column) in w.column_iter().enumerate() {
        let norm = column.norm();
        if norm <= negligible {
            continue;
        }
        let mut r: DVector<f64> = column / norm;
        // Twice: one pass of Gram-Schmidt loses orthogonality on near-dependent columns.
        for _ in 0..2 {
            for q in &basis {
                let along = q.dot(&r);
                r -= q * along;
            }
        }
        let residual = r.norm();
        if residual > DEPENDENT {
            basis.push(r / residual);
            kept.push(k);
        }
    }
    kept
}
