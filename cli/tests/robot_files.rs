//! A robot that is not bundled, named by its file on the command line,
//! with no rebuild of anything: the URDF-form Panda of the test fixtures
//! (its URDF beside the bundled DH table, armature and friction added) is
//! excited, its torques along the trajectory evaluated, its base
//! parameters identified back from them, and the identified model set to
//! drive the file's robot in a simulated scenario.

// Helpers outside `#[test]` functions unwrap too: a failed set-up is a failed test.
#![allow(clippy::unwrap_used)]

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

const ROBOT: &str = "tests/fixtures/panda_urdf.yaml";

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn projdyn(args: &[&str], stdin: Option<&str>) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_projdyn"))
        .current_dir(workspace())
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let input = child.stdin.take().unwrap();
    if let Some(text) = stdin {
        let mut input = input;
        input.write_all(text.as_bytes()).unwrap();
    }
    let output = child.wait_with_output().unwrap();
    assert!(
        output.status.success(),
        "projdyn {args:?}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    output
}

#[test]
fn a_robot_file_is_excited_evaluated_and_identified_with_no_rebuild() {
    let dir = workspace().join("target/cli-scratch/robot_files");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let trajectory = dir.join("excitation.csv");
    let trajectory_arg = trajectory.display().to_string();
    projdyn(
        &[
            "excite",
            ROBOT,
            "-o",
            &trajectory_arg,
            "--iterations",
            "300",
        ],
        None,
    );
    let states = std::fs::read_to_string(&trajectory).unwrap();
    let torques = projdyn(
        &["eval", ROBOT, "--function", "inverse_dynamics"],
        Some(&states),
    );
    let torques = String::from_utf8_lossy(&torques.stdout).to_string();
    // t, q, qd, qdd from the trajectory and tau from eval, row by row.
    let mut samples = String::new();
    for (k, (state, tau)) in states.lines().zip(torques.lines()).enumerate() {
        let tau = if k == 0 {
            (1..=7)
                .map(|j| format!("tau{j}"))
                .collect::<Vec<_>>()
                .join(",")
        } else {
            tau.to_string()
        };
        samples.push_str(&format!("{state},{tau}\n"));
    }
    let samples_file = dir.join("samples.csv");
    std::fs::write(&samples_file, samples).unwrap();
    let fit = dir.join("fit");
    projdyn(
        &[
            "identify",
            ROBOT,
            &samples_file.display().to_string(),
            "-o",
            &fit.display().to_string(),
        ],
        None,
    );
    // Exact qd, qdd and tau: every base parameter comes back as the file's,
    // to the trajectory's conditioning times rounding.
    let identified: serde_yaml::Value =
        serde_yaml::from_str(&std::fs::read_to_string(fit.join("identified.yaml")).unwrap())
            .unwrap();
    let values: Vec<f64> = identified["base_parameters"]
        .as_sequence()
        .unwrap()
        .iter()
        .map(|p| p["value"].as_f64().unwrap())
        .collect();
    let robot =
        projdyn_jit::Robot::load(&workspace().join(ROBOT), ROBOT, &Default::default()).unwrap();
    let truth = robot.base_parameters();
    assert_eq!(values.len(), truth.len());
    let scale = truth.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for ((value, truth), name) in values.iter().zip(truth).zip(robot.base_parameter_names()) {
        assert!(
            (value - truth).abs() < 1e-6 * scale,
            "{name}: identified {value}, file {truth}"
        );
    }
    // The identified model drives the robot file's plant along the
    // trajectory: a scenario naming both, simulated.
    let scenario = dir.join("track.yaml");
    std::fs::write(
        &scenario,
        format!(
            "robot: {}\nmodel: {{identified: fit/identified.yaml}}\ncontroller: {{law: joint_motion, kp: 400, kd: 40}}\nreference:\n  trajectory: {{file: excitation.csv, periodic: true}}\nduration: 2\nexpect: {{steady_error: 1e-4}}\n",
            workspace().join(ROBOT).display()
        ),
    )
    .unwrap();
    let sim = dir.join("sim");
    let run = projdyn(
        &[
            "simulate",
            &scenario.display().to_string(),
            "-o",
            &sim.display().to_string(),
            "--no-plots",
        ],
        None,
    );
    let table = String::from_utf8_lossy(&run.stdout);
    assert!(
        table.contains("panda_urdf.yaml / fit/identified.yaml | joint_motion |")
            && table.contains("| met |"),
        "{table}"
    );
    assert!(sim.join("track/series.csv").is_file());
}

#[test]
fn a_bad_robot_file_is_named_with_its_line_and_column() {
    let output = Command::new(env!("CARGO_BIN_EXE_projdyn"))
        .current_dir(workspace())
        .args(["excite", "tests/bad_robots/duplicate_field.yaml"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert_eq!(
        stderr.trim_end(),
        "error: tests/bad_robots/duplicate_field.yaml:15:5: joint 2 (elbow): duplicate field `a`"
    );
}
