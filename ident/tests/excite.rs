//! `excite`: the optimised trajectory stays within the limits, is better
//! conditioned than where it started, and identifies more parameters than a
//! plain multi-sine of the same size.

#![allow(clippy::unwrap_used)]

use nalgebra::SVector;
use projdyn::parameters::LinearInParameters;
use projdyn::RobotModel;
use projdyn_ident::excite::{excite, Excitation, ExciteOptions};
use projdyn_ident::identify::{identify, Observation};
use projdyn_robots::panda::Panda;

use projdyn_tests::Rng;

/// Samples of `e` over `periods` periods at 100 Hz, torques with 0.02 N m noise.
fn samples<const N: usize, R: RobotModel<N>>(
    model: &R,
    e: &Excitation<N>,
    periods: usize,
) -> Vec<Observation<N>> {
    let mut rng = Rng::new(5);
    let count = (e.period() * 100.0) as usize * periods;
    (0..count)
        .map(|s| {
            let (q, qd, qdd) = e.at(s as f64 / 100.0);
            let noise = SVector::from_fn(|_, _| 0.02 * rng.gaussian());
            Observation::new(q, qd, qdd, model.inverse_dynamics(&q, &qd, &qdd) + noise)
        })
        .collect()
}

#[ignore = "slow tier: cargo test --workspace -- --ignored"]
#[test]
fn the_pandas_excitation_is_within_its_limits_and_identifies_more() {
    let options = ExciteOptions::default();
    let e = excite(&Panda, &options).unwrap();
    let few = excite(
        &Panda,
        &ExciteOptions {
            iterations: 0,
            ..options
        },
    )
    .unwrap();
    eprintln!("condition {:.1} (start {:.1})", e.condition, few.condition);
    assert!(
        e.condition < 0.5 * few.condition,
        "{} against the start's {}",
        e.condition,
        few.condition
    );
    // Within the limits on a grid finer than the search's.
    let (position, speed, effort) = (
        Panda.position_limits(),
        Panda.velocity_limits(),
        Panda.effort_limits(),
    );
    for s in 0..2000 {
        let (q, qd, qdd) = e.at(e.period() * s as f64 / 2000.0);
        let tau = Panda.inverse_dynamics(&q, &qd, &qdd);
        for j in 0..7 {
            assert!(
                q[j] > position[j].0 && q[j] < position[j].1,
                "joint {} at {}",
                j + 1,
                q[j]
            );
            assert!(
                qd[j].abs() < speed[j] && tau[j].abs() < effort[j],
                "joint {}",
                j + 1
            );
        }
    }
    let well = |e: &Excitation<7>| {
        let fit = identify(&Panda, &samples(&Panda, e, 3)).unwrap();
        let truth = Panda.base_parameters();
        for (i, truth) in truth.iter().enumerate() {
            let sd = fit.relative_std_dev[i] / 100.0 * fit.values[i].abs();
            assert!(
                (fit.values[i] - truth).abs() <= 3.5 * sd + 1e-9,
                "{}",
                fit.names[i]
            );
        }
        fit.relative_std_dev.iter().filter(|d| **d < 1.0).count()
    };
    let (optimised, started) = (well(&e), well(&few));
    eprintln!("under 1 %: {optimised} optimised, {started} at the start");
    assert!(optimised > started);
}
