//! `projdyn simulate` end to end: files written, the table printed, exit
//! codes 0 (ran, bounds met), 1 (a bound missed) and 2 (bad input).

// Helpers outside `#[test]` functions unwrap too: a failed set-up is a failed test.
#![allow(clippy::unwrap_used)]

use projdyn_tests::{scratch, workspace};
use std::process::{Command, Output};

fn simulate(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_projdyn"))
        .current_dir(workspace())
        .arg("simulate")
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn a_scenario_writes_its_series_figures_and_table() {
    let out = scratch("one").unwrap();
    let out_arg = out.to_string_lossy().into_owned();
    let run = simulate(&[
        "scenarios/thesis/5_3b_task_hybrid_setpoint.yaml",
        "-o",
        &out_arg,
    ]);
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert_eq!(
        run.status.code(),
        Some(0),
        "{stdout}\n{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(
        stdout.contains("| 5_3b_task_hybrid_setpoint | phantom_omni | task_hybrid |"),
        "{stdout}"
    );
    let folder = out.join("5_3b_task_hybrid_setpoint");
    for file in [
        "series.csv",
        "joints.png",
        "velocities.png",
        "torques.png",
        "forces.png",
        "contact.png",
        "tool.png",
        "tool_velocity.png",
    ] {
        let size = std::fs::metadata(folder.join(file))
            .map(|m| m.len())
            .unwrap_or(0);
        assert!(size > 1000, "{file}: {size} bytes");
    }
    let results = std::fs::read_to_string(out.join("results.md")).unwrap();
    assert!(results.contains("5_3b_task_hybrid_setpoint"));
}

#[test]
fn a_missed_bound_exits_with_1() {
    let dir = scratch("missed").unwrap();
    let text =
        std::fs::read_to_string(workspace().join("scenarios/thesis/5_1_1a_joint_space.yaml"))
            .unwrap();
    let strict = text.replace(
        "expect: {steady_error: 1e-5}",
        "expect: {steady_error: 1e-15}",
    );
    assert_ne!(strict, text);
    let file = dir.join("strict.yaml");
    std::fs::write(&file, strict).unwrap();
    let run = simulate(&[
        &file.to_string_lossy(),
        "-o",
        &dir.to_string_lossy(),
        "--no-plots",
        "--duration",
        "2",
    ]);
    assert_eq!(run.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&run.stdout).contains("MISSED"));
}

#[test]
fn bad_input_exits_with_2_and_one_line_naming_the_file_and_field() {
    let dir = scratch("bad").unwrap();
    // The output folder is made before the runs; with nothing run, it goes again.
    let output = dir.join("new").join("out");
    let run = simulate(&[
        "tests/bad_scenarios/negative_gain.yaml",
        "-o",
        &output.to_string_lossy(),
    ]);
    assert_eq!(run.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(
        stderr.trim(),
        "error: tests/bad_scenarios/negative_gain.yaml: controller.kd: must be >= 0 (got -5)"
    );
    assert!(
        run.stdout.is_empty(),
        "{}",
        String::from_utf8_lossy(&run.stdout)
    );
    assert!(!dir.join("new").exists());
    assert!(dir.exists());
    for args in [&["--bogus"][..], &[][..], &["missing.yaml"][..]] {
        assert_eq!(simulate(args).status.code(), Some(2), "{args:?}");
    }
}

fn projdyn(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_projdyn"))
        .current_dir(workspace())
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn help_and_version_exit_zero() {
    for flag in ["--help", "-h"] {
        let run = projdyn(&[flag]);
        assert_eq!(run.status.code(), Some(0), "{flag}");
        assert!(String::from_utf8_lossy(&run.stdout).starts_with("usage: projdyn simulate"));
    }
    let version = projdyn(&["--version"]);
    assert_eq!(version.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&version.stdout).starts_with("projdyn 0."));
}

#[test]
fn a_closed_pipe_ends_the_run_quietly() {
    let dir = scratch("pipe").unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_projdyn"))
        .current_dir(workspace())
        .args([
            "simulate",
            "scenarios/thesis/5_3a_task_force.yaml",
            "--no-plots",
            "-o",
        ])
        .arg(&dir)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take()); // the reader goes away, as `| head -c1` does
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}

#[test]
fn an_output_that_is_a_file_or_unwritable_is_refused_before_any_run() {
    let dir = scratch("output-file").unwrap();
    let file = dir.join("afile");
    std::fs::write(&file, "x").unwrap();
    let run = simulate(&[
        "scenarios/thesis/5_3a_task_force.yaml",
        "-o",
        &file.to_string_lossy(),
    ]);
    assert_eq!(run.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        stderr.contains("the output (-o) is a file; it must be a folder"),
        "{stderr}"
    );
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "x");
}

#[test]
fn a_run_shorter_than_one_step_is_an_error_and_keeps_the_previous_results() {
    let dir = scratch("no-step").unwrap();
    let results = dir.join("results.md");
    std::fs::write(&results, "previous results\n").unwrap();
    let run = simulate(&[
        "scenarios/thesis/5_1_1b_joint_space_joint3_passive.yaml",
        "--duration",
        "1e-300",
        "-o",
        &dir.to_string_lossy(),
    ]);
    assert_eq!(run.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        stderr.contains("duration: the run (1e-300 s) is shorter than one step"),
        "{stderr}"
    );
    assert_eq!(
        std::fs::read_to_string(&results).unwrap(),
        "previous results\n"
    );
}

/// Ctrl-C during a run: the process exits 130 and leaves no temporary
/// (`.series.csv.*.tmp`) and no half-written series in the output folder.
#[cfg(unix)]
#[test]
fn an_interrupted_run_leaves_nothing_half_written() {
    let out = scratch("interrupted").unwrap();
    let scenario = out.join("long.yaml");
    std::fs::write(
        &scenario,
        "robot: phantom_omni\ncontroller: {law: joint_motion, kp: 15, kd: 10}\ninitial: {q: [0, 0.8, -0.5]}\nreference:\n  joints: [{amplitude: 0.1, omega: 1}, -0.8, 0.5]\nduration: 9000\noutput_dt: 0.001\nplant: {limits: false}\n",
    )
    .unwrap();
    let results = out.join("results");
    let mut child = Command::new(env!("CARGO_BIN_EXE_projdyn"))
        .arg("simulate")
        .arg(&scenario)
        .arg("-o")
        .arg(&results)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let folder = results.join("long");
    let temporaries = || -> Vec<String> {
        std::fs::read_dir(&folder)
            .map(|entries| {
                entries
                    .filter_map(|e| e.ok())
                    .map(|e| e.file_name().to_string_lossy().into_owned())
                    .filter(|n| n.ends_with(".tmp"))
                    .collect()
            })
            .unwrap_or_default()
    };
    // The series is being written once its temporary exists.
    let mut waited = 0;
    while temporaries().is_empty() && waited < 600 {
        std::thread::sleep(std::time::Duration::from_millis(50));
        waited += 1;
    }
    assert!(!temporaries().is_empty(), "the run never started writing");
    std::thread::sleep(std::time::Duration::from_millis(200));
    let killed = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130), "{status:?}");
    assert_eq!(temporaries(), Vec::<String>::new());
    assert!(!folder.join("series.csv").exists());
}

/// A scenario whose robot file raises a warning runs, and the warning is
/// said, naming the scenario and the robot file's joint and field; once
/// when the controller's model is the same file.
#[test]
fn a_robot_files_warning_is_said_before_its_scenario_runs() {
    let dir = scratch("robot-warning").unwrap();
    let planar = std::fs::read_to_string(workspace().join("robots/planar_2r.yaml")).unwrap();
    let lopsided = planar.replacen(
        "inertia: [0.001, m2*l2*l2/12, m2*l2*l2/12, 0, 0, 0]",
        "inertia: [0.1, 0.1, 0.3, 0, 0, 0]",
        1,
    );
    assert_ne!(lopsided, planar);
    std::fs::write(dir.join("lopsided.yaml"), lopsided).unwrap();
    let scenario = dir.join("hold.yaml");
    std::fs::write(
        &scenario,
        "robot: lopsided.yaml\ncontroller: {law: joint_motion, kp: 15, kd: 10}\ninitial: {q: [0.1, 0.1]}\nreference: {joints: [0.1, 0.1]}\nduration: 0.05\n",
    )
    .unwrap();
    let output = dir.join("out");
    let run = simulate(&[
        &scenario.to_string_lossy(),
        "--no-plots",
        "-o",
        &output.to_string_lossy(),
    ]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(0), "{stderr}");
    let warning = format!(
        "warning: {}: {}: joint 2 (elbow): link.inertia: breaks the triangle inequality",
        scenario.display(),
        dir.join("lopsided.yaml").display()
    );
    assert!(stderr.starts_with(&warning), "{stderr}");
    assert!(output.join("hold").join("series.csv").is_file());

    // The controller's model from the same file: the same line, said once.
    let own_model = dir.join("own_model.yaml");
    let text = std::fs::read_to_string(&scenario).unwrap();
    std::fs::write(&own_model, format!("model: lopsided.yaml\n{text}")).unwrap();
    let run = simulate(&[
        &own_model.to_string_lossy(),
        "--no-plots",
        "-o",
        &output.to_string_lossy(),
    ]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(0), "{stderr}");
    assert_eq!(stderr.matches("triangle inequality").count(), 1, "{stderr}");
    assert!(output.join("own_model").join("series.csv").is_file());
}
