//! `projdyn eval`: a function's values at the states of a CSV, for a bundled
//! robot (its compiled module) or a robot file compiled at run time: the
//! two agree, the layout is row-major, bad input is one line and exit 2.

// Helpers outside `#[test]` functions unwrap too: a failed set-up is a failed test.
#![allow(clippy::unwrap_used)]

use projdyn::RobotModel;
use projdyn_robots::panda::Panda;
use projdyn_tests::{scratch, workspace};
use std::io::Write;
use std::process::{Command, Output, Stdio};

fn eval(args: &[&str], stdin: &str) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_projdyn"))
        .current_dir(workspace())
        .arg("eval")
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let written = child.stdin.take().unwrap().write_all(stdin.as_bytes());
    // A command refused by its arguments exits before reading its input:
    // the pipe closes under the write, which is not the test's failure.
    if let Err(e) = written {
        assert_eq!(e.kind(), std::io::ErrorKind::BrokenPipe, "{e}");
    }
    child.wait_with_output().unwrap()
}

/// The output's rows, the header checked.
fn rows(output: &Output, count: usize) -> Vec<Vec<f64>> {
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let text = String::from_utf8_lossy(&output.stdout);
    let mut lines = text.lines();
    let header: Vec<String> = (1..=count).map(|k| format!("out{k}")).collect();
    assert_eq!(lines.next().unwrap(), header.join(","));
    lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect()
}

fn panda_states() -> (String, Vec<[f64; 7]>) {
    let states: Vec<[f64; 7]> = (0..5)
        .map(|s| std::array::from_fn(|j| 0.3 * (s as f64) - 0.1 * j as f64))
        .collect();
    let names: Vec<String> = (1..=7).map(|j| format!("q{j}")).collect();
    let mut csv = format!("{},note\n", names.join(","));
    for q in &states {
        let cells: Vec<String> = q.iter().map(f64::to_string).collect();
        csv.push_str(&format!("{},0\n", cells.join(",")));
    }
    (csv, states)
}

#[test]
fn a_bundled_robot_and_its_file_give_the_same_values() {
    let (csv, _) = panda_states();
    for function in ["gravity", "mass_matrix", "jacobian", "forward_kinematics"] {
        let bundled = eval(&["panda", "--function", function], &csv);
        let file = eval(&["robots/panda.yaml", "--function", function], &csv);
        assert!(
            bundled.status.success() && file.status.success(),
            "{function}"
        );
        let (a, b) = (
            String::from_utf8_lossy(&bundled.stdout),
            String::from_utf8_lossy(&file.stdout),
        );
        let (a, b) = (a.lines().collect::<Vec<_>>(), b.lines().collect::<Vec<_>>());
        assert_eq!(a.len(), 6, "{function}");
        for (x, y) in a.iter().zip(&b).skip(1) {
            for (x, y) in x.split(',').zip(y.split(',')) {
                let (x, y): (f64, f64) = (x.parse().unwrap(), y.parse().unwrap());
                assert!(
                    (x - y).abs() <= 1e-12 * x.abs().max(1.0),
                    "{function}: {x} against {y}"
                );
            }
        }
    }
}

#[test]
fn a_urdf_not_bundled_is_evaluated_with_no_rebuild_and_row_major() {
    // The Panda's URDF, read directly with its tip: the same robot as the
    // bundled DH table (armature and friction aside, which gravity and J
    // do not see).
    let (csv, states) = panda_states();
    let urdf = ["robots/panda.urdf", "--tip", "panda_link8"];
    let gravity = rows(
        &eval(&[&urdf[..], &["--function", "gravity"]].concat(), &csv),
        7,
    );
    let jacobian = rows(
        &eval(&[&urdf[..], &["--function", "jacobian"]].concat(), &csv),
        42,
    );
    for (s, q) in states.iter().enumerate() {
        let q = nalgebra::SVector::from(*q);
        let g = Panda.gravity(&q);
        let j = Panda.jacobian(&q);
        for i in 0..7 {
            assert!(
                (gravity[s][i] - g[i]).abs() < 1e-10,
                "state {s}: g{}",
                i + 1
            );
        }
        // Row-major: entry (r, c) of the 6 x 7 Jacobian is out(7 r + c + 1).
        for r in 0..6 {
            for c in 0..7 {
                assert!(
                    (jacobian[s][7 * r + c] - j[(r, c)]).abs() < 1e-10,
                    "state {s}: J({r}, {c})"
                );
            }
        }
    }
}

#[test]
fn bad_input_is_one_line_and_exit_2() {
    let cases: [(&[&str], &str, &str); 9] = [
        (&["panda", "--function", "gravity"], "q1,q2\n0,0\n", "error: <stdin>: has no column `q3`"),
        // The header's fault is told first, before a bad field below it.
        (&["planar_2r", "--function", "inverse_dynamics"], "q1,q2,qd1,qd2\n0,0,0,0\n0,x,0,0\n", "error: <stdin>: has no column `qdd1`"),
        (&["planar_2r", "--function", "gravity"], "q1,q2\n0.1,x\n", "error: <stdin>:2:5: `x` is not a number"),
        (&["planar_2r", "--function", "rnea"], "q1,q2\n0,0\n", "--function: `rnea` is not a function; the functions: forward_kinematics,"),
        (&["no_such_robot", "--function", "gravity"], "q1\n0\n", "error: no_such_robot: unknown robot; bundled robots:"),
        (&["tests/bad_robots/indefinite_inertia.yaml", "--function", "gravity"], "q1,q2\n0,0\n", "error: tests/bad_robots/indefinite_inertia.yaml: joint 2 (elbow): link.inertia: is not positive semi-definite"),
        (&["planar_2r", "--tip", "x", "--function", "gravity"], "q1,q2\n0,0\n", "error: planar_2r: --tip is for a .urdf file; a bundled robot has its tool"),
        // A column the function reads, named twice: which one is meant cannot be told.
        (&["planar_2r", "--function", "gravity"], "q1,q2,q1\n0,0,1\n", "error: <stdin>: names the column `q1` twice, fields 1 and 3"),
        (&["planar_2r", "--function", "gravity"], "", "error: <stdin>: is empty; its first line names the columns"),
    ];
    for (args, stdin, message) in cases {
        let output = eval(args, stdin);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.starts_with(message), "{args:?}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{args:?}: {stderr}");
        assert!(output.stdout.is_empty(), "{args:?}");
    }
}

/// A robot file that raises a warning (allowed, as in a build) gets its
/// values, with the warning said once on standard error.
#[test]
fn a_robot_files_warning_is_said_and_its_values_still_come() {
    let dir = scratch("eval-warning").unwrap();
    let planar = std::fs::read_to_string(workspace().join("robots/planar_2r.yaml")).unwrap();
    let lopsided = planar.replacen(
        "inertia: [0.001, m1*l1*l1/12, m1*l1*l1/12, 0, 0, 0]",
        "inertia: [1, 1, 3, 0, 0, 0]",
        1,
    );
    assert_ne!(lopsided, planar);
    let file = dir.join("lopsided.yaml");
    std::fs::write(&file, lopsided).unwrap();
    let output = eval(
        &[file.to_str().unwrap(), "--function", "gravity"],
        "q1,q2\n0.1,0.2\n",
    );
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.starts_with("warning: "), "{stderr}");
    assert!(
        stderr.contains("joint 1 (shoulder): link.inertia: breaks the triangle inequality"),
        "{stderr}"
    );
    assert_eq!(rows(&output, 2).len(), 1);
    let _ = std::fs::remove_dir_all(&dir);
}
