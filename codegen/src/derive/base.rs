//! Base parameters: the combinations of standard parameters that the joint
//! torques determine (Gautier 1990; Khalil and Dombre 14.5), for any axes
//! and joint types.
//!
//! ```text
//! 1. the grouping rules (derive/grouping.rs) on the standard parameters as
//!    symbols: Y theta = sum_k Y_k (G_k . theta), G_k = 0 for a parameter
//!    grouped into others (on z: YYj, MZj, Mj; a prismatic body's inertia;
//!    the first body's inertia but one; an armature)
//! 2. W = [Y(x_1); ...; Y(x_S)] at S seeded random states checks step 1:
//!    W e_k = sum_l W e_l G_l[k] for every k, to rounding (else the rules
//!    are left out and step 3 finds every grouping)
//! 3. the rest, which the rules do not cover (e.g. the SCARA's MX3 beside
//!    parallel axes around a prismatic joint, an offset friction against
//!    gravity along a prismatic axis): scan the kept
//!    columns in parameter order, keep one unless it is a combination of
//!    those kept (Gram-Schmidt residual under 1e-7 of its norm);
//!    W_dependent = W_kept beta (Householder QR on unit columns); where a
//!    dependent column carries over 4 times a kept one's unit column, the
//!    two change places (a better-conditioned base regressor, smaller beta)
//! theta_base = G_kept theta + beta G_dependent theta
//! ```
//!
//! The rules' coefficients are exact expressions of the geometry, evaluated
//! in floating point (0.316, not 0.31600000000012); only the special cases'
//! beta come from least squares. Scanning in order keeps the earlier
//! joint's parameter where two combine (ZZ1R = ZZ1 + YY2 + ...), the names
//! of Khalil's grouping.

use super::grouping::{standard_combinations, Combination};
use crate::chain::Chain;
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
    /// Whether the grouping rules held on the regressor (step 2); always
    /// on a chain the rules cover, which the tests check.
    pub by_rules: bool,
}

impl BaseParameters {
    /// Each base parameter's name: its own standard parameter's
    /// (`standard`, in regressor order), with `R` where others are
    /// regrouped into it (Khalil's `ZZ1R`).
    pub fn names(&self, standard: &[String]) -> Vec<String> {
        self.combinations
            .iter()
            .map(|terms| {
                let own = &standard[terms[0].0];
                if terms.len() > 1 {
                    format!("{own}R")
                } else {
                    own.clone()
                }
            })
            .collect()
    }

    /// A full set of standard parameters whose base parameters are `base`:
    /// `nominal` (the robot file's) for every parameter the fit cannot see,
    /// and each base parameter's own one set so its combination gives its
    /// value, `pi_own = beta - sum of the regrouped c pi_nominal`. Any such
    /// set gives the same dynamics (tau = Y_b beta), so a model built from
    /// it is the identified model exactly.
    ///
    /// Each own parameter appears in no other combination (its regressor
    /// column is a base column), so setting it changes no other value.
    pub fn standard_with(&self, base: &[f64], nominal: &[f64]) -> Vec<f64> {
        let mut standard = nominal.to_vec();
        for (terms, beta) in self.combinations.iter().zip(base) {
            let regrouped: f64 = terms[1..].iter().map(|(j, c)| c * nominal[*j]).sum();
            standard[terms[0].0] = beta - regrouped;
        }
        standard
    }
}

/// A column whose norm is under this fraction of the largest is zero.
const NEGLIGIBLE: f64 = 1e-12;

/// Relative Gram-Schmidt residual under which a column counts as dependent.
const DEPENDENT: f64 = 1e-7;

/// A coefficient under this is the rounding of a zero (cos(pi/2) = 6e-17 times a length).
const ROUNDING: f64 = 1e-13;

/// The base parameters of `chain`'s regressor `columns` (one per standard
/// parameter, each `n` entries, reading the first `3 n` symbols q, qd,
/// qdd) for the standard values `standard`.
pub fn base_parameters(
    graph: &Graph,
    columns: &[Vec<Id>],
    standard: &[f64],
    chain: &Chain,
) -> BaseParameters {
    let w = stacked_regressor(graph, columns);
    // A column this small is rounding: products that cancel but that the
    // graph does not fold (c2 (9.81 s2) - s2 (9.81 c2)).
    let negligible = NEGLIGIBLE * w.column_iter().map(|c| c.norm()).fold(0.0, f64::max);
    let ruled = standard_combinations(chain);
    let by_rules = rules_hold(&w, &ruled, negligible);
    let grouped = if by_rules {
        ruled
    } else {
        (0..w.ncols())
            .map(|k| Combination::unit(k, w.ncols()))
            .collect()
    };
    let candidates: Vec<usize> = (0..w.ncols())
        .filter(|&k| grouped[k].0.iter().any(|&c| c != 0.0))
        .collect();
    let mut kept = independent_columns(&w, &candidates, negligible);
    // Each exchange multiplies the kept unit columns' volume by more than
    // PIVOT, and that volume is at most 1, so few are ever made; the bound
    // only keeps rounding from cycling.
    let mut exchanges = 0;
    loop {
        match dependencies(&w, &kept, &candidates, negligible) {
            Ok(dependencies) => match exchange(&dependencies) {
                Some((position, column)) if exchanges < w.ncols() => {
                    exchanges += 1;
                    kept[position] = column;
                    kept.sort_unstable();
                }
                _ => return assemble(kept, &dependencies, &grouped, standard, by_rules),
            },
            // Not a combination after all (a residual near the threshold):
            // it is a base parameter of its own.
            Err(column) => {
                kept.push(column);
                kept.sort_unstable();
            }
        }
    }
}

/// The base parameters of the `kept` columns, the others expressed in them.
fn assemble(
    kept: Vec<usize>,
    dependencies: &[Dependency],
    grouped: &[Combination],
    standard: &[f64],
    by_rules: bool,
) -> BaseParameters {
    let combinations = combine(&kept, dependencies, grouped);
    let values = combinations
        .iter()
        .map(|terms| terms.iter().map(|&(k, c)| c * standard[k]).sum())
        .collect();
    BaseParameters {
        columns: kept,
        combinations,
        values,
        by_rules,
    }
}

/// A dependent column that carries more than this weight of a kept one's
/// unit column replaces it: the rules' own combinations have weights near
/// 1, and keeping their order keeps Khalil's names.
const PIVOT: f64 = 4.0;

/// The exchange that conditions the base regressor best, if any is worth
/// it: the dependent column and the kept position where its weight on a
/// unit column is largest, when over `PIVOT`.
///
/// Scanning in parameter order keeps whichever of a nearly dependent set
/// comes first: behind a revolute joint whose axis lies almost in a later
/// prismatic body's x-y plane, MX and MY of that body are nearly parallel
/// and MZ, the well-conditioned one, is the combination, with coefficients
/// of 10^4. Exchanging keeps MX and MZ with coefficients under 1, as column
/// pivoting would (Gautier 1991).
fn exchange(dependencies: &[Dependency]) -> Option<(usize, usize)> {
    let mut best: Option<(usize, usize, f64)> = None;
    for dependency in dependencies {
        for (position, weight) in dependency.weights.iter().map(|w| w.abs()).enumerate() {
            if weight > PIVOT && best.map_or(true, |(_, _, most)| weight > most) {
                best = Some((position, dependency.column, weight));
            }
        }
    }
    best.map(|(position, column, _)| (position, column))
}

/// Step 2: every standard column is what the rules say, to rounding.
fn rules_hold(w: &DMatrix<f64>, grouped: &[Combination], negligible: f64) -> bool {
    (0..w.ncols()).all(|k| {
        let mut sum = DVector::zeros(w.nrows());
        let mut scale = w.column(k).norm();
        for (l, g) in grouped.iter().enumerate() {
            if g.0[k] != 0.0 {
                let term = w.column(l) * g.0[k];
                scale += term.norm();
                sum += term;
            }
        }
        // Columns of rounding (`negligible`) are zero on either side.
        (w.column(k) - sum).norm() <= 1e-9 * scale + negligible
    })
}

/// A column that the kept ones reproduce: W e_column = W_kept beta.
struct Dependency {
    column: usize,
    beta: Vec<f64>,
    /// beta on unit columns: the weight of each kept column's direction in
    /// this one's, `beta_i |W e_kept_i| / |W e_column|`.
    weights: Vec<f64>,
}

/// Each base parameter's terms: its grouped combination plus beta times
/// each dependent one's, own parameter first, rounding dropped.
fn combine(
    kept: &[usize],
    dependencies: &[Dependency],
    grouped: &[Combination],
) -> Vec<Vec<(usize, f64)>> {
    kept.iter()
        .enumerate()
        .map(|(i, &own)| {
            let mut total = grouped[own].clone();
            for dependency in dependencies {
                if dependency.beta[i] != 0.0 {
                    total = total + grouped[dependency.column].clone() * dependency.beta[i];
                }
            }
            let mut terms = vec![(own, total.0[own])];
            terms.extend(
                total
                    .0
                    .iter()
                    .enumerate()
                    .filter(|&(k, c)| k != own && c.abs() > ROUNDING)
                    .map(|(k, &c)| (k, c)),
            );
            terms
        })
        .collect()
}

/// Each dependent candidate with its beta over the kept columns, or the
/// first dependent column that the kept ones do not reproduce to rounding.
fn dependencies(
    w: &DMatrix<f64>,
    kept: &[usize],
    candidates: &[usize],
    negligible: f64,
) -> Result<Vec<Dependency>, usize> {
    let w_kept = DMatrix::from_fn(w.nrows(), kept.len(), |r, c| w[(r, kept[c])]);
    // Solved with unit columns: the columns' scales span orders of
    // magnitude (a wrist's inertia beside a base's mass), and equilibrating
    // them keeps the coefficients' rounding near the columns' own.
    let norms: Vec<f64> = w_kept.column_iter().map(|c| c.norm()).collect();
    let unit = DMatrix::from_fn(w_kept.nrows(), kept.len(), |r, c| w_kept[(r, c)] / norms[c]);
    // Householder QR, backward stable: on nearly parallel kept columns an
    // SVD solve left residuals of 1e-6 where this leaves 1e-12.
    let qr = unit.qr();
    let (q, r) = (qr.q(), qr.r());
    let mut dependencies = vec![];
    for &column in candidates.iter().filter(|c| !kept.contains(c)) {
        let target = w.column(column).into_owned();
        let scale = target.norm();
        if scale <= negligible {
            continue; // a parameter the torques never see
        }
        let scaled_beta = r
            .solve_upper_triangular(&(q.transpose() * &target))
            .ok_or(column)?;
        let beta = DVector::from_fn(kept.len(), |i, _| scaled_beta[i] / norms[i]);
        let residual = (&w_kept * &beta - &target).norm() / scale;
        if residual.is_nan() || residual > 1e-8 {
            return Err(column);
        }
        dependencies.push(Dependency {
            column,
            beta: beta
                .iter()
                .map(|&b| if b.abs() > 1e-11 { b } else { 0.0 })
                .collect(),
            weights: scaled_beta.iter().map(|b| b / scale).collect(),
        });
    }
    Ok(dependencies)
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

/// The columns of `w` among `candidates` that are not combinations of
/// earlier kept ones, in order.
fn independent_columns(w: &DMatrix<f64>, candidates: &[usize], negligible: f64) -> Vec<usize> {
    let mut basis: Vec<DVector<f64>> = Vec::new();
    let mut kept = Vec::new();
    for &k in candidates {
        let column = w.column(k);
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
