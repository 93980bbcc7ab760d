//! A scenario's robots from files: `robot:` a robot file (compiled in
//! memory when the run starts) drives the run its bundled robot does;
//! `model:` gives the controller a model of its own, another file or the
//! plant's file with identified base parameters, and the plant stays the
//! scenario's robot.

use projdyn::parameters::LinearInParameters;
use projdyn_robots::phantom_omni::PhantomOmni;
use projdyn_scenario::{format, run, Recording, Summary};
use projdyn_tests::workspace;
use std::path::{Path, PathBuf};

/// A fresh folder under target/ for one test's files.
fn scratch(name: &str) -> PathBuf {
    let dir = workspace().join("target/scenario-models").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A bundled robot's file, as an absolute path a scenario anywhere can name.
fn robot_file(name: &str) -> String {
    workspace().join("robots").join(name).display().to_string()
}

/// The committed scenario `file` with its `robot:` line replaced by
/// `robot` and a `model:` line added, written into `dir` and loaded; runs
/// of `duration` s where one is given (the steady window its last half).
fn variant(
    dir: &Path,
    file: &str,
    robot: Option<&str>,
    model: Option<&str>,
    duration: Option<f64>,
) -> format::Scenario {
    let text = std::fs::read_to_string(workspace().join("scenarios").join(file)).unwrap();
    let mut lines: Vec<String> = text
        .lines()
        .map(|line| match robot {
            Some(robot) if line.starts_with("robot:") => format!("robot: {robot}"),
            _ => line.to_string(),
        })
        .collect();
    if let Some(model) = model {
        lines.push(format!("model: {model}"));
    }
    let stem = Path::new(file).file_stem().unwrap().to_string_lossy();
    let count = std::fs::read_dir(dir).unwrap().count();
    let path = dir.join(format!("{stem}_{count}.yaml"));
    std::fs::write(&path, lines.join("\n") + "\n").unwrap();
    let mut scenario =
        format::load(&path, &path.display().to_string()).unwrap_or_else(|e| panic!("{e}"));
    if let Some(duration) = duration {
        scenario.duration = duration;
        scenario.settle = duration / 2.0;
    }
    scenario
}

fn run(scenario: &format::Scenario) -> Recording {
    let recording = run::run(scenario, &mut |_| {}).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(recording.failure, None, "{}", scenario.name);
    recording
}

/// Every figure of a run (per axis and per force: max on reference, steady
/// max and mean, last; the peak torque) and its final state.
fn figures(recording: &Recording) -> Vec<f64> {
    let f = &recording.figures;
    let mut out: Vec<f64> = f
        .axes
        .iter()
        .chain(&f.forces)
        .flat_map(|a| {
            [
                a.max_on_reference.unwrap_or(0.0),
                a.steady_max,
                a.steady_mean(),
                a.last,
            ]
        })
        .collect();
    out.push(f.peak_torque);
    let last = recording.samples.last().unwrap();
    out.extend(last.q.iter().chain(&last.qd).chain(&last.tau));
    out
}

/// Two runs' figures agree to `relative` (errors at the rounding level,
/// under 1e-9, compare as equal: they are the two codes' last bits).
fn assert_agree(what: &str, a: &Recording, b: &Recording, relative: f64) {
    let (x, y) = (figures(a), figures(b));
    assert_eq!(x.len(), y.len(), "{what}");
    for (i, (x, y)) in x.iter().zip(&y).enumerate() {
        let scale = x.abs().max(y.abs());
        assert!(
            (x - y).abs() <= relative * scale + 1e-9,
            "{what}: figure {i} is {x:e} against {y:e}"
        );
    }
}

/// The file of a bundled robot, compiled at run time, is the robot the
/// generated code is: the same run to 1e-7 on a constrained joint law, a
/// hybrid force law and the Panda pressing on a table.
#[test]
fn a_robot_file_drives_the_run_its_bundled_robot_does() {
    let dir = scratch("robot-file");
    for (file, robot) in [
        ("thesis/5_1_1a_joint_space.yaml", "phantom_omni.yaml"),
        ("thesis/5_3b_task_hybrid_setpoint.yaml", "phantom_omni.yaml"),
        ("arms/panda_plane_force.yaml", "panda.yaml"),
    ] {
        let bundled = run(&variant(&dir, file, None, None, Some(1.0)));
        let path = robot_file(robot);
        let from_file = variant(&dir, file, Some(&path), None, Some(1.0));
        assert!(matches!(from_file.robot, format::RobotSource::File { .. }));
        let loaded = run(&from_file);
        assert_agree(file, &bundled, &loaded, 1e-7);
        let table = projdyn_scenario::report::table(&[Summary::of(&loaded)]);
        assert!(table.contains(&format!(" | {path} | ")), "{table}");
    }
}

/// A URDF no module was generated from (its tip named) is a plant: the
/// Panda's URDF reaches the free pose task's bounds in its full run.
#[test]
fn a_urdf_plant_meets_the_scenarios_bounds() {
    let dir = scratch("urdf");
    let urdf = format!("{{file: {}, tip: panda_link8}}", robot_file("panda.urdf"));
    let scenario = variant(&dir, "arms/panda_free_pose.yaml", Some(&urdf), None, None);
    let recording = run(&scenario);
    let summary = Summary::of(&recording);
    assert_eq!(summary.bounds_met, Some(true), "{summary:?}");
}

/// The plant's own file as the controller's model, or its own base
/// parameters as an identified model, change nothing: the runs agree with
/// the plain one. Another robot's parameters do change the run.
#[test]
fn a_model_equal_to_the_plant_changes_nothing_and_a_wrong_one_shows() {
    let dir = scratch("model");
    let file = "thesis/5_1_1a_joint_space.yaml";
    let exact = run(&variant(&dir, file, None, None, None));
    let same_file = run(&variant(
        &dir,
        file,
        None,
        Some(&robot_file("phantom_omni.yaml")),
        None,
    ));
    assert_agree("model: the plant's file", &exact, &same_file, 1e-7);

    // identified.yaml as `projdyn identify` writes it, with the plant's own values.
    let mut yaml = String::from("robot: phantom_omni\nbase_parameters:\n");
    for (name, value) in PhantomOmni
        .base_parameter_names()
        .iter()
        .zip(PhantomOmni.base_parameters())
    {
        yaml.push_str(&format!(
            "  - {{ name: {name}, value: {value:e}, relative_std_dev_percent: 0.1 }}\n"
        ));
    }
    std::fs::write(dir.join("identified.yaml"), &yaml).unwrap();
    let identified = variant(
        &dir,
        file,
        None,
        Some("{identified: identified.yaml}"),
        None,
    );
    let identified_run = run(&identified);
    assert_agree(
        "model: identified, the plant's values",
        &exact,
        &identified_run,
        1e-7,
    );
    let table = projdyn_scenario::report::table(&[Summary::of(&identified_run)]);
    assert!(
        table.contains(" | phantom_omni / identified.yaml | "),
        "{table}"
    );

    // Links 2 and 3 believed 40 % heavier and 30 % lighter: gravity
    // compensation is wrong and the steady error grows by orders.
    let text = std::fs::read_to_string(robot_file("phantom_omni.yaml")).unwrap();
    let wrong = text
        .replace("m2: 0.05", "m2: 0.07")
        .replace("m3: 0.05", "m3: 0.035");
    assert_ne!(wrong, text);
    std::fs::write(dir.join("heavier.yaml"), wrong).unwrap();
    let mismatched = run(&variant(&dir, file, None, Some("heavier.yaml"), None));
    let steady = |r: &Recording| {
        r.figures
            .axes
            .iter()
            .map(|a| a.steady_max)
            .fold(0.0, f64::max)
    };
    eprintln!(
        "steady error: exact model {:e}, heavier model {:e}",
        steady(&exact),
        steady(&mismatched)
    );
    assert!(
        steady(&mismatched) > 10.0 * steady(&exact),
        "{:e} against {:e}",
        steady(&mismatched),
        steady(&exact)
    );
    let table = projdyn_scenario::report::table(&[Summary::of(&mismatched)]);
    assert!(
        table.contains(" | phantom_omni / heavier.yaml | "),
        "{table}"
    );
}

/// `model: {scale: ...}` is the plant's own file with its parameters
/// scaled: factors of 1 give the plant's own run; a 10 % heavier model
/// (the PHANTOM's gravity compensation off by as much) shows in the steady
/// error and in the table, which names the scaling; per-joint factors are
/// read per joint.
#[test]
fn a_scaled_model_is_the_plant_with_a_known_error() {
    let dir = scratch("scaled");
    let file = "thesis/5_1_1a_joint_space.yaml";
    let exact = run(&variant(&dir, file, None, None, None));
    let ones = variant(
        &dir,
        file,
        None,
        Some("{scale: {mass: 1, inertia: 1, friction: 1, armature: 1}}"),
        None,
    );
    assert!(matches!(ones.model, format::ModelSource::Scaled { .. }));
    assert_agree("model: scaled by 1", &exact, &run(&ones), 1e-7);

    let heavier = run(&variant(
        &dir,
        file,
        None,
        Some("{scale: {mass: 1.1, inertia: 0.9}}"),
        None,
    ));
    let steady = |r: &Recording| Summary::of(r).steady_position_error;
    assert!(
        steady(&heavier) > 100.0 * steady(&exact),
        "{:e} vs {:e}",
        steady(&heavier),
        steady(&exact)
    );
    let table = projdyn_scenario::report::table(&[Summary::of(&heavier)]);
    assert!(
        table.contains(" | phantom_omni / scaled (mass 1.1, inertia 0.9) | "),
        "{table}"
    );

    // Only joint 3's link heavier: joint 3 is the one that sags.
    let third = variant(&dir, file, None, Some("{scale: {mass: [1, 1, 1.5]}}"), None);
    let format::ModelSource::Scaled { scale, label } = &third.model else {
        panic!("{:?}", third.model)
    };
    assert_eq!(scale.mass, vec![1.0, 1.0, 1.5]);
    assert_eq!(label, "scaled (mass per joint)");
}
