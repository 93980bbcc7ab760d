//! Identification's round trip, as `scenarios/identification/` documents
//! it: `projdyn excite` writes two excitation trajectories, `projdyn
//! simulate` runs the robot along them with encoder and torque noise, and
//! `projdyn identify` fits the first run's positions and torques (qd and
//! qdd estimated) and predicts the second's torques; then the identified
//! model drives the robot (its file the plant) along the second again, and
//! so does the physically consistent one (`--physical`: a robot file).
//!
//! What must come back: the base parameters the fit says it determines
//! (relative standard deviation under 1 %) lie within 1 % of the robot
//! file's values, or within 3 of their standard deviations where those
//! are close to 1 % (statistics alone puts some of those just past 1 %:
//! 3.5 standard deviations bound an honest estimate's error), and the
//! prediction error on the second trajectory is the noise level.

// Helpers outside `#[test]` functions unwrap too: a failed set-up is a failed test.
#![allow(clippy::unwrap_used, clippy::panic)]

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
    /// Steady tracking error (rad) along the second trajectory with the
    /// robot file as the controller's model, and with the identified one.
    tracking: (f64, f64),
    /// The same with the physically consistent robot file as the model.
    tracking_physical: f64,
}

/// The worst steady error of `scenario`'s row in a results table.
fn steady_error(results: &Path, scenario: &str) -> f64 {
    let table = std::fs::read_to_string(results).unwrap();
    let row = table
        .lines()
        .find(|l| l.starts_with(&format!("| {scenario} |")))
        .unwrap_or_else(|| panic!("no row {scenario} in {table}"));
    // | scenario | robots | law | passive | max error | steady: max, mean, final | ...
    let steady = row.split('|').nth(6).unwrap().trim();
    steady.split(',').next().unwrap().trim().parse().unwrap()
}

fn round_trip(robot: &str, truth: &[f64]) -> Outcome {
    let dir = projdyn_tests::scratch(&format!("round-trip/{robot}")).unwrap();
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
        "--physical",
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
    // The consistent parameters predict the other samples as the fit does.
    let physical = yaml["physical"]["validation"].as_sequence().unwrap();
    for joint in physical {
        let (fit, made) = (
            joint["prediction_rms_fit"].as_f64().unwrap(),
            joint["prediction_rms"].as_f64().unwrap(),
        );
        assert!(made <= 1.05 * fit, "{robot}: {joint:?}");
    }
    let prediction_over_noise = residual
        .iter()
        .zip(predicted)
        .map(|(r, p)| p["prediction_rms"].as_f64().unwrap() / r["residual_rms"].as_f64().unwrap())
        .collect();
    // The identified model in the controller, the robot's file the plant:
    // the second trajectory again, same noise.
    let text = std::fs::read_to_string(&files[1]).unwrap();
    let identified_run = dir.join(format!("{robot}_identified_model.yaml"));
    std::fs::write(
        &identified_run,
        format!("{text}model: {{identified: fit/identified.yaml}}\n"),
    )
    .unwrap();
    let sim_identified = dir.join("sim-identified");
    let table = projdyn(&[
        "simulate",
        path(&identified_run),
        "-o",
        path(&sim_identified),
        "--no-plots",
    ]);
    assert!(
        table.contains(&format!("| {robot} / fit/identified.yaml |")),
        "{table}"
    );
    let tracking = (
        steady_error(&sim.join("results.md"), &format!("{robot}_validation")),
        steady_error(
            &sim_identified.join("results.md"),
            &format!("{robot}_identified_model"),
        ),
    );
    // The consistent fit as a robot file: the controller's model by its path.
    let physical_run = dir.join(format!("{robot}_physical_model.yaml"));
    std::fs::write(&physical_run, format!("{text}model: fit/physical.yaml\n")).unwrap();
    let sim_physical = dir.join("sim-physical");
    let table = projdyn(&[
        "simulate",
        path(&physical_run),
        "-o",
        path(&sim_physical),
        "--no-plots",
    ]);
    assert!(table.contains("fit/physical.yaml"), "{table}");
    let tracking_physical = steady_error(
        &sim_physical.join("results.md"),
        &format!("{robot}_physical_model"),
    );
    Outcome {
        determined,
        within_1,
        prediction_over_noise,
        tracking,
        tracking_physical,
    }
}

fn report(robot: &str, outcome: &Outcome) {
    eprintln!(
        "{robot}: {} base parameters determined to 1 %, {} of them within 1 %; prediction error over noise per joint {:.2?}",
        outcome.determined, outcome.within_1, outcome.prediction_over_noise
    );
    let (exact, identified) = outcome.tracking;
    let physical = outcome.tracking_physical;
    eprintln!("{robot}: steady tracking error {exact:.3e} rad with the file's model, {identified:.3e} with the identified one, {physical:.3e} with the consistent one");
    // What the fit leaves undetermined is what the trajectory hardly
    // excites: tracking it costs no more than a tenth more error.
    assert!(
        identified <= 1.1 * exact,
        "{robot}: the identified model tracks with {identified:e} against {exact:e}"
    );
    // The consistent model differs from the fit by a few of its
    // deviations at most: it tracks as well, within the same tenth.
    assert!(
        physical <= 1.1 * exact,
        "{robot}: the consistent model tracks with {physical:e} against {exact:e}"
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

/// Each base parameter's distance from `truth` in its own standard
/// deviations, for those the fit determines.
fn distances(identified: &Path, truth: &[f64]) -> Vec<f64> {
    let yaml: serde_yaml::Value =
        serde_yaml::from_str(&std::fs::read_to_string(identified).unwrap()).unwrap();
    let parameters = yaml["base_parameters"].as_sequence().unwrap();
    parameters
        .iter()
        .zip(truth)
        .filter_map(|(p, truth)| {
            let value = p["value"].as_f64().unwrap();
            let relative = p["relative_std_dev_percent"].as_f64()?;
            let std_dev = value.abs() * relative / 100.0;
            (std_dev.is_finite() && std_dev > 0.0).then(|| (value - truth).abs() / std_dev)
        })
        .collect()
}

#[ignore = "slow tier: cargo test --workspace -- --ignored"]
#[test]
fn the_pandas_coulomb_friction_is_identified_without_bias_away_from_reversals() {
    let dir =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/cli-scratch/round-trip-coulomb");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let scenarios = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/identification");
    for file in ["panda_coulomb.yaml", "panda_excitation.csv"] {
        std::fs::copy(scenarios.join(file), dir.join(file)).unwrap();
    }
    let sim = dir.join("sim");
    projdyn(&[
        "simulate",
        path(&dir.join("panda_coulomb.yaml")),
        "-o",
        path(&sim),
        "--no-plots",
    ]);
    // The truth: the robot file's parameters with the plant's friction.
    let names = Panda.base_parameter_names();
    let mut truth = Panda.base_parameters().to_vec();
    for (name, value) in names.iter().zip(truth.iter_mut()) {
        let joint = |prefix: &str| {
            name.strip_prefix(prefix)
                .and_then(|j| j.parse::<usize>().ok())
        };
        if let Some(j) = joint("Fv") {
            *value = if j <= 4 { 0.2 } else { 0.05 };
        } else if let Some(j) = joint("Fc") {
            *value = if j <= 4 { 0.5 } else { 0.1 };
        }
    }
    let series = sim.join("panda_coulomb").join("series.csv");
    let fit = |window: Option<&str>| {
        let out = dir.join(format!("fit-{}", window.unwrap_or("default")));
        let mut args = vec![
            "identify",
            "panda",
            path(&series),
            "-o",
            path(&out),
            "--torque-lag",
            "-0.0005",
        ];
        if let Some(w) = window {
            args.extend(["--reversal-window", w]);
        }
        let run = Command::new(env!("CARGO_BIN_EXE_projdyn"))
            .args(&args)
            .output()
            .unwrap();
        assert!(run.status.success());
        let within = |d: &Vec<f64>| d.iter().filter(|d| **d <= 3.0).count();
        let d = distances(&out.join("identified.yaml"), &truth);
        (
            within(&d),
            d.len(),
            String::from_utf8_lossy(&run.stderr).into_owned(),
        )
    };
    // By default, a first fit finds every joint's Coulomb friction and
    // leaves out its rows within 1 / cutoff (0.1 s) of its reversals (12-24 %
    // of them): honest deviations (on 2026-12-23, 69 of 69 within 3, the
    // worst 2.2) and a residual the noise explains.
    let (within, determined, stderr) = fit(None);
    eprintln!("default window: {within} of {determined} within 3 standard deviations of the truth");
    assert!(determined >= 60, "{determined}");
    assert!(within * 100 >= determined * 95, "{within} of {determined}");
    assert!(!stderr.contains("warning"), "{stderr}");
    // Every row kept but those where qd is zero: the sticking biases the
    // friction (23 of 69 within 3 on 2026-12-23), and the
    // residual is warned of.
    let (within, determined, stderr) = fit(Some("0"));
    eprintln!("no window: {within} of {determined}");
    assert!(within * 100 < determined * 60, "{within} of {determined}");
    assert!(stderr.contains("warning: joint 1:"), "{stderr}");
}
