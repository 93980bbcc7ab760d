//! `projdyn identify` end to end: a CSV of the Panda's positions and noisy
//! torques along a multi-sine (no velocities or accelerations: the command
//! estimates them) gives back its well-determined base parameters; bad
//! files exit 2 with one line naming the file, line and column.

// Helpers outside `#[test]` functions unwrap too: a failed set-up is a failed test.
#![allow(clippy::unwrap_used)]

use projdyn::parameters::LinearInParameters;
use projdyn::RobotModel;
use projdyn_robots::panda::Panda;
use std::fmt::Write;
use std::path::Path;
use std::process::{Command, Output};

use projdyn_tests::{multisine, scratch, Rng};

fn identify(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_projdyn"))
        .arg("identify")
        .args(args)
        .output()
        .unwrap()
}

/// 60 s at 200 Hz of a five-harmonic multi-sine (0.25 Hz) about a Panda
/// posture; torques with 0.02 N m of Gaussian noise; columns t, q, tau.
fn samples_csv() -> String {
    samples_csv_with(|_, _| [0.0; 7])
}

/// [`samples_csv`] with `unmodelled(q, qd)` added to the torques.
fn samples_csv_with(unmodelled: impl Fn(&[f64], &[f64]) -> [f64; 7]) -> String {
    samples_csv_of(&Panda, unmodelled)
}

/// [`samples_csv_with`], the torques those of `plant`.
fn samples_csv_of(
    plant: &impl RobotModel<7>,
    unmodelled: impl Fn(&[f64], &[f64]) -> [f64; 7],
) -> String {
    let q0 = [0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8];
    let mut rng = Rng::new(11);
    let states = multisine(q0, 1.2, &mut rng, 12_000, 200.0);
    let mut csv = String::from("t,q1,q2,q3,q4,q5,q6,q7,tau1,tau2,tau3,tau4,tau5,tau6,tau7\n");
    for (s, (q, qd, qdd)) in states.iter().enumerate() {
        let t = s as f64 / 200.0;
        let extra = unmodelled(q.as_slice(), qd.as_slice());
        let tau = plant.inverse_dynamics(q, qd, qdd) + nalgebra::SVector::from(extra);
        let _ = write!(csv, "{t}");
        for x in q.iter() {
            let _ = write!(csv, ",{x}");
        }
        for x in tau.iter() {
            let _ = write!(csv, ",{}", x + 0.02 * rng.gaussian());
        }
        csv.push('\n');
    }
    csv
}

#[test]
fn identify_fits_the_pandas_base_parameters_from_positions_and_torques() {
    let dir = scratch("identify").unwrap();
    let csv = dir.join("samples.csv");
    std::fs::write(&csv, samples_csv()).unwrap();
    let out = dir.join("out");
    let run = identify(&[
        "panda",
        csv.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--decimate",
        "2",
    ]);
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(stdout.contains("| ZZ1R |"), "{stdout}");
    let png = std::fs::read(out.join("prediction.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    let yaml: serde_yaml::Value =
        serde_yaml::from_str(&std::fs::read_to_string(out.join("identified.yaml")).unwrap())
            .unwrap();
    let parameters = yaml["base_parameters"].as_sequence().unwrap();
    assert_eq!(parameters.len(), Panda.base_parameter_names().len());
    let truth = Panda.base_parameters();
    let mut checked = 0;
    for (p, truth) in parameters.iter().zip(truth) {
        let (value, deviation) = (
            p["value"].as_f64().unwrap(),
            p["relative_std_dev_percent"]
                .as_f64()
                .unwrap_or(f64::INFINITY),
        );
        // Estimated qd and qdd add their own error to the noise: the best
        // determined ones within 2 %.
        if deviation < 0.2 {
            checked += 1;
            let error = 100.0 * (value - truth).abs() / truth.abs();
            assert!(
                error < 2.0,
                "{}: {value} against {truth} ({error:.2} %)",
                p["name"].as_str().unwrap()
            );
        }
    }
    assert!(
        checked >= 3,
        "only {checked} parameters determined to 0.2 %"
    );
    // The robot file's values beside the fit's, exactly, and how far the
    // fit lies from them in its own deviations; the table counts those within 3.
    let mut within = 0;
    for (p, truth) in parameters.iter().zip(truth) {
        assert_eq!(p["file_value"].as_f64().unwrap(), truth, "{p:?}");
        let (value, relative, off) = (
            p["value"].as_f64().unwrap(),
            p["relative_std_dev_percent"]
                .as_f64()
                .unwrap_or(f64::INFINITY),
            p["std_devs_from_file"].as_f64().unwrap(),
        );
        let std_dev = value.abs() * relative / 100.0;
        if std_dev.is_finite() && std_dev > 0.0 {
            assert!(
                (off - (value - truth) / std_dev).abs() < 1e-9 * off.abs().max(1.0),
                "{p:?}"
            );
            within += usize::from(off.abs() <= 3.0);
        } else {
            assert!(off.is_nan(), "{p:?}");
        }
    }
    assert!(
        stdout.contains(&format!("\n{within} of the ")),
        "{within} within 3 deviations: {stdout}"
    );
    assert!(
        stdout.contains("| parameter | file value | identified |"),
        "{stdout}"
    );
}

/// The identified.yaml and stderr of `identify panda` on `csv`.
fn identified(dir: &Path, csv: &str) -> (serde_yaml::Value, String) {
    let (yaml, stderr, _) = identified_with(dir, csv, &[]);
    (yaml, stderr)
}

/// [`identified`] with `extra` arguments, and its stdout: the samples in
/// `dir/samples.csv`, the output in `dir/out`.
fn identified_with(dir: &Path, csv: &str, extra: &[&str]) -> (serde_yaml::Value, String, String) {
    let file = dir.join("samples.csv");
    std::fs::write(&file, csv).unwrap();
    let out = dir.join("out");
    let mut args = vec!["panda", file.to_str().unwrap(), "-o", out.to_str().unwrap()];
    args.extend_from_slice(extra);
    let run = identify(&args);
    let stderr = String::from_utf8_lossy(&run.stderr).to_string();
    assert!(run.status.success(), "{stderr}");
    let yaml = std::fs::read_to_string(out.join("identified.yaml")).unwrap();
    let stdout = String::from_utf8_lossy(&run.stdout).to_string();
    (serde_yaml::from_str(&yaml).unwrap(), stderr, stdout)
}

#[test]
fn a_residual_the_noise_does_not_explain_is_warned_of_on_its_joint() {
    let dir = scratch("identify-noise").unwrap();
    // Noise alone: the residual is what the 0.02 N m of torque noise leaves
    // after the 10 Hz low-pass at 200 Hz (g_tau = 0.30 of it, about 6e-3).
    let (yaml, stderr) = identified(&dir, &samples_csv());
    assert!(!stderr.contains("warning"), "{stderr}");
    for joint in yaml["joints"].as_sequence().unwrap() {
        let (residual, expected) = (
            joint["residual_rms"].as_f64().unwrap(),
            joint["explained_by_noise"].as_f64().unwrap(),
        );
        assert!(
            (4e-3..9e-3).contains(&expected) && residual < 1.3 * expected,
            "{joint:?}"
        );
    }
    assert!(yaml["warnings"].is_null(), "{yaml:?}");
    // A cogging torque on joint 3 that no rigid-body model has: 0.1 N m at
    // 8 periods a radian, well inside the band the fit sees.
    let (yaml, stderr) = identified(
        &dir,
        &samples_csv_with(|q, _| [0.0, 0.0, 0.1 * (8.0 * q[2]).sin(), 0.0, 0.0, 0.0, 0.0]),
    );
    let warned: Vec<&str> = stderr
        .lines()
        .filter(|l| l.starts_with("warning: "))
        .collect();
    assert_eq!(warned.len(), 1, "{stderr}");
    assert!(
        warned[0].starts_with("warning: joint 3: the residual RMS"),
        "{stderr}"
    );
    assert_eq!(yaml["warnings"].as_sequence().unwrap().len(), 1, "{yaml:?}");
    let joint3 = &yaml["joints"][2];
    assert!(joint3["unexplained"].as_f64().unwrap() > 0.03, "{joint3:?}");
}

#[test]
fn a_payload_on_the_tool_is_identified_from_the_motion() {
    use nalgebra::{Matrix3, Vector3};
    use projdyn::payload::{Payload, WithPayload};
    // 1.5 kg, its centre 3 cm off the flange axis and 8 cm out, a box's inertia.
    let com = Vector3::new(0.03, -0.02, 0.08);
    let about_com = Matrix3::from_diagonal(&Vector3::new(4e-3, 5e-3, 2e-3));
    let payload = Payload::from_com(1.5, com, about_com);
    let plant = WithPayload::new(Panda, payload).unwrap();
    let dir = scratch("identify-payload").unwrap();
    let file = dir.join("samples.csv");
    std::fs::write(&file, samples_csv_of(&plant, |_, _| [0.0; 7])).unwrap();
    let out = dir.join("out");
    let run = identify(&[
        "panda",
        file.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--payload",
    ]);
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(stdout.contains("| Mp |"), "{stdout}");
    assert!(
        !out.join("identified.yaml").exists(),
        "only payload.yaml is written"
    );
    let yaml: serde_yaml::Value =
        serde_yaml::from_str(&std::fs::read_to_string(out.join("payload.yaml")).unwrap()).unwrap();
    let mass = yaml["mass"].as_f64().unwrap();
    assert!((mass - 1.5).abs() < 0.015, "mass {mass}");
    let found: Vec<f64> = (0..3).map(|i| yaml["com"][i].as_f64().unwrap()).collect();
    for (i, (f, c)) in found.iter().zip(com.iter()).enumerate() {
        assert!((f - c).abs() < 2e-3, "com[{i}] {f} against {c}");
    }
    // Each of the ten within 4 of its deviations of the truth (statistics
    // alone, 0.02 N m of noise; the inertias' deviations are the largest).
    let truth = [
        payload.inertia[(0, 0)],
        payload.inertia[(0, 1)],
        payload.inertia[(0, 2)],
        payload.inertia[(1, 1)],
        payload.inertia[(1, 2)],
        payload.inertia[(2, 2)],
        payload.first_moment.x,
        payload.first_moment.y,
        payload.first_moment.z,
        payload.mass,
    ];
    for (p, truth) in yaml["parameters"].as_sequence().unwrap().iter().zip(truth) {
        let (value, std_dev) = (p["value"].as_f64().unwrap(), p["std_dev"].as_f64().unwrap());
        assert!(
            (value - truth).abs() < 4.0 * std_dev,
            "{p:?} against {truth}"
        );
    }
    // Validation is for the base parameters' fit.
    let refused = identify(&[
        "panda",
        file.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--payload",
        "--validate",
        file.to_str().unwrap(),
    ]);
    assert_eq!(refused.status.code(), Some(2));
}

/// `--physical`: the consistent parameters nearest the fit, as a robot
/// file that the run-time loader and the generator read as they are. The
/// Panda's file has no friction, so the fit finds some below zero; the
/// written robot's bodies are rigid bodies, its friction is not negative,
/// it predicts the torques as well as the fit (to a few percent), and it
/// lies no further from the fit than the truth.
#[test]
fn a_physical_fit_is_written_as_a_robot_file_both_front_ends_read() {
    let dir = scratch("identify-physical").unwrap();
    let (yaml, _, stdout) = identified_with(&dir, &samples_csv(), &["--physical"]);
    let (csv, out) = (dir.join("samples.csv"), dir.join("out"));
    assert!(
        stdout.contains("physically consistent parameters"),
        "{stdout}"
    );
    let physical = &yaml["physical"];
    assert_eq!(physical["converged"].as_bool(), Some(true), "{physical:?}");
    let (chi, file_chi) = (
        physical["chi_squared"].as_f64().unwrap(),
        physical["file_chi_squared"].as_f64().unwrap(),
    );
    assert!(
        chi <= file_chi,
        "chi-squared {chi} against the truth's {file_chi}"
    );
    for joint in physical["joints"].as_sequence().unwrap() {
        let (fit, made) = (
            joint["residual_rms_fit"].as_f64().unwrap(),
            joint["residual_rms"].as_f64().unwrap(),
        );
        assert!(made <= 1.05 * fit, "{joint:?}");
    }
    let file = out.join("physical.yaml");
    let display = file.display().to_string();
    let loaded =
        projdyn_jit::Robot::load(&file, &display, &projdyn_jit::LoadOptions::default()).unwrap();
    assert!(loaded.warnings().is_empty(), "{:?}", loaded.warnings());
    assert_eq!(loaded.name(), "panda_physical");
    assert_eq!(
        projdyn_ident::physical::check_physical(loaded.standard_parameters()),
        Ok(())
    );
    // The loaded robot's base parameters: each within 3 of the fit's
    // deviations of the fit, and at least as many within 3 of the truth as
    // the fit's own (estimated qd and qdd bias a few of the fit's).
    let truth = Panda.base_parameters();
    let parameters = yaml["base_parameters"].as_sequence().unwrap();
    let (mut fit_within, mut within) = (0, 0);
    for ((p, value), truth) in parameters.iter().zip(loaded.base_parameters()).zip(truth) {
        let fitted = p["value"].as_f64().unwrap();
        let relative = p["relative_std_dev_percent"]
            .as_f64()
            .unwrap_or(f64::INFINITY);
        let sd = fitted.abs() * relative / 100.0;
        if !sd.is_finite() {
            continue;
        }
        assert!(
            (value - fitted).abs() <= 3.0 * sd + 1e-12,
            "{}: {value} against the fit's {fitted} (sd {sd:e})",
            p["name"].as_str().unwrap()
        );
        fit_within += usize::from((fitted - truth).abs() <= 3.0 * sd);
        within += usize::from((value - truth).abs() <= 3.0 * sd);
    }
    assert!(
        within >= fit_within,
        "{within} within 3 sd of the truth, the fit {fit_within}"
    );
    // The generator, strict: a warning (a triangle inequality broken) would fail.
    let strict = projdyn_codegen::Options {
        strict: true,
        tip: None,
    };
    let generated = projdyn_codegen::generate_file(&file, &display, &strict).unwrap();
    assert_eq!(generated.chain.name, "panda_physical");
    assert!(generated.source.contains("pub fn inverse_dynamics"));
    // A payload fit keeps the robot's parameters: nothing to make consistent.
    let both = identify(&["panda", csv.to_str().unwrap(), "--physical", "--payload"]);
    assert_eq!(both.status.code(), Some(2));
    assert_eq!(String::from_utf8_lossy(&both.stderr).lines().count(), 1);
}

#[test]
fn bad_samples_exit_2_with_one_line() {
    let dir = scratch("identify-bad").unwrap();
    for (name, text, expected) in [
        (
            "nan.csv",
            "t,q1,q2,q3,tau1,tau2,tau3\n0,0,0,0,0,0,0\n0.01,0,x,0,0,0,0\n",
            "nan.csv:3:8: `x` is not a number",
        ),
        (
            "short.csv",
            "t,q1,q2,q3,tau1,tau2,tau3\n0,0,0,0,0,0\n",
            "nan.csv",
        ),
        (
            "missing.csv",
            "t,q1,q2,tau1,tau2,tau3\n0,0,0,0,0,0\n",
            "has no column `q3`",
        ),
        ("empty.csv", "", "is empty"),
        (
            "huge_qd.csv",
            &with_sample(2, "1e160", "0.5"),
            "at t = 0.02 s, sample 2: qd of joint 1 is 1e160, past 1e100",
        ),
        (
            "overflowing_regressor.csv",
            &with_sample(2, "1e90", "0.5"),
            "at t = 0.02 s, sample 2: its regressor reaches 5.833e179 (row of joint 2), past 1e150",
        ),
        (
            "huge_torque.csv",
            &with_sample(3, "0.1", "1e300"),
            "at t = 0.03 s, sample 3: tau of joint 1 is 1e300, past 1e100",
        ),
        (
            "shuffled.csv",
            &with_sample(3, "0.1", "0.5").replace("\n0.03,", "\n0.005,"),
            "sample 4 at 0.005 s does not come after sample 3 at 0.02 s",
        ),
        (
            "filtered_away.csv",
            &(0..60).fold(String::from("t,q1,q2,q3,tau1,tau2,tau3\n"), |text, i| {
                let t = f64::from(i) * 0.01;
                text + &format!("{t},{},{},{},0.1,0.2,0.3\n", t.sin(), 0.5 * t.cos(), 0.2 * t)
            }),
            "0 samples are too few: 27 at least for 25 base parameters (0 of the file's 60 rows are kept: the low-pass filter's settling",
        ),
        (
            "four_joints.csv",
            "t,q1,q2,q3,q4,tau1,tau2,tau3,tau4\n0,0,0,0,0,0,0,0,0\n",
            "q4: the robot has 3 joints, and the file has a column `q4`",
        ),
    ] {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        let run = identify(&[
            "phantom_omni",
            path.to_str().unwrap(),
            "-o",
            dir.join("out").to_str().unwrap(),
        ]);
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(2), "{name}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{name}: {stderr}");
        if name != "short.csv" {
            assert!(stderr.contains(expected), "{name}: {stderr}");
        } else {
            assert!(
                stderr.contains("short.csv:2:1: has 6 fields; the header names 7"),
                "{stderr}"
            );
        }
    }
    // A number past 1e6 prints in exponent form, not as 301 digits.
    let cutoff = identify(&[
        "phantom_omni",
        dir.join("filtered_away.csv").to_str().unwrap(),
        "-o",
        dir.join("out").to_str().unwrap(),
        "--cutoff",
        "1e300",
    ]);
    let stderr = String::from_utf8_lossy(&cutoff.stderr);
    assert!(
        stderr.contains(
            "--cutoff 1e300 Hz must lie between 0 and half the sampling rate (50.0000 Hz)"
        ),
        "{stderr}"
    );
    // Bad input leaves no output folder behind.
    assert!(!dir.join("out").exists());
    let unknown = identify(&[
        "no_such_robot",
        dir.join("nan.csv").to_str().unwrap(),
        "-o",
        dir.join("out").to_str().unwrap(),
    ]);
    assert_eq!(unknown.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&unknown.stderr).contains("unknown robot; bundled robots:"));
}

/// 40 PHANTOM samples 10 ms apart with qd and qdd given, sample `at`
/// (0-based) with qd1 and tau1 as given.
fn with_sample(at: usize, qd1: &str, tau1: &str) -> String {
    let mut text = String::from("t,q1,q2,q3,qd1,qd2,qd3,qdd1,qdd2,qdd3,tau1,tau2,tau3\n");
    for s in 0..40 {
        let x = s as f64 * 0.01;
        let (qd, tau) = if s == at {
            (qd1.to_string(), tau1.to_string())
        } else {
            ((x.cos()).to_string(), "0.5".to_string())
        };
        text.push_str(&format!(
            "{},{},{},{},{qd},0.2,0.3,{},0.1,0.2,{tau},0.01,0.02\n",
            s as f64 / 100.0,
            x.sin(),
            -0.5 + x,
            0.3 * x,
            -(x.sin())
        ));
    }
    text
}

fn excite(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_projdyn"))
        .arg("excite")
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn excite_writes_one_period_within_the_limits_and_refuses_bad_input() {
    let dir = scratch("excite").unwrap();
    let path = dir.join("phantom.csv");
    let run = excite(&[
        "phantom_omni",
        "-o",
        path.to_str().unwrap(),
        "--iterations",
        "200",
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(String::from_utf8_lossy(&run.stdout)
        .contains("condition number of the base observation matrix"));
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t,q1,q2,q3,qd1,qd2,qd3,qdd1,qdd2,qdd3"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 1001, "10 s at 100 Hz, both ends");
    let limits = projdyn_robots::phantom_omni::POSITION_LIMITS;
    for row in &rows {
        for j in 0..3 {
            assert!(
                row[1 + j] >= limits[j].0 && row[1 + j] <= limits[j].1,
                "joint {} at {}",
                j + 1,
                row[1 + j]
            );
        }
    }
    for (args, expected) in [
        (vec!["no_such_robot"], "unknown robot; bundled robots:"),
        (
            vec!["panda", "--harmonics", "0"],
            "--harmonics must be a whole number from 1 to 20 (got 0)",
        ),
        (
            vec!["panda", "--frequency", "fast"],
            "--frequency must be a number of Hz from 0.01 to 2 (a period of 0.5 s to 100 s) (got fast)",
        ),
        // A period that is not finite (it never ended), or a file of
        // billions of rows, or one row.
        (
            vec!["phantom_omni", "--frequency", "5e-324"],
            "--frequency must be a number of Hz from 0.01 to 2",
        ),
        (
            vec!["phantom_omni", "--frequency", "1e-5"],
            "--frequency must be a number of Hz from 0.01 to 2",
        ),
        (
            vec!["phantom_omni", "--frequency", "1e3"],
            "--frequency must be a number of Hz from 0.01 to 2",
        ),
        (
            vec!["phantom_omni", "--frequency", "2", "--harmonics", "6"],
            "need 1 to 5 harmonics at 2 Hz, the highest at most 10 Hz (got 6)",
        ),
        (
            vec!["phantom_omni", "-o", "a.csv", "-o", "b.csv"],
            "-o is given twice",
        ),
        (
            vec!["panda", "--links", "3"],
            "--links bounds link origins by the box: give --box or --above too",
        ),
        (
            vec!["panda", "--above", "0.2", "--links", "0,3"],
            "--links takes `all` or link numbers from 1, comma separated (got `0,3`)",
        ),
        (
            vec!["panda", "--above", "0.2", "--links", "8"],
            "panda: --links: link 8 is not one of the robot's links 1 to 7",
        ),
        (
            vec!["phantom_omni", "--tip", "link3"],
            "phantom_omni: --tip is for a .urdf file; a bundled robot has its tool",
        ),
        (
            vec!["robots/puma560.yaml", "--tip", "link3"],
            "robots/puma560.yaml: --tip is for a .urdf file; robot YAML names its own tip",
        ),
        (
            vec!["phantom_omni", "-o", "target/cli-scratch/newdir/"],
            "the output (-o) is a folder; give the trajectory's file (e.g. target/cli-scratch/newdir/excitation.csv)",
        ),
        // One harmonic cannot excite the PHANTOM's every base parameter.
        (
            vec!["phantom_omni", "--harmonics", "1", "--iterations", "20"],
            "leaves base parameters unexcited",
        ),
    ] {
        let run = excite(&args);
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(expected), "{args:?}: {stderr}");
    }
}

#[test]
fn an_excitation_keeps_the_tool_above_a_table_and_says_what_it_costs() {
    let dir = scratch("excite-above").unwrap();
    let path = dir.join("panda.csv");
    let run = excite(&[
        "panda",
        "-o",
        path.to_str().unwrap(),
        "--above",
        "0.3",
        "--iterations",
        "300",
    ]);
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(
        stdout.contains("without it the condition number is"),
        "{stdout}"
    );
    // Every written row (100 Hz, finer than the search's 40 Hz check) keeps
    // the tool's origin above 0.3 m, to the millimetre between the checks.
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lowest = f64::INFINITY;
    for line in text.lines().skip(1) {
        let values: Vec<f64> = line.split(',').map(|v| v.parse().unwrap()).collect();
        let q = nalgebra::SVector::<f64, 7>::from_fn(|j, _| values[1 + j]);
        lowest = lowest.min(Panda.forward_kinematics(&q)[(2, 3)]);
    }
    assert!(lowest > 0.299, "the tool reaches z = {lowest}");
    // A box the arm's middle posture is not in is refused, naming the tool's place.
    let run = excite(&[
        "panda",
        "-o",
        path.to_str().unwrap(),
        "--box",
        "2,2,2,3,3,3",
    ]);
    assert_eq!(run.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(stderr.contains("outside the box"), "{stderr}");
    for bad in ["1,0,0,0,1,1", "0,0,0,1,1", "0,0,0,1,1,x"] {
        let run = excite(&["panda", "-o", path.to_str().unwrap(), "--box", bad]);
        assert_eq!(run.status.code(), Some(2), "{bad}");
        assert!(
            String::from_utf8_lossy(&run.stderr).contains("--box takes"),
            "{bad}"
        );
    }
}

/// `--links`: the origins of the links asked for keep inside the box too,
/// as the numeric reference's forward kinematics of the chain up to each
/// link (its tool the link's frame) finds them on every written row. The
/// box is the half space in front of the Panda (x >= -0.01 m) above 0.2 m:
/// bounding the tool alone, the elbow's origin (link 4) swings to x =
/// -0.22 m.
#[test]
fn an_excitation_keeps_the_links_asked_for_inside_the_box() {
    let dir = scratch("excite-links").unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let chain =
        projdyn_codegen::parse::load_chain(&root.join("robots/panda.yaml"), "panda.yaml", None)
            .unwrap()
            .chain;
    let up_to = |k: usize| {
        let mut c = chain.clone();
        c.bodies.truncate(k);
        c.tool = projdyn_codegen::chain::Placement::IDENTITY;
        c
    };
    let chains: Vec<_> = (3..=4).map(up_to).collect();
    // The least x of links 3 and 4 over the rows of `csv`.
    let least_x = |csv: &Path| {
        let text = std::fs::read_to_string(csv).unwrap();
        let mut least = f64::INFINITY;
        for line in text.lines().skip(1) {
            let row: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
            for c in &chains {
                let q = nalgebra::DVector::from_column_slice(&row[1..=c.dof()]);
                least = least.min(projdyn_codegen::reference::forward_kinematics(c, &q)[(0, 3)]);
            }
        }
        least
    };
    let run = |name: &str, links: &[&str]| {
        let path = dir.join(name);
        let mut args = vec![
            "panda",
            "--box",
            "-0.01,-1,0.2,1,1,1.5",
            "--iterations",
            "150",
            "-o",
        ];
        args.push(path.to_str().unwrap());
        args.extend_from_slice(links);
        let run = excite(&args);
        assert!(
            run.status.success(),
            "{}",
            String::from_utf8_lossy(&run.stderr)
        );
        (
            least_x(&path),
            String::from_utf8_lossy(&run.stdout).into_owned(),
        )
    };
    let (free, _) = run("tool.csv", &[]);
    assert!(
        free < -0.05,
        "the tool's bound alone keeps the elbow at x >= {free}: the test shows nothing"
    );
    let (bounded, stdout) = run("links.csv", &["--links", "3,4"]);
    assert!(
        stdout.contains("the tool (and the origins of links 3, 4) stays inside the box"),
        "{stdout}"
    );
    // The search checks a grid of 400 points a period; the written 100 Hz
    // rows lie between them, within a millimetre.
    assert!(bounded >= -0.011, "a link origin at x = {bounded}");
}
