//! `projdyn simulate` end to end: files written, the table printed, exit
//! codes 0 (ran, bounds met), 1 (a bound missed) and 2 (bad input).

// Helpers outside `#[test]` functions unwrap too: a failed set-up is a failed test.
#![allow(clippy::unwrap_used)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default()
}

/// A fresh scratch folder under the target directory.
fn scratch(name: &str) -> PathBuf {
    let dir = workspace().join("target").join("cli-scratch").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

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
    let out = scratch("one");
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
        stdout.contains("| 5_3b_task_hybrid_setpoint | task_hybrid |"),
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
    let dir = scratch("missed");
    let text =
        std::fs::read_to_string(workspace().join("scenarios/thesis/5_1_1a_joint_space.yaml"))
            .unwrap();
    let strict = text.replace(
        "expect: {position_error: 1e-5}",
        "expect: {position_error: 1e-15}",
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
    let dir = scratch("bad");
    let run = simulate(&[
        "tests/bad_scenarios/negative_gain.yaml",
        "-o",
        &dir.to_string_lossy(),
    ]);
    assert_eq!(run.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(
        stderr.trim(),
        "error: tests/bad_scenarios/negative_gain.yaml: controller.kd: must be >= 0 (got -5)"
    );
    for args in [&["--bogus"][..], &[][..], &["missing.yaml"][..]] {
        assert_eq!(simulate(args).status.code(), Some(2), "{args:?}");
    }
}
