//! The command-line interface: output, exit codes, atomic writes.

use std::path::PathBuf;
use std::process::Command;

fn cli() -> Command {
    Command::new(env!("CARGO_BIN_EXE_projdyn-codegen"))
}

/// An empty folder of this test's own under the system temporary folder.
#[cfg(test)]
fn scratch(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("projdyn-cli-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn robot(name: &str) -> PathBuf {
    let workspace = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    match name {
        // The URDF form's example lives with the test fixtures.
        "panda_urdf.yaml" => workspace.join("tests/fixtures").join(name),
        _ => workspace.join("robots").join(name),
    }
}

#[test]
fn check_prints_dof_convention_and_operation_counts() {
    let out = cli()
        .arg("check")
        .arg(robot("phantom_omni.yaml"))
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("dof: 3"), "{text}");
    assert!(text.contains("convention: modified"), "{text}");
    for function in [
        "forward_kinematics",
        "jacobian",
        "jacobian_dot_qd",
        "mass_matrix",
        "coriolis",
        "gravity",
        "inverse_dynamics",
    ] {
        assert!(
            text.lines()
                .any(|l| l.trim_start().starts_with(function) && l.contains(" mul")),
            "{function}: {text}"
        );
    }
}

#[test]
fn generate_writes_the_module_to_stdout_or_a_file() {
    let stdout = cli()
        .arg("generate")
        .arg(robot("planar_2r.yaml"))
        .output()
        .unwrap();
    assert!(stdout.status.success());
    let dir = scratch("generate");
    let file = dir.join("planar_2r.rs");
    let written = cli()
        .arg("generate")
        .arg(robot("planar_2r.yaml"))
        .arg("-o")
        .arg(&file)
        .output()
        .unwrap();
    assert!(written.status.success());
    assert_eq!(std::fs::read(&file).unwrap(), stdout.stdout);
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name() != "planar_2r.rs")
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_input_exits_with_code_two_and_one_line_on_stderr() {
    let bad =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../tests/bad_robots/negative_mass.yaml");
    let out = cli().arg("check").arg(&bad).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.starts_with("error: ") && err.contains("joint 2 (elbow): link.mass: is negative"),
        "{err}"
    );
    assert!(out.stdout.is_empty());
}

#[test]
fn a_failed_generate_leaves_an_existing_output_untouched() {
    let dir = scratch("keep");
    let file = dir.join("out.rs");
    std::fs::write(&file, "previous").unwrap();
    let bad =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../tests/bad_robots/yaml_syntax.yaml");
    let out = cli()
        .arg("generate")
        .arg(&bad)
        .arg("-o")
        .arg(&file)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "previous");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn usage_errors_exit_with_code_two_and_help_exits_zero() {
    assert_eq!(cli().output().unwrap().status.code(), Some(2));
    assert_eq!(
        cli()
            .arg("frobnicate")
            .arg("x.yaml")
            .output()
            .unwrap()
            .status
            .code(),
        Some(2)
    );
    let missing = cli()
        .arg("check")
        .arg("no/such/robot.yaml")
        .output()
        .unwrap();
    assert_eq!(missing.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&missing.stderr)
        .contains("no/such/robot.yaml: cannot read the file"));
    let help = cli().arg("--help").output().unwrap();
    assert!(help.status.success() && String::from_utf8_lossy(&help.stdout).contains("USAGE"));
}

#[test]
fn a_urdf_file_is_checked_and_generated_with_its_tip() {
    let out = cli()
        .arg("check")
        .arg(robot("panda.urdf"))
        .arg("--tip")
        .arg("panda_link8")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("robot: panda\n"), "{text}");
    assert!(text.contains("dof: 7"), "{text}");
    assert!(text.contains("convention: urdf"), "{text}");
    let generated = cli()
        .arg("generate")
        .arg(robot("panda_urdf.yaml"))
        .output()
        .unwrap();
    assert!(generated.status.success());
    let source = String::from_utf8_lossy(&generated.stdout);
    assert!(source.contains("pub struct PandaUrdf;"), "{source}");
    assert!(source.contains("pub fn friction("), "{source}");
    let bad = cli()
        .arg("check")
        .arg(robot("panda.urdf"))
        .arg("--tip")
        .arg("hand")
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    let message = String::from_utf8_lossy(&bad.stderr);
    assert!(
        message.contains("tip link `hand` not found; the leaf links are `panda_link8`"),
        "{message}"
    );
}

#[test]
fn a_closed_pipe_is_quiet_and_a_full_disk_is_an_error() {
    let mut child = cli()
        .arg("generate")
        .arg(robot("panda.yaml"))
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    if std::path::Path::new("/dev/full").exists() {
        let full = std::fs::File::create("/dev/full").unwrap();
        let out = cli()
            .arg("check")
            .arg(robot("panda.yaml"))
            .stdout(full)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(1));
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(
            stderr.contains("cannot write to standard output"),
            "{stderr}"
        );
        let device = cli()
            .arg("generate")
            .arg(robot("planar_2r.yaml"))
            .arg("-o")
            .arg("/dev/full")
            .output()
            .unwrap();
        assert_eq!(device.status.code(), Some(1));
        assert!(String::from_utf8_lossy(&device.stderr).contains("not a regular file"));
        assert!(!std::fs::metadata("/dev/full").unwrap().is_file());
    }
}

#[test]
fn check_takes_several_files_and_version_exits_zero() {
    let out = cli()
        .arg("check")
        .arg(robot("planar_2r.yaml"))
        .arg(robot("no_such.yaml"))
        .arg(robot("scara.yaml"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(stdout.lines().count(), 2, "{stdout}");
    assert!(
        stdout.contains("planar_2r.yaml: ok: planar_2r (2 DOF, standard)"),
        "{stdout}"
    );
    assert!(String::from_utf8_lossy(&out.stderr).contains("no_such.yaml: cannot read the file"));
    let version = cli().arg("--version").output().unwrap();
    assert_eq!(version.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&version.stdout).starts_with("projdyn-codegen "));
}

/// Two processes (two hash seeds, two allocators' worth of addresses) write
/// the same bytes: nothing in the output depends on iteration order or time.
#[test]
fn generation_is_byte_identical_across_processes() {
    for file in ["panda.yaml", "panda_urdf.yaml", "scara.yaml"] {
        let run = || {
            cli()
                .arg("generate")
                .arg(robot(file))
                .output()
                .unwrap()
                .stdout
        };
        let (first, second) = (run(), run());
        assert!(!first.is_empty());
        assert!(first == second, "{file}: two runs differ");
    }
}
