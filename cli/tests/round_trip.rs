//! Identification's round trip, as `scenarios/identification/` documents
//! it: `projdyn excite` writes two excitation trajectories, `projdyn
//! simulate` runs the robot along them with encoder and torque noise, and
//! `projdyn identify` fits the first run's positions and torques (qd and
//! qdd estimated) and predicts the second's torques.
//!
//! What must come back: the base parameters the fit says it determines
//! (relative standard deviation under 1 %) lie within 1 % of the robot
//! file's values, or within 3 of their standard deviations where those
//! are close to 1 % (statistics alone puts some of those just past 1 %:
//! 3.5 standard deviations bound an honest estimate's error), and the
//! prediction error on the second trajectory is the noise level.

// Helpers outside `#[test]` functions unwrap too: a failed set-up is a failed test.
#![allow(clippy::unwrap_used)]

use projdyn::parameters::LinearInParameters;
use projdyn_robots::panda::Panda;
use projdyn_robots::phantom_omni::PhantomOmni;
use std::path::{Path, PathBuf};
use std::process::Command;

fn projdyn(args: &[&str]) -> String {
    let run = Command::new(env!("CARGO_BIN_EXE_projdyn"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "projdyn {args:?}: {}",
        String::from_utf8_lossy(&run.stderr)
    );
    String::from_utf8_lossy(&run.stdout).into_owned()
}

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// What the round trip of `robot` gave.
struct Outcome {
    /// Parameters with relative standard deviations under 1 %.
    determined: usize,
    /// Those of them within 1 % of the file's value.
    within_1: usize,
    /// Per joint: prediction error RMS on the second trajectory over the fit's residual RMS.
    prediction_over_noise: Vec<f64>,
}

fn round_trip(robot: &str, truth: &[f64]) -> Outcome {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../target/cli-scratch/round-trip")
        .join(robot);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    // The committed scenarios, beside trajectories excite writes afresh.
    let scenarios = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/identification");
    let mut files: Vec<PathBuf> = vec![];
    for name in [robot.to_string(), format!("{robot}_validation")] {
        let file = dir.join(format!("{name}.yaml"));
        std::fs::copy(scenarios.join(format!("{name}.yaml")), &file).unwrap();
        files.push(file);
    }
    for (seed, csv) in [
        ("1", format!("{robot}_excitation.csv")),
        ("2", format!("{robot}_excitation_2.csv")),
    ] {
        projdyn(&["excite", robot, "--seed", seed, "-o", path(&dir.join(csv))]);
    }
    let sim = dir.join("sim");
    projdyn(&[
        "simulate",
        path(&files[0]),
        path(&files[1]),
        "-o",
        path(&sim),
        "--no-plots",
    ]);
    let fit = dir.join("fit");
    let series = sim.join(robot).join("series.csv");
    let validation = sim.join(format!("{robot}_validation")).join("series.csv");
    // The series' torque is held for the 1 ms control period from its sample's time.
    projdyn(&[
        "identify",
        robot,
        path(&series),
        "-o",
        path(&fit),
        "--torque-lag",
        "-0.0005",
        "--validate",
        path(&validation),
    ]);
    let yaml: serde_yaml::Value =
        serde_yaml::from_str(&std::fs::read_to_string(fit.join("identified.yaml")).unwrap())
            .unwrap();
    let parameters = yaml["base_parameters"].as_sequence().unwrap();
    assert_eq!(parameters.len(), truth.len());
    let (mut determined, mut within_1) = (0, 0);
    for (p, truth) in parameters.iter().zip(truth) {
        let deviation = p["relative_std_dev_percent"]
            .as_f64()
            .unwrap_or(f64::INFINITY);
        if deviation < 1.0 {
            let name = p["name"].as_str().unwrap();
            let error = 100.0 * (p["value"].as_f64().unwrap() - truth).abs() / truth.abs();
            determined += 1;
            within_1 += usize::from(error < 1.0);
            assert!(
                error < 1.0 || error < 3.5 * deviation,
                "{robot} {name}: {error:.2} % off with a deviation of {deviation:.2} %"
            );
        }
    }
    let residual = yaml["joints"].as_sequence().unwrap();
    let predicted = yaml["validation"]["joints"].as_sequence().unwrap();
    let prediction_over_noise = residual
        .iter()
        .zip(predicted)
        .map(|(r, p)| p["prediction_rms"].as_f64().unwrap() / r["residual_rms"].as_f64().unwrap())
        .collect();
    Outcome {
        determined,
        within_1,
        prediction_over_noise,
    }
}

fn report(robot: &str, outcome: &Outcome) {
    eprintln!(
        "{robot}: {} base parameters determined to 1 %, {} of them within 1 %; prediction error over noise per joint {:.2?}",
        outcome.determined, outcome.within_1, outcome.prediction_over_noise
    );
    for (j, ratio) in outcome.prediction_over_noise.iter().enumerate() {
        assert!(
            *ratio < 1.25,
            "{robot} joint {}: prediction error {ratio:.2} times the noise",
            j + 1
        );
    }
}

#[ignore = "slow tier: cargo test --workspace -- --ignored"]
#[test]
fn the_panda_is_identified_from_its_simulated_run_along_an_excitation() {
    let outcome = round_trip("panda", &Panda.base_parameters());
    report("panda", &outcome);
    assert!(outcome.determined >= 15, "{}", outcome.determined);
    assert!(outcome.within_1 * 10 >= outcome.determined * 9);
}

#[ignore = "slow tier: cargo test --workspace -- --ignored"]
#[test]
fn the_phantom_is_identified_from_its_simulated_run_along_an_excitation() {
    let outcome = round_trip("phantom_omni", &PhantomOmni.base_parameters());
    report("phantom_omni", &outcome);
    // Its inertia and gravity parameters: ZZ1R, XX2R, ZZ2R, MX2R, ZZ3, MX3
    // (XX3R's deviation is about 1.5 %).
    assert!(outcome.determined >= 6, "{}", outcome.determined);
    assert!(outcome.within_1 * 10 >= outcome.determined * 9);
}
