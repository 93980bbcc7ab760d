//! Physically consistent parameters from a fit (`projdyn_ident::physical`):
//! the Panda's torques with noise, fitted, then made consistent. The truth
//! is consistent, so the consistent fit lies no further from the estimate
//! than the truth does, and it gives back the truth to its deviations.

#![allow(clippy::unwrap_used)]

use nalgebra::SVector;
use projdyn::parameters::LinearInParameters;
use projdyn::RobotModel;
use projdyn_ident::identify::{identify, Fit, Observation};
use projdyn_ident::physical::{check_physical, consistent, consistent_with};
use projdyn_ident::{BaseRegressor, Linear};
use projdyn_robots::panda::Panda;
use projdyn_tests::{multisine, Rng};

const Q0: [f64; 7] = [0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8];

/// The Panda's torques along a multi-sine at 100 Hz, with noise sigma.
fn panda_fit(sigma: f64) -> Fit {
    let states = multisine(Q0, 1.2, &mut Rng::new(1), 6000, 100.0);
    let mut noise = Rng::new(2);
    let samples: Vec<Observation<7>> = states
        .iter()
        .map(|&(q, qd, qdd)| {
            let tau = Panda.inverse_dynamics(&q, &qd, &qdd)
                + SVector::from_fn(|_, _| sigma * noise.gaussian());
            Observation::new(q, qd, qdd, tau)
        })
        .collect();
    identify(&Panda, &samples).unwrap()
}

fn model() -> Linear<'static, Panda, 98, 69> {
    Linear::<Panda, 98, 69>(&Panda)
}

/// Every base parameter within 3.5 of the fit's deviations of the Panda's own.
fn within_deviations_of_the_truth(fit: &Fit, base: &[f64]) {
    let truth = Panda.base_parameters();
    for (i, sd) in fit.std_dev().iter().enumerate() {
        let off = (base[i] - truth[i]).abs();
        assert!(
            off <= 3.5 * sd + 1e-9,
            "{}: {} against {} (sd {sd:.3e})",
            fit.names[i],
            base[i],
            truth[i]
        );
    }
}

/// The Panda's file has no friction, so the unconstrained fit gives some
/// friction coefficients below zero; the consistent fit is physical, no
/// further from the estimate than the truth, and within 3.5 deviations of
/// the truth in every base parameter.
#[test]
fn the_pandas_consistent_parameters_are_physical_and_as_near_the_data_as_the_truth() {
    let fit = panda_fit(0.02);
    let negative = fit
        .names
        .iter()
        .zip(&fit.values)
        .filter(|(n, v)| (n.starts_with("Fv") || n.starts_with("Fc")) && **v < 0.0)
        .count();
    assert!(
        negative > 0,
        "the unconstrained fit is physical already; the test shows nothing"
    );
    let consistent = consistent(&model(), &fit).unwrap();
    assert!(consistent.converged, "{} steps", consistent.steps);
    assert_eq!(check_physical(&consistent.standard), Ok(()));
    assert!(
        consistent.chi_squared <= consistent.file_chi_squared * (1.0 + 1e-6),
        "chi-squared {} against the truth's {}",
        consistent.chi_squared,
        consistent.file_chi_squared
    );
    // The base parameters the standard ones give are what the model computes.
    let standard: [f64; 98] = std::array::from_fn(|i| consistent.standard[i]);
    let base = Panda.base_parameters_of(&standard);
    for (a, b) in base.iter().zip(&consistent.base) {
        assert!((a - b).abs() <= 1e-12 * a.abs().max(1.0));
    }
    within_deviations_of_the_truth(&fit, &consistent.base);
    for (name, v) in model().base_names().iter().zip(&consistent.base) {
        if name.starts_with("Fv") || name.starts_with("Fc") {
            assert!(*v >= 0.0, "{name} = {v}");
        }
    }
}

/// An estimate no motor has (the viscous friction of joint 2 at 20 of its
/// deviations below zero): the consistent fit puts it at zero, and pays
/// for it in chi-squared: at least 20^2 = 400 (no point with Fv2 >= 0 is
/// nearer: 400 is the marginal distance), at most the truth's.
#[test]
fn a_negative_friction_is_brought_to_zero_and_paid_for_in_chi_squared() {
    let mut fit = panda_fit(0.02);
    let i = fit.names.iter().position(|n| n == "Fv2").unwrap();
    let sd = fit.std_dev()[i];
    fit.values[i] = -20.0 * sd;
    let consistent = consistent(&model(), &fit).unwrap();
    assert!(consistent.converged, "{} steps", consistent.steps);
    assert_eq!(check_physical(&consistent.standard), Ok(()));
    let fv2 = consistent.base[i];
    assert!((0.0..0.5 * sd).contains(&fv2), "Fv2 = {fv2:e} (sd {sd:e})");
    assert!(
        (399.0..=consistent.file_chi_squared).contains(&consistent.chi_squared),
        "chi-squared {} (the truth's {})",
        consistent.chi_squared,
        consistent.file_chi_squared
    );
}

/// A prior far from the truth (every mass 40 % heavier, every first moment
/// and inertia 30 % off) changes what the data cannot see, not what it
/// can: the consistent fit is still within 3.5 deviations of the truth.
#[test]
fn a_wrong_prior_moves_only_what_the_data_cannot_see() {
    let fit = panda_fit(0.02);
    let model = model();
    let mut prior = model.standard_values();
    for (k, v) in prior.iter_mut().enumerate() {
        *v *= match k % 14 {
            0..=5 => 1.3,
            6..=8 => 0.7,
            9 => 1.4,
            _ => 1.0,
        };
    }
    let consistent = consistent_with(&fit, &prior, &model.base_combinations()).unwrap();
    assert!(consistent.converged, "{} steps", consistent.steps);
    assert_eq!(check_physical(&consistent.standard), Ok(()));
    within_deviations_of_the_truth(&fit, &consistent.base);
    assert!(consistent.chi_squared <= consistent.file_chi_squared);
}
