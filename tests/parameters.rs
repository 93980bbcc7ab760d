//! The regressor and the base parameters: tau = Y theta = Y_b theta_b on
//! every bundled robot and on random chains, and the base parameters are
//! exactly as many as the regressor's numerical rank.

use nalgebra::{DMatrix, DVector, SVector};
use projdyn::parameters::LinearInParameters;
use projdyn_codegen::chain::Chain;
use projdyn_codegen::derive::{derive, derive_only, regressor, Stages};
use projdyn_codegen::reference;
use projdyn_tests::chains::{random_chain, random_dh_chain};
use projdyn_tests::{load, relative_error, Rng};

/// Singular values under this fraction of the largest count as zero.
const RANK_TOLERANCE: f64 = 1e-9;

/// The numerical rank of `w` and its condition number on that rank.
fn rank(w: &DMatrix<f64>) -> (usize, f64) {
    let sigma = w.clone().singular_values();
    let largest = sigma.max();
    let kept: Vec<f64> = sigma
        .iter()
        .copied()
        .filter(|s| *s > RANK_TOLERANCE * largest)
        .collect();
    let smallest = kept.iter().copied().fold(f64::INFINITY, f64::min);
    (kept.len(), largest / smallest)
}

fn check_robot<R, const N: usize, const P: usize, const B: usize>(model: R, file: &str)
where
    R: LinearInParameters<N, P, B>,
{
    let chain = load(file);
    assert!(
        derive(&chain).base_parameters().unwrap().by_rules,
        "{file}: the grouping rules did not hold"
    );
    let mut rng = Rng::new(0x9e9e);
    let theta = SVector::<f64, P>::from(model.standard_parameters());
    let theta_b = SVector::<f64, B>::from(model.base_parameters());
    assert_eq!(P, 14 * N, "{file}: 14 standard parameters a joint");
    let recombined = model.base_parameters_of(&model.standard_parameters());
    let (error, entry) = relative_error(&recombined, theta_b.as_slice());
    assert!(
        error < 1e-14,
        "{file}: base parameter {entry} is not its combination"
    );
    let mut stacked = DMatrix::zeros(0, P);
    let mut stacked_base = DMatrix::zeros(0, B);
    for state in 0..1000 {
        let q: SVector<f64, N> = rng.joint_vector(&chain, 1.0);
        let qd: SVector<f64, N> = rng.joint_vector(&chain, 0.7);
        let qdd: SVector<f64, N> = rng.joint_vector(&chain, 1.5);
        let tau = model.inverse_dynamics(&q, &qd, &qdd);
        let y = model.regressor(&q, &qd, &qdd);
        let y_b = model.base_regressor(&q, &qd, &qdd);
        for (what, got) in [("Y theta", y * theta), ("Y_b theta_b", y_b * theta_b)] {
            let (error, entry) = relative_error(got.as_slice(), tau.as_slice());
            assert!(
                error < 1e-12,
                "{file}: {what} against tau, state {state}: joint {} off by {error:.1e}",
                entry + 1
            );
        }
        if state < 4 * P / N + 10 {
            let rows = stacked.nrows();
            stacked = stacked.insert_rows(rows, N, 0.0);
            stacked.view_mut((rows, 0), (N, P)).copy_from(&y);
            stacked_base = stacked_base.insert_rows(rows, N, 0.0);
            stacked_base.view_mut((rows, 0), (N, B)).copy_from(&y_b);
        }
    }
    // Gautier: the base parameters are as many as the rank of the stacked
    // regressor, and their columns are independent.
    let (full_rank, _) = rank(&stacked);
    let (base_rank, condition) = rank(&stacked_base);
    assert_eq!(full_rank, B, "{file}: rank of Y over random states");
    assert_eq!(
        base_rank, B,
        "{file}: the base regressor loses rank (condition {condition:.1e})"
    );
}

macro_rules! parameter_tests {
    ($robot:ident, $ty:ident, $file:literal) => {
        #[test]
        fn $robot() {
            use projdyn_robots::$robot as generated;
            check_robot::<
                _,
                { generated::DOF },
                { generated::STANDARD_PARAMETER_COUNT },
                { generated::BASE_PARAMETER_COUNT },
            >(generated::$ty, $file);
        }
    };
}

projdyn_robots::for_each_robot!(parameter_tests);

/// The same on a random chain, through the graph: Y theta against the
/// numeric reference's inverse dynamics, and the rank of Y.
fn check_chain(chain: &Chain, seed: u64) {
    let n = chain.dof();
    // The regressor and inverse dynamics: the test stops at those stages.
    let stages = Stages {
        dynamics: true,
        parameters: true,
        ..Stages::NONE
    };
    let derivation = derive_only(chain, stages);
    let (parameters, dynamics) = (
        derivation.outputs.parameters.as_ref().unwrap(),
        derivation.outputs.dynamics.as_ref().unwrap(),
    );
    let theta = DVector::from_vec(regressor::standard_parameters(chain));
    let base = &parameters.base;
    assert!(
        base.by_rules,
        "random chain seed {seed} ({n} joints): the grouping rules did not hold"
    );
    let theta_b = DVector::from_vec(base.values.clone());
    let p = theta.len();
    let mut rng = Rng::new(seed ^ 0x7e57);
    let states = 4 * p / n + 10;
    let mut stacked = DMatrix::zeros(states * n, p);
    for state in 0..states {
        let q = DVector::from_fn(n, |_, _| rng.uniform(-3.0, 3.0));
        let qd = DVector::from_fn(n, |_, _| rng.uniform(-2.0, 2.0));
        let qdd = DVector::from_fn(n, |_, _| rng.uniform(-2.0, 2.0));
        let symbols: Vec<f64> = q
            .iter()
            .chain(qd.iter())
            .chain(qdd.iter())
            .copied()
            .collect();
        let values = derivation.graph.evaluate(&symbols);
        let y = DMatrix::from_fn(n, p, |i, k| values[parameters.regressor[k][i].index()]);
        let y_b = DMatrix::from_fn(n, base.columns.len(), |i, k| y[(i, base.columns[k])]);
        let tau = reference::inverse_dynamics(chain, &q, &qd, &qdd);
        let generated = DVector::from_fn(n, |i, _| values[dynamics.inverse_dynamics[i].index()]);
        for (what, got) in [("Y theta", &y * &theta), ("Y_b theta_b", &y_b * &theta_b)] {
            // Against the generated inverse dynamics to 1e-12, and against
            // the independent reference (its own rounding) to 1e-10.
            for (against, tau, bound) in
                [("generated", &generated, 1e-12), ("reference", &tau, 1e-10)]
            {
                let (error, entry) = relative_error(got.as_slice(), tau.as_slice());
                assert!(
                    error < bound,
                    "random chain seed {seed} ({n} joints): {what} against the {against} tau: state {state}: joint {} off by {error:.1e}",
                    entry + 1
                );
            }
        }
        stacked.view_mut((state * n, 0), (n, p)).copy_from(&y);
    }
    let (full_rank, _) = rank(&stacked);
    assert_eq!(
        full_rank,
        base.columns.len(),
        "random chain seed {seed} ({n} joints): rank of Y"
    );
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig { cases: 48, failure_persistence: None, ..Default::default() })]
    #[test]
    fn random_dh_chains_have_as_many_base_parameters_as_their_regressor_has_rank(seed in proptest::prelude::any::<u64>(), n in 1usize..=7) {
        check_chain(&random_dh_chain(seed, n), seed);
    }

    #[test]
    fn random_general_chains_have_as_many_base_parameters_as_their_regressor_has_rank(seed in proptest::prelude::any::<u64>(), n in 1usize..=7) {
        check_chain(&random_chain(seed, n), seed);
    }

    #[test]
    fn random_right_angled_chains_have_as_many_base_parameters_as_their_regressor_has_rank(seed in proptest::prelude::any::<u64>(), n in 1usize..=7) {
        check_chain(&right_angled(random_chain(seed, n), seed), seed);
    }
}

/// `chain` with every axis a signed coordinate axis and every placement's
/// rotation a signed permutation: axes parallel or perpendicular, the
/// special geometries of real arms, where the armature and parallel-axis
/// groupings apply.
fn right_angled(mut chain: Chain, seed: u64) -> Chain {
    let mut rng = Rng::new(seed ^ 0xa4a1);
    let mut pick = |k: usize| ((rng.unit() * k as f64) as usize).min(k - 1);
    let sign = |s: usize| if s == 0 { 1.0 } else { -1.0 };
    for body in &mut chain.bodies {
        let mut axis = [0.0; 3];
        axis[pick(3)] = sign(pick(2));
        body.axis = axis;
        let permutation = [
            [0, 1, 2],
            [1, 2, 0],
            [2, 0, 1],
            [0, 2, 1],
            [2, 1, 0],
            [1, 0, 2],
        ][pick(6)];
        let signs = [sign(pick(2)), sign(pick(2))];
        let mut rotation = [[0.0; 3]; 3];
        for (row, &column) in permutation.iter().enumerate().take(2) {
            rotation[row][column] = signs[row];
        }
        // The third row completes a proper rotation: the cross product of the first two.
        let (r0, r1) = (rotation[0], rotation[1]);
        rotation[2] = [
            r0[1] * r1[2] - r0[2] * r1[1],
            r0[2] * r1[0] - r0[0] * r1[2],
            r0[0] * r1[1] - r0[1] * r1[0],
        ];
        body.placement.rotation = rotation;
    }
    chain
}

/// A chain whose base-parameter coefficients lost 1.5e-10 before the
/// least-squares fit equilibrated the regressor's columns.
#[test]
fn an_ill_scaled_chain_keeps_its_base_parameters_exact() {
    check_chain(
        &random_dh_chain(677_240_126_682_131_376, 4),
        677_240_126_682_131_376,
    );
}

/// A chain CI's random draw found (P R P P P, then R): joint 2's axis lies
/// within 1e-4 of bodies 4 and 5's x-y planes, so their MX and MY are
/// nearly parallel columns and MZ is the combination if taken in order,
/// with coefficients of 9,105; an SVD solve for them missed its residual
/// bound and kept a dependent column (rank 31 against 32 base parameters).
/// Pivoted, the base parameters are as many as the rank, and their
/// coefficients stay small.
#[test]
fn nearly_parallel_first_moment_columns_are_exchanged_for_a_well_conditioned_base() {
    let seed = 17_382_305_815_471_719_516;
    for n in [5, 6] {
        let chain = random_chain(seed, n);
        check_chain(&chain, seed);
        let derivation = derive_only(
            &chain,
            Stages {
                dynamics: true,
                parameters: true,
                ..Stages::NONE
            },
        );
        let base = &derivation.outputs.parameters.as_ref().unwrap().base;
        let largest = base
            .combinations
            .iter()
            .flatten()
            .map(|(_, c)| c.abs())
            .fold(0.0, f64::max);
        assert!(
            largest < 100.0,
            "{n} joints: a base parameter's coefficient is {largest:.1e}"
        );
    }
}
