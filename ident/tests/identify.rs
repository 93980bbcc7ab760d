//! Identification round trip: torques of a bundled robot along a
//! multi-sine trajectory, with Gaussian noise, give back its base
//! parameters; and data that cannot be fitted is refused by name.

#![allow(clippy::unwrap_used)]

use nalgebra::SVector;
use projdyn::parameters::LinearInParameters;
use projdyn::RobotModel;
use projdyn_ident::identify::{identify, IdentifyError, Observation};
use projdyn_robots::panda::Panda;
use projdyn_robots::phantom_omni::PhantomOmni;

use projdyn_tests::{multisine, Rng, State};

/// The multi-sine of `seed` at 100 Hz.
fn trajectory<const N: usize>(
    q0: [f64; N],
    amplitude: f64,
    seed: u64,
    samples: usize,
) -> Vec<State<N>> {
    multisine(q0, amplitude, &mut Rng::new(seed), samples, 100.0)
}

fn observations<R: RobotModel<N>, const N: usize>(
    model: &R,
    states: &[(SVector<f64, N>, SVector<f64, N>, SVector<f64, N>)],
    sigma: f64,
    seed: u64,
) -> Vec<Observation<N>> {
    let mut noise = Rng::new(seed);
    states
        .iter()
        .map(|&(q, qd, qdd)| {
            let tau = model.inverse_dynamics(&q, &qd, &qdd)
                + SVector::from_fn(|_, _| sigma * noise.gaussian());
            Observation::new(q, qd, qdd, tau)
        })
        .collect()
}

/// Identify on one trajectory, predict another: every base parameter comes
/// back within 3.5 of its standard deviations, the well-determined ones
/// (deviation under a third of a percent) within 1 %, and the prediction
/// error on fresh data is the noise. Returns how many were well determined.
fn round_trip<R: LinearInParameters<N, P, B>, const N: usize, const P: usize, const B: usize>(
    model: R,
    q0: [f64; N],
    amplitude: f64,
    sigma: f64,
) -> (usize, f64) {
    let fit = identify(
        &model,
        &observations(&model, &trajectory(q0, amplitude, 1, 6000), sigma, 2),
    )
    .unwrap();
    let truth = model.base_parameters();
    // Every value within 3.5 of its standard deviations; those determined
    // to a third of a percent within 1 %.
    let mut well = 0;
    for (i, truth) in truth.iter().enumerate() {
        let deviation = fit.relative_std_dev[i];
        let off = (fit.values[i] - truth).abs();
        let standard_deviation = deviation / 100.0 * fit.values[i].abs();
        assert!(
            off <= 3.5 * standard_deviation + 1e-9,
            "{}: {} = {} against {} (deviation {deviation:.3} %)",
            model.name(),
            fit.names[i],
            fit.values[i],
            truth
        );
        if deviation < 1.0 / 3.0 {
            well += 1;
            let error = 100.0 * off / truth.abs();
            assert!(
                error < 1.0,
                "{}: {} {error:.3} % off",
                model.name(),
                fit.names[i]
            );
        }
    }
    // Fresh data: the prediction's error is the noise alone.
    let theta = SVector::<f64, B>::from_iterator(fit.values.iter().copied());
    let fresh = observations(&model, &trajectory(q0, amplitude, 3, 2000), sigma, 4);
    let mut sum = 0.0;
    for o in &fresh {
        sum += (model.base_regressor(&o.q, &o.qd, &o.qdd) * theta - o.tau).norm_squared();
    }
    let rms = (sum / (fresh.len() * N) as f64).sqrt();
    assert!(
        rms < 1.1 * sigma,
        "{}: prediction RMS {rms:.4} against noise {sigma}",
        model.name()
    );
    for (j, s) in fit.joint_sigma.iter().enumerate() {
        assert!(
            (s - sigma).abs() < 0.1 * sigma,
            "{}: joint {} noise estimate {s:.4} against {sigma}",
            model.name(),
            j + 1
        );
    }
    (well, rms)
}

/// The trajectory is a plain multi-sine, not optimised for the condition of
/// W (about 1e4): the wrist's small inertias and the parameters that are
/// zero (the Panda's friction) stay poorly determined, and the checks hold
/// them to their deviations instead. (The PHANTOM's torques are too small
/// for such a trajectory to determine any of its parameters to a third of
/// a percent at a realistic noise; it awaits an optimised excitation.)
#[test]
fn the_panda_gives_back_its_base_parameters() {
    let (well, rms) = round_trip(Panda, [0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8], 1.2, 0.02);
    assert!(
        well >= 5,
        "Panda: only {well} of 69 base parameters determined to a third of a percent"
    );
    // Fresh samples carry fresh noise: a prediction closer than the noise
    // would mean the check reused the fitted data.
    assert!(
        rms > 0.9 * 0.02,
        "prediction RMS {rms:.4} is below the noise"
    );
}

#[test]
fn data_that_cannot_be_fitted_is_refused_by_name() {
    let states = trajectory([0.0, 0.3, -0.5], 0.8, 5, 200);
    let mut samples = observations(&PhantomOmni, &states, 0.01, 6);
    let few = identify(&PhantomOmni, &samples[..10]).unwrap_err();
    assert!(
        matches!(
            few,
            IdentifyError::TooFewSamples {
                samples: 10,
                needed: 27,
                parameters: 25
            }
        ),
        "{few}"
    );
    // Joint 3 held still: its parameters are not excited.
    for o in &mut samples {
        o.q[2] = -0.5;
        o.qd[2] = 0.0;
        o.qdd[2] = 0.0;
    }
    let message = identify(&PhantomOmni, &samples).unwrap_err().to_string();
    assert!(
        message.contains("not identifiable from it") && message.contains("Fv3"),
        "{message}"
    );
    // A million Panda samples would make a 3.9 GB W (and its SVD): refused
    // before it is built, with the decimation that fits.
    let panda_states = trajectory([0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8], 0.5, 3, 100);
    let panda_samples = observations(&Panda, &panda_states, 0.0, 1);
    let many: Vec<_> = panda_samples
        .iter()
        .cycle()
        .take(1_000_000)
        .cloned()
        .collect();
    let message = identify(&Panda, &many).unwrap_err().to_string();
    assert!(
        message.starts_with("1000000 samples make an observation matrix of 3684 MiB, past 256 MiB; take every k-th sample (--decimate k with k at least 15)"),
        "{message}"
    );
    samples[7].tau[1] = f64::NAN;
    let nan = identify(&PhantomOmni, &samples).unwrap_err();
    assert_eq!(
        nan,
        IdentifyError::NonFinite {
            sample: 7,
            field: "tau",
            joint: 2
        }
    );
}
