//! The thesis scenario set: every file runs to completion within its stated
//! bounds; the CSV and PNG figures are written and well formed; bad scenario
//! files get one clear message each.

use projdyn_scenario::sample::Sample;
use projdyn_scenario::{format, plot, run, Recording, Summary};
use projdyn_tests::workspace;
use std::path::{Path, PathBuf};

fn yaml_files(folder: &str) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(workspace().join(folder))
        .map(|entries| {
            entries
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
                .collect()
        })
        .unwrap_or_default();
    files.sort();
    files
}

fn load(path: &std::path::Path) -> format::Scenario {
    let display = path
        .strip_prefix(workspace())
        .unwrap_or(path)
        .display()
        .to_string();
    format::load(path, &display).unwrap()
}

/// Runs every scenario of `folder` to its end within its bounds, and checks
/// docs/thesis.md shows the table the runner prints for them.
fn every_scenario_runs_and_meets_its_bounds(folder: &str, at_least: usize) {
    let files = yaml_files(folder);
    assert!(files.len() >= at_least, "{folder}: {files:?}");
    let mut summaries = vec![];
    for file in &files {
        let scenario = load(file);
        let recording = run::run(&scenario, &mut |_| {}).unwrap_or_else(|e| panic!("{e}"));
        // Refused before the start, as the file says (docs/control.md §5.5): no step.
        assert_eq!(
            recording.refusal.is_some(),
            scenario.expect_refused,
            "{}: {:?}",
            scenario.name,
            recording.refusal
        );
        if recording.refusal.is_some() {
            assert_eq!(recording.steps, 0);
            assert!(recording.samples.is_empty());
            summaries.push(Summary::of(&recording));
            continue;
        }
        let steps = (scenario.duration / scenario.dt).round() as usize;
        assert_eq!(recording.failure, None, "{}", scenario.name);
        assert_eq!(recording.steps, steps);
        assert_eq!(recording.samples.len(), steps.div_ceil(recording.stride));
        assert_eq!(
            recording.figures.peak_passive_torque, 0.0,
            "{}: a passive joint got torque",
            scenario.name
        );
        let summary = Summary::of(&recording);
        assert_eq!(
            summary.bounds_met,
            Some(true),
            "{}: {summary:?}",
            scenario.name
        );
        summaries.push(summary);
    }
    // Every number the thesis gives relates to ours as its file says.
    for summary in &summaries {
        for c in &summary.compared {
            assert!(c.holds, "{}: {c:?}", summary.name);
        }
    }
    // docs/thesis.md shows these very tables; a change to a scenario or a law must update them.
    let readme = std::fs::read_to_string(workspace().join("docs/thesis.md")).unwrap();
    let table = projdyn_scenario::report::table(&summaries);
    assert!(
        readme.contains(&table),
        "docs/thesis.md's results table for {folder} is stale; the runner now prints:\n{table}"
    );
    let compared = projdyn_scenario::report::comparison_table(&summaries);
    assert!(
        readme.contains(&compared),
        "docs/thesis.md's comparison with the thesis for {folder} is stale; the runner now prints:\n{compared}"
    );
}

/// Every scenario of `folder` with its plant compiled at run time from the
/// bundled robot's file (`robot:` as a path) prints the table
/// docs/thesis.md shows for the bundled robots: the same cells, where a
/// number may differ only in the last printed digit or below 1e-9 (the
/// rounding level, where the two codes' last bits show).
fn every_scenario_from_its_robot_file_gives_the_bundled_table(folder: &str) {
    let mut summaries = vec![];
    let mut relabel = vec![];
    for file in yaml_files(folder) {
        let mut scenario = load(&file);
        // A robot given as a file already runs compiled from it.
        let format::RobotSource::Bundled(name) = scenario.robot.clone() else {
            let recording = run::run(&scenario, &mut |_| {}).unwrap_or_else(|e| panic!("{e}"));
            summaries.push(Summary::of(&recording));
            continue;
        };
        let (_, path) = projdyn_robots::ROBOT_FILES
            .iter()
            .find(|(n, _)| *n == name)
            .unwrap();
        let display = format!("robots/{name}.yaml");
        relabel.push((format!(" | {display} "), format!(" | {name} ")));
        let chain = projdyn_codegen::parse::load_chain(Path::new(path), &display, None)
            .unwrap()
            .chain;
        scenario.robot = format::RobotSource::File {
            display,
            chain: std::sync::Arc::new(chain),
            warnings: vec![],
        };
        let recording = run::run(&scenario, &mut |_| {}).unwrap_or_else(|e| panic!("{e}"));
        summaries.push(Summary::of(&recording));
    }
    let mut table = projdyn_scenario::report::table(&summaries);
    for (from, to) in &relabel {
        table = table.replace(from, to);
    }
    let readme = std::fs::read_to_string(workspace().join("docs/thesis.md")).unwrap();
    let mut last_digit = 0;
    for line in table.lines().skip(2) {
        let name = line.split('|').nth(1).unwrap();
        let shown = readme
            .lines()
            .find(|l| l.starts_with(&format!("|{name}|")))
            .unwrap_or_else(|| panic!("docs/thesis.md has no row for{name}"));
        for (ours, theirs) in line.split('|').zip(shown.split('|')) {
            if ours != theirs {
                last_digit += 1;
                assert!(
                    same_to_printing(ours, theirs),
                    "{name}: `{ours}` from the file, `{theirs}` bundled"
                );
            }
        }
    }
    eprintln!(
        "{folder}: {} runs from robot files, {last_digit} cells apart in the last digit",
        summaries.len()
    );
}

/// Two table cells the same but for numbers in their last printed digit
/// (1 % at three digits) or both under 1e-9.
fn same_to_printing(a: &str, b: &str) -> bool {
    let tokens = |s: &str| -> Vec<String> {
        s.split([' ', ','])
            .filter(|t| !t.is_empty())
            .map(str::to_string)
            .collect()
    };
    let (a, b) = (tokens(a), tokens(b));
    a.len() == b.len()
        && a.iter()
            .zip(&b)
            .all(|(x, y)| match (x.parse::<f64>(), y.parse::<f64>()) {
                _ if x == y => true,
                (Ok(x), Ok(y)) => {
                    (x.abs() < 1e-9 && y.abs() < 1e-9)
                        || (x - y).abs() <= 0.01 * x.abs().max(y.abs())
                }
                // "< 1e-12" beside a number under 1e-9
                _ => [x, y]
                    .iter()
                    .all(|t| *t == "<" || t.parse::<f64>().is_ok_and(|v| v.abs() < 1e-9)),
            })
}

#[ignore = "slow tier: cargo test --workspace -- --ignored"]
#[test]
fn every_thesis_scenario_from_its_robot_file_gives_the_bundled_table() {
    every_scenario_from_its_robot_file_gives_the_bundled_table("scenarios/thesis");
}

#[ignore = "slow tier: cargo test --workspace -- --ignored"]
#[test]
fn every_redundant_arm_scenario_from_its_robot_file_gives_the_bundled_table() {
    every_scenario_from_its_robot_file_gives_the_bundled_table("scenarios/arms");
}

#[ignore = "slow tier: cargo test --workspace -- --ignored"]
#[test]
fn every_thesis_scenario_runs_and_meets_its_bounds() {
    every_scenario_runs_and_meets_its_bounds("scenarios/thesis", 18);
}

#[ignore = "slow tier: cargo test --workspace -- --ignored"]
#[test]
fn every_redundant_arm_scenario_runs_and_meets_its_bounds() {
    every_scenario_runs_and_meets_its_bounds("scenarios/arms", 14);
}

/// A run that leaves a joint's range fails, with the time, the joint and
/// the value; the table says FAILED, never met.
#[test]
fn leaving_a_joint_limit_fails_the_run() {
    let mut scenario = load(&workspace().join("scenarios/arms/panda_free_pose.yaml"));
    // Without a posture the spare joint of a 5-axis task spins the wrist up.
    scenario.task_axes.pop();
    scenario.posture = None;
    scenario.expect_orientation = None;
    let recording = run::run(&scenario, &mut |_| {}).unwrap();
    let failure = recording
        .failure
        .clone()
        .expect("the wrist leaves its speed limit");
    assert!(
        failure.contains("joint 7 (joint7) left its velocity limit"),
        "{failure}"
    );
    assert!(
        recording.steps < 1000,
        "the run stops there, within the first second"
    );
    let summary = Summary::of(&recording);
    assert_eq!(summary.bounds_met, Some(false));
    let table = projdyn_scenario::report::table(&[summary]);
    assert!(
        table.contains("FAILED (t = ") && !table.contains("| met |"),
        "{table}"
    );
}

/// Rotation axes get their error columns and an orientation figure; the
/// desired columns are the linear axes' alone, whatever the axis order.
#[test]
fn rotation_axes_have_error_columns_and_a_figure() {
    let mut scenario = load(&workspace().join("scenarios/arms/panda_plane_force.yaml"));
    scenario.task_axes = vec![3, 0, 4, 1]; // rotations first
    scenario.duration = 0.2;
    scenario.settle = 0.1;
    let recording = run::run(&scenario, &mut |_| {}).unwrap();
    let header = recording.csv_header();
    assert!(header.contains(",x_d,y_d,e_rx,e_x,e_ry,e_y,"), "{header}");
    let figures = plot::figures(&recording).unwrap();
    assert!(figures.iter().any(|(stem, _)| *stem == "orientation"));
}

/// E5's note: at the hardware start the force-priority law with joint 3
/// passive saturates the motors and, within 40 ms, brings the arm to the
/// singularity of W B, where it refuses rather than spike.
#[test]
fn e5_with_the_force_priority_law_reaches_its_singularity() {
    let mut scenario =
        load(&workspace().join("scenarios/thesis/E5_force_joint3_passive_hybrid.yaml"));
    scenario.law = format::Law::ForcePriority;
    let error = run::run(&scenario, &mut |_| {}).unwrap_err();
    let text = error.to_string();
    assert!(text.contains("near a singularity of W B"), "{text}");
    let projdyn_scenario::ErrorKind::Simulation { t, .. } = error.kind else {
        panic!("{text}");
    };
    assert!(t < 0.04, "at {t} s");
}

/// The force-priority law refuses near the singularity of W B instead of
/// spiking: E5's arm, started where that law can act, crosses it.
#[test]
fn the_force_priority_law_refuses_near_its_singularity() {
    let mut scenario =
        load(&workspace().join("scenarios/thesis/E5_force_joint3_passive_hybrid.yaml"));
    scenario.law = format::Law::ForcePriority;
    scenario.saturation = None;
    scenario.plant_friction = format::PlantFriction::Joints(vec![[0.0; 3]; 3]);
    scenario.contact = None;
    scenario.constraint = format::ConstraintSpec::Plane {
        normal: [0.0, 0.0, 1.0],
        offset: format::Anchor::Value(0.0),
        unilateral: false,
    };
    scenario.q0 = vec![
        0.0,
        -std::f64::consts::FRAC_PI_4,
        std::f64::consts::FRAC_PI_2,
    ];
    let error = run::run(&scenario, &mut |_| {}).unwrap_err().to_string();
    assert!(error.contains("near a singularity of W B"), "{error}");
}

/// The joints' largest difference between two runs' samples (rad).
fn largest_difference(a: &Recording, b: &Recording) -> f64 {
    assert_eq!(a.samples.len(), b.samples.len());
    a.samples
        .iter()
        .zip(&b.samples)
        .flat_map(|(x, y)| x.q.iter().zip(&y.q).map(|(p, q)| (p - q).abs()))
        .fold(0.0, f64::max)
}

/// On an ideal plane E1, E2 and E3 are one motion, whatever the model: the
/// passive joint and the force reference change only (I - P) tau, which the
/// constraint takes whole. On the chapter's compliant table with the
/// stylus's friction, (I - P) tau presses the tool in and sets the friction
/// bound, so the three runs part, as the hardware's did.
#[test]
fn e1_e2_and_e3_differ_on_the_compliant_table_and_not_on_the_ideal_plane() {
    let runs = |contact: bool| -> Vec<Recording> {
        [
            "E1_joint_space_joint2_passive",
            "E2_joint_space_joint3_passive",
            "E3_joint_hybrid",
        ]
        .iter()
        .map(|name| {
            let path = workspace().join(format!("scenarios/thesis/{name}.yaml"));
            let mut scenario = load(&path);
            assert!(
                scenario.contact.is_some(),
                "{name} runs on the chapter's plant"
            );
            if !contact {
                scenario.contact = None;
            }
            scenario.duration = 6.0;
            scenario.settle = 5.0;
            run::run(&scenario, &mut |_| {}).unwrap()
        })
        .collect()
    };
    let ideal = runs(false);
    for other in &ideal[1..] {
        let d = largest_difference(&ideal[0], other);
        assert!(d < 1e-9, "on the ideal plane the runs differ by {d:e} rad");
    }
    let table = runs(true);
    for (i, j) in [(0, 1), (0, 2), (1, 2)] {
        let d = largest_difference(&table[i], &table[j]);
        assert!(
            d > 1e-3,
            "E{} and E{} differ by only {d:e} rad",
            i + 1,
            j + 1
        );
    }
}

/// Chapter 6's runs drive one plant (docs/thesis.md, "The plant of chapter
/// 6"): E1 to E5, from both starts, the same compliant table and the
/// robot's own joint friction (none); E6 and E7, free, the same joints. E4b
/// alone, the derived law, keeps the ideal plane and its joint friction.
#[test]
fn the_chapter_6_runs_share_one_plant() {
    let table = format::ContactSpec {
        stiffness: 2000.0,
        damping: 12.0,
        friction: 0.005,
    };
    let mut on_the_table = 0;
    for path in yaml_files("scenarios/thesis") {
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        if !name.starts_with('E') || name.starts_with("E4b") {
            continue;
        }
        let s = load(&path);
        assert_eq!(s.plant_friction, format::PlantFriction::Model, "{name}");
        if matches!(s.constraint, format::ConstraintSpec::None) {
            assert_eq!(s.contact, None, "{name}");
        } else {
            assert_eq!(s.contact, Some(table), "{name}");
            on_the_table += 1;
        }
    }
    assert_eq!(on_the_table, 10, "E1 to E5 from two starts");
}

/// The steady cell names its window and its worst axis's trend: E6's set
/// point still converges at the end (its last second's error a tenth of
/// the one before), E7's sine lag is periodic, flat.
#[test]
fn the_steady_cell_names_its_window_and_whether_the_error_still_falls() {
    let steady_cell = |name: &str| {
        let path = workspace().join(format!("scenarios/thesis/{name}.yaml"));
        let summary = Summary::of(&run::run(&load(&path), &mut |_| {}).unwrap());
        let trend = summary.steady_trend.unwrap();
        let table = projdyn_scenario::report::table(&[summary]);
        let row = table.lines().nth(2).unwrap().to_string();
        (row.split('|').nth(6).unwrap().trim().to_string(), trend)
    };
    let (free, trend) = steady_cell("E6_task_space_free");
    assert!(trend < 0.5, "{trend}");
    assert!(free.ends_with("m (4-5 s, falling x0.09)"), "{free}");
    let (sine, trend) = steady_cell("E7_task_space_free_sine");
    assert!((0.5..2.0).contains(&trend), "{trend}");
    assert!(sine.ends_with("m (4-5 s, flat)"), "{sine}");
}

/// A point held with give: the tool sits where the hold's spring carries
/// its load (|x - point| = |F| / k at rest), where the ideal point holds it
/// exactly; the orientation task converges either way.
#[test]
fn a_compliant_point_gives_by_its_load_over_its_stiffness() {
    let path = workspace().join("scenarios/arms/panda_pivot_compliant.yaml");
    let mut scenario = load(&path);
    let k = scenario.contact.unwrap().stiffness;
    let drift = |r: &Recording| {
        let (first, last) = (&r.samples[0], r.samples.last().unwrap());
        let moved: f64 = (0..3).map(|i| (last.x[i] - first.x[i]).powi(2)).sum();
        let load: f64 = last.lambda.iter().map(|l| l * l).sum();
        (moved.sqrt(), load.sqrt())
    };
    let compliant = run::run(&scenario, &mut |_| {}).unwrap();
    let (moved, load) = drift(&compliant);
    assert!(load > 10.0, "the hold carries {load} N");
    assert!(
        (moved - load / k).abs() < 1e-3 * moved,
        "moved {moved:e} m, load / k {:e}",
        load / k
    );
    assert!(Summary::of(&compliant).bounds_met == Some(true));
    scenario.contact = None;
    let (moved, _) = drift(&run::run(&scenario, &mut |_| {}).unwrap());
    assert!(moved < 1e-12, "the ideal point moved {moved:e} m");
}

/// A pull on a unilateral plane fails the run: the contact would separate,
/// and on a compliant table does.
#[test]
fn pulling_on_a_unilateral_plane_fails_the_run() {
    let mut scenario = load(&workspace().join("scenarios/thesis/5_3a_task_force.yaml"));
    scenario.force = Some(format::ForceSpec::Lambda(vec![0.5])); // pull up
    let recording = run::run(&scenario, &mut |_| {}).unwrap();
    let failure = recording.failure.expect("a pull separates");
    assert!(
        failure.contains("pulls on the unilateral plane"),
        "{failure}"
    );
    // On a compliant table the pull lifts the tool off: the run ends there.
    scenario.contact = Some(format::ContactSpec {
        stiffness: 2000.0,
        damping: 12.0,
        friction: 0.1,
    });
    let recording = run::run(&scenario, &mut |_| {}).unwrap();
    let failure = recording.failure.expect("a pull lifts the tool");
    assert!(failure.contains("left the compliant table"), "{failure}");
    // Pressing, it stays on.
    scenario.force = Some(format::ForceSpec::Lambda(vec![-0.5]));
    let recording = run::run(&scenario, &mut |_| {}).unwrap();
    assert_eq!(recording.failure, None);
}

/// Thesis 5.3d: with joint 2 passive the hybrid law keeps the motion but not the force.
#[test]
fn hybrid_control_with_joint_2_passive_loses_the_force_as_the_thesis_found() {
    let scenario = load(&workspace().join("scenarios/thesis/5_3d_task_hybrid_joint2_passive.yaml"));
    let summary = Summary::of(&run::run(&scenario, &mut |_| {}).unwrap());
    assert!(summary.steady_position_error < 1e-5, "{summary:?}");
    assert!(
        summary.steady_force_error.unwrap_or(0.0) > 1e-2,
        "{summary:?}"
    );
}

#[test]
fn csv_and_figures_are_written_and_well_formed() {
    let mut scenario = load(&workspace().join("scenarios/thesis/E3_joint_hybrid.yaml"));
    scenario.duration = 1.0;
    scenario.settle = 0.5;
    let recording = run::run(&scenario, &mut |_| {}).unwrap();
    let csv = recording.csv();
    let mut lines = csv.lines();
    let columns = lines.next().unwrap_or_default().split(',').count();
    assert_eq!(
        columns,
        1 + 8 * 3 + 3 + 2 + 3 + 6,
        "t, 8 per-joint quantities, x y z, lambda1 and lambda_d1, fx fy fz, vx ... wz"
    );
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 200, "1 s at output_dt 5 ms");
    assert!(
        rows.iter()
            .all(|r| r.split(',').count() == columns
                && r.split(',').all(|v| v.parse::<f64>().is_ok()))
    );

    let figures = plot::figures(&recording).unwrap();
    let names: Vec<&str> = figures.iter().map(|(n, _)| *n).collect();
    assert_eq!(
        names,
        [
            "joints",
            "velocities",
            "torques",
            "forces",
            "contact",
            "tool",
            "tool_velocity"
        ]
    );
    for (name, bytes) in &figures {
        let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
        let mut reader = decoder
            .read_info()
            .unwrap_or_else(|e| panic!("{name}.png: {e}"));
        let mut pixels = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut pixels).unwrap();
        assert_eq!(
            (info.width, info.height),
            (plot::WIDTH, plot::HEIGHT),
            "{name}.png"
        );
        // Curves and text were drawn: a good share of the pixels is not white.
        let inked = pixels
            .chunks(3)
            .filter(|p| p.iter().any(|c| *c < 200))
            .count();
        assert!(inked > 5_000, "{name}.png has only {inked} dark pixels");
    }
}

#[test]
fn every_bad_scenario_file_is_rejected_with_its_message() {
    let files = yaml_files("tests/bad_scenarios");
    assert!(files.len() >= 20, "{files:?}");
    let messages: Vec<String> = files
        .iter()
        .map(|path| {
            let display = path
                .strip_prefix(workspace())
                .unwrap_or(path)
                .display()
                .to_string();
            match format::load(path, &display).and_then(|s| run::run(&s, &mut |_| {}).map(|_| ())) {
                Ok(()) => format!("{display}: accepted"),
                Err(e) => {
                    assert!(e.is_bad_input(), "{e}");
                    e.to_string()
                }
            }
        })
        .collect();
    for m in &messages {
        assert!(!m.ends_with(": accepted"), "{m}");
        assert!(
            !m.contains("Raw"),
            "the format's type names stay inside: {m}"
        );
        assert!(m.starts_with("tests/bad_scenarios/"), "{m}");
    }
    // The list of generated robots grows with every robot a user adds: the
    // snapshot holds the message with the list checked here and cut out.
    let list = format!("bundled robots: {}", projdyn_robots::ROBOTS.join(", "));
    let messages: Vec<String> = messages
        .iter()
        .map(|m| {
            if m.contains(&list) {
                m.replace(&list, "bundled robots: (every module of projdyn-robots)")
            } else {
                m.clone()
            }
        })
        .collect();
    insta::assert_snapshot!("bad_scenario_messages", messages.join("\n"));
}

/// Saturation and noise, which no thesis case uses: the currents stay within
/// 1.6 A a channel and 2.2 A in total, and a seed replays bit for bit.
#[test]
fn saturation_and_noise_are_applied_and_seeded() {
    let text = "
robot: phantom_omni
constraint:
  plane: {normal: [0, 0, 1], offset: 0}
passive: [3]
controller: {law: joint_motion, kp: 40, kd: 5}
initial: {q: [0, -0.26, 3.78 - pi]}
reference:
  joints: [{amplitude: 0.1, omega: 0.4*pi}, -pi/4, pi/2]
duration: 2
saturation: {torque_constant: [0.004, 0.004, 0.004]}
noise: {encoder: 2e-5, filter_wn: 300, seed: 11}
";
    let scenario = format::parse(text, "inline.yaml", "inline").unwrap();
    let a = run::run(&scenario, &mut |_| {}).unwrap();
    let b = run::run(&scenario, &mut |_| {}).unwrap();
    assert_eq!(a, b, "the same seed gives the same run");
    let mut clipped = 0;
    for s in &a.samples {
        let currents: Vec<f64> = s.tau.iter().map(|t| (t / 0.004).abs()).collect();
        assert!(
            currents.iter().all(|i| *i <= 1.6 + 1e-12)
                && currents.iter().sum::<f64>() <= 2.2 + 1e-12,
            "t = {}: {currents:?}",
            s.t
        );
        clipped += usize::from(
            currents.iter().sum::<f64>() > 2.2 - 1e-9 || currents.iter().any(|i| *i > 1.6 - 1e-9),
        );
        assert_eq!(s.tau[2], 0.0);
    }
    assert!(
        clipped > 0,
        "the limits never bit: the test would prove nothing"
    );
    let other = format::parse(
        &text.replace("seed: 11", "seed: 12"),
        "inline.yaml",
        "inline",
    )
    .unwrap();
    assert_ne!(run::run(&other, &mut |_| {}).unwrap().samples, a.samples);
}

/// A byte-order mark before a scenario is not part of it; a run's kept
/// samples are bounded however long it is.
#[test]
fn a_byte_order_mark_is_skipped_and_kept_samples_are_bounded() {
    let path = workspace().join("scenarios/thesis/5_3a_task_force.yaml");
    let text = std::fs::read_to_string(&path).unwrap();
    let plain = format::parse(&text, "plain.yaml", "plain").unwrap();
    let marked = format::parse(&format!("\u{feff}{text}"), "marked.yaml", "plain").unwrap();
    assert_eq!(marked.q0, plain.q0);
    assert_eq!(marked.duration, plain.duration);
    let mut long = plain.clone();
    long.duration = 3600.0;
    let recording = projdyn_scenario::Recording::new(&long, 3, 1, 3_600_000);
    assert!(3_600_000usize.div_ceil(recording.stride) <= projdyn_scenario::record::MAX_ROWS);
    assert_eq!(recording.output_stride, 5);
    assert_eq!(
        projdyn_scenario::Recording::new(&plain, 3, 1, 5000).stride,
        5
    );
}

/// The CSV streams every output sample while memory keeps a plot's worth:
/// a run of more output samples than `MAX_ROWS` hands on every row and keeps
/// at most `MAX_ROWS`; a shorter run's kept samples are its CSV.
#[test]
fn every_row_streams_and_only_a_plot_s_worth_is_kept() {
    use projdyn_scenario::record::MAX_ROWS;
    let path = workspace().join("scenarios/thesis/5_3a_task_force.yaml");
    let text = std::fs::read_to_string(&path).unwrap();
    let mut long = format::parse(&text, "long.yaml", "long").unwrap();
    long.duration = 25.0;
    long.settle = 20.0;
    long.output_dt = long.dt;
    let (mut rows, mut csv) = (0usize, String::new());
    let recording = run::run_streaming(
        &long,
        &mut |_| {},
        &mut |r, s| {
            if rows == 0 {
                csv = r.csv_header();
            }
            rows += 1;
            if rows <= 3 {
                csv.push('\n');
                csv.push_str(projdyn_scenario::Recording::csv_row(s).trim_end());
            }
        },
        &mut |_| {},
    )
    .unwrap();
    assert_eq!(rows, 25_000);
    assert!(
        recording.samples.len() <= MAX_ROWS,
        "{}",
        recording.samples.len()
    );
    assert!(csv.starts_with("t,q1,"), "{csv}");
    let short = format::parse(&text, "short.yaml", "short").unwrap();
    let mut streamed = String::new();
    let kept = run::run_streaming(
        &short,
        &mut |_| {},
        &mut |r, s| {
            if streamed.is_empty() {
                streamed = format!("{}\n", r.csv_header());
            }
            streamed.push_str(&projdyn_scenario::Recording::csv_row(s));
        },
        &mut |_| {},
    )
    .unwrap();
    assert_eq!(streamed, kept.csv());
}

/// A task law with passive joints is tried once at the start
/// (docs/control.md §5.5): where it sends a joint to its speed limit far
/// sooner than the task can respond, the run is refused before its first
/// step, naming the joint; the table counts it met only if the file expects it.
#[test]
fn a_passive_joint_that_would_run_away_refuses_the_run_before_it_starts() {
    let mut scenario = load(&workspace().join("scenarios/arms/ur5_wrist1_passive.yaml"));
    assert!(scenario.expect_refused);
    let recording = run::run(&scenario, &mut |_| {}).unwrap();
    let why = recording.refusal.clone().unwrap();
    assert!(
        why.contains("joint 4 (wrist_1)") && why.contains("speed limit 3.2"),
        "{why}"
    );
    assert_eq!((recording.steps, recording.samples.len()), (0, 0));
    let expected = Summary::of(&recording);
    assert_eq!(expected.bounds_met, Some(true));
    let table = projdyn_scenario::report::table(&[expected]);
    assert!(
        table.contains("| - | refused, as expected (at the start"),
        "{table}"
    );

    scenario.expect_refused = false;
    let recording = run::run(&scenario, &mut |_| {}).unwrap();
    let unexpected = Summary::of(&recording);
    assert_eq!(unexpected.bounds_met, Some(false));
    let table = projdyn_scenario::report::table(&[unexpected]);
    assert!(table.contains("| REFUSED (at the start"), "{table}");
}

/// A passive base joint that gravity puts no torque on keeps the arm's
/// momentum about it: a target its peers cannot reach with it held is
/// refused, one in the arm's plane runs.
#[test]
fn a_passive_base_free_of_gravity_refuses_a_target_only_swimming_reaches() {
    let out = load(&workspace().join("scenarios/arms/ur5_base_passive_out_of_plane.yaml"));
    let why = run::run(&out, &mut |_| {}).unwrap().refusal.unwrap();
    assert!(
        why.contains("joint 1 (shoulder_pan)") && why.contains("momentum"),
        "{why}"
    );
    let mut within = load(&workspace().join("scenarios/arms/ur5_base_passive_in_plane.yaml"));
    within.duration = 0.05;
    let recording = run::run(&within, &mut |_| {}).unwrap();
    assert_eq!(recording.refusal, None);
    assert_eq!(recording.steps, 50);
    // The coupling along the run: a CSV column and the table's passive cell.
    assert!(recording.csv_header().ends_with(",coupling"));
    let c = recording.figures.coupling.unwrap();
    assert!((0.2..0.3).contains(&c.start), "{c:?}");
    // A file that expects a refusal which does not come misses.
    within.expect_refused = true;
    let summary = Summary::of(&run::run(&within, &mut |_| {}).unwrap());
    assert_eq!(summary.bounds_met, Some(false));
    let table = projdyn_scenario::report::table(&[summary]);
    assert!(table.contains("| 1 (coupling 0.25) |"), "{table}");
    assert!(table.contains("MISSED (expected a refusal"), "{table}");
}

/// Where the start is close to a speed limit but not refused, a warning
/// comes before the first step; when the run then fails, its verdict
/// names the coupling.
#[test]
fn a_start_near_a_speed_limit_warns_first_and_the_failure_names_the_coupling() {
    let mut scenario = load(&workspace().join("scenarios/arms/ur5_base_passive_in_plane.yaml"));
    (scenario.kp, scenario.kd) = (400.0, 40.0);
    scenario.duration = 0.5;
    let rows = std::cell::Cell::new(0);
    let mut warnings = vec![];
    let recording = run::run_streaming(
        &scenario,
        &mut |_| {},
        &mut |_, _| rows.set(rows.get() + 1),
        &mut |w| warnings.push((rows.get(), w.to_string())),
    )
    .unwrap();
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    let (rows_before, warning) = &warnings[0];
    assert_eq!(*rows_before, 0, "the warning came after {rows_before} rows");
    assert!(warning.contains("joint 4 (wrist_1)"), "{warning}");
    let failure = recording.failure.unwrap();
    assert!(
        failure.contains("left its velocity limit") && failure.contains("coupling"),
        "{failure}"
    );
}

/// A missed bound is named in the table with its figure, the bound and the
/// worst axis; a run stopped before any axis came on its reference shows
/// no "max error on reference".
#[test]
fn a_missed_bound_is_named_and_an_unreached_reference_shows_no_error() {
    let mut scenario = load(&workspace().join("scenarios/arms/panda_free_pose.yaml"));
    scenario.duration = 0.5;
    scenario.settle = 0.4;
    let summary = Summary::of(&run::run(&scenario, &mut |_| {}).unwrap());
    assert_eq!(summary.bounds_met, Some(false));
    let table = projdyn_scenario::report::table(&[summary]);
    let bounds = table.lines().last().unwrap().split('|').nth(10).unwrap();
    assert!(
        bounds.starts_with(" MISSED (steady error ")
            && bounds.contains(" m > 1e-6 on ")
            && bounds.contains("; steady orientation error "),
        "{bounds}"
    );

    scenario.duration = 0.01;
    scenario.settle = 0.005;
    let recording = run::run(&scenario, &mut |_| {}).unwrap();
    let summary = Summary::of(&recording);
    let table = projdyn_scenario::report::table(&[summary]);
    let max_error = table.lines().last().unwrap().split('|').nth(5).unwrap();
    assert_eq!(max_error, " not reached ", "{table}");
}

/// A joint whose command sat beyond its effort limit for longer than
/// `expect.saturation` (10 ms by default) makes the run miss, named with the
/// joint, when and how long; the peak torque cell gives the largest share
/// of an effort limit.
#[test]
fn a_joint_held_at_its_effort_limit_misses_the_run() {
    let scenario = load(&workspace().join("scenarios/arms/panda_free_pose.yaml"));
    let steps = 100;
    let record = |clamped: std::ops::Range<usize>| {
        let mut recording = projdyn_scenario::Recording::new(&scenario, 7, 0, steps);
        for step in 0..steps {
            let mut demand = vec![0.1; 7];
            demand[1] = if clamped.contains(&step) { 1.5 } else { 0.4 };
            let sample = projdyn_scenario::sample::Sample {
                t: step as f64 * scenario.dt,
                q: vec![0.0; 7],
                qd: vec![0.0; 7],
                q_d: vec![0.0; 7],
                qd_d: vec![0.0; 7],
                x: [0.0; 3],
                tool_velocity: [0.0; 6],
                null_space_torque: vec![0.0; 7],
                x_d: vec![0.0; 3],
                task_error: vec![0.0; 6],
                tau: vec![1.0; 7],
                gamma_c: vec![0.0; 7],
                gamma_c_hat: vec![0.0; 7],
                gamma_d: vec![0.0; 7],
                lambda: vec![],
                lambda_d: vec![],
                tool_force: [0.0; 3],
                coupling: None,
                effort_demand: demand,
            };
            recording.push(&mut |_, _| {}, sample);
        }
        Summary::of(&recording)
    };
    // 9 ms at the limit is within the default 10 ms.
    let brief = record(20..29);
    assert_eq!(brief.bounds_met, Some(true), "{:?}", brief.missed);
    let long = record(20..35);
    assert_eq!(long.bounds_met, Some(false));
    let table = projdyn_scenario::report::table(&[long]);
    assert!(
        table.contains("(100 % of joint 2's limit)")
            && table.contains("MISSED (joint 2 at its effort limit for 0.015 s from t = 0.020 s, more than 0.01 s)"),
        "{table}"
    );
}

/// The run of a scenario written inline.
fn run_inline(text: &str) -> projdyn_scenario::Recording {
    let scenario = format::parse(text, "inline.yaml", "inline").unwrap();
    run::run(&scenario, &mut |_| {}).unwrap()
}

/// The first and the last sample of a run.
fn ends(recording: &projdyn_scenario::Recording) -> (&Sample, &Sample) {
    let samples = &recording.samples;
    (&samples[0], &samples[samples.len() - 1])
}

/// The sample of `recording` at `t` (s), which the output interval must hit.
fn sample_at(recording: &projdyn_scenario::Recording, t: f64) -> &Sample {
    recording
        .samples
        .iter()
        .find(|s| (s.t - t).abs() < 1e-9)
        .unwrap_or_else(|| panic!("no sample at {t} s"))
}

/// The largest |x - x_d| of the tool over a run (m).
fn worst_tool_error(recording: &projdyn_scenario::Recording) -> f64 {
    recording
        .samples
        .iter()
        .flat_map(|s| s.x.iter().zip(&s.x_d).map(|(x, x_d)| (x - x_d).abs()))
        .fold(0.0, f64::max)
}

/// Moves in task and joint space: the reference starts where the robot
/// is (no `from`), passes each via point at its time, the robot follows it
/// (the model is the plant: only the 1 ms sampling separates them) and
/// ends on the target.
#[test]
fn moves_start_where_the_robot_is_and_end_on_their_targets() {
    let task = "
robot: panda
controller:
  law: task_motion
  kp: 100
  kd: 20
  task: [x, y, z, rx, ry, rz]
  posture: {q: start, kp: 16, kd: 8}
initial: {q: [0, -0.3, 0, -2, 0, 1.8, 0.8]}
reference:
  task:
    - {move: [0.40, 0.45], duration: [1, 1]}
    - {move: 0.15, duration: 2, profile: trapezoid}
    - {move: [0.55, 0.48], duration: 1, at: 0.5}
duration: 4
";
    let recording = run_inline(task);
    let (first, last) = ends(&recording);
    for axis in 0..3 {
        assert!((first.x_d[axis] - first.x[axis]).abs() < 1e-12, "{first:?}");
        assert!(
            (last.x[axis] - [0.45, 0.15, 0.48][axis]).abs() < 1e-6,
            "{last:?}"
        );
    }
    let at = |t: f64| sample_at(&recording, t);
    assert!((at(1.0).x_d[0] - 0.40).abs() < 1e-9);
    assert!((at(1.5).x_d[2] - 0.55).abs() < 1e-9);
    let worst = worst_tool_error(&recording);
    assert!(worst < 1e-4, "followed within {worst} m");

    let joints = "
robot: phantom_omni
controller: {law: joint_motion, kp: 100, kd: 20}
initial: {q: [0, -0.5, 0.5]}
reference:
  joints: [{move: [0.4, -0.2], duration: [1, 1.5]}, {move: -0.8, duration: 1, profile: trapezoid}, start]
duration: 4
";
    let recording = run_inline(joints);
    let (first, last) = ends(&recording);
    assert_eq!(first.q_d, vec![0.0, -0.5, 0.5]);
    assert!(recording.failure.is_none(), "{:?}", recording.failure);
    for (q, target) in last.q.iter().zip([-0.2, -0.8, 0.5]) {
        assert!((q - target).abs() < 1e-6, "{last:?}");
    }
}

/// A task law following a CSV of the tool's coordinates (t, x, y, z; no
/// rates, so they are estimated): the reference is the file's at its
/// samples, the tool follows it, and holds its last point after it.
#[test]
fn a_task_trajectory_file_is_followed() {
    let dir = workspace().join("target/scenario-scratch/task-trajectory");
    std::fs::create_dir_all(&dir).unwrap();
    // A quarter circle of 5 cm radius in 2 s, at 50 Hz, from the tool's
    // start, the angle a quintic smoothstep (at rest at both ends).
    let mut csv = String::from("t,x,y,z\n");
    let q0 = nalgebra::SVector::<f64, 7>::from([0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8]);
    let pose = projdyn::RobotModel::forward_kinematics(&projdyn_robots::panda::Panda, &q0);
    let start = [pose[(0, 3)], pose[(1, 3)], pose[(2, 3)]];
    for k in 0..=100 {
        let (t, u) = (k as f64 * 0.02, k as f64 / 100.0);
        let angle = std::f64::consts::FRAC_PI_2 * u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
        csv.push_str(&format!(
            "{t},{},{},{}\n",
            start[0] + 0.05 * angle.sin(),
            start[1] + 0.05 * (1.0 - angle.cos()),
            start[2]
        ));
    }
    std::fs::write(dir.join("quarter.csv"), csv).unwrap();
    std::fs::write(
        dir.join("follow.yaml"),
        "
robot: panda
controller:
  law: task_motion
  kp: 100
  kd: 20
  task: [x, y, z, rx, ry, rz]
  posture: {q: start, kp: 16, kd: 8}
initial: {q: [0, -0.3, 0, -2, 0, 1.8, 0.8]}
reference:
  trajectory: quarter.csv
duration: 3
",
    )
    .unwrap();
    let scenario = load(&dir.join("follow.yaml"));
    let recording = run::run(&scenario, &mut |_| {}).unwrap();
    let at = |t: f64| sample_at(&recording, t);
    // At a sample time, the file's coordinates (k = 50: 45 degrees round).
    let half = at(1.0);
    let angle = std::f64::consts::PI / 4.0;
    assert!(
        (half.x_d[0] - (start[0] + 0.05 * angle.sin())).abs() < 1e-12,
        "{half:?}"
    );
    assert!(
        (half.x_d[1] - (start[1] + 0.05 * (1.0 - angle.cos()))).abs() < 1e-12,
        "{half:?}"
    );
    let worst = worst_tool_error(&recording);
    let (_, last) = ends(&recording);
    let end = [start[0] + 0.05, start[1] + 0.05, start[2]];
    for (x, end) in last.x.iter().zip(end) {
        assert!((x - end).abs() < 1e-5, "{last:?}");
    }
    // The file starts where the tool is; the estimated rates and the 1 ms
    // sampling are all that separate them.
    assert!(worst < 1e-4, "followed within {worst} m");
}

/// The signals the thesis plots beside the input (figures 5.13-5.19): the
/// tool velocity is J qd (central differences of the recorded position
/// agree), and the null-space torque N_P tau moves no task and stays in
/// the motion space. On the Panda's table task (x, y, rx, ry and one
/// contact row: 7 - 4 - 1 = 2 null directions, where the posture acts) it
/// is nonzero; on the PHANTOM's hybrid set point (3 - 2 - 1 = 0) there is
/// no null space and it is zero, though that law's torque has a
/// constraint-space part; a joint law has no such columns.
#[test]
#[allow(non_snake_case)] // J, Mp, P as docs/control.md writes them
fn the_tool_velocity_and_the_null_space_torque_are_recorded() {
    use nalgebra::{SMatrix, SVector, Vector3};
    use projdyn::constraint::ToolPlane;
    use projdyn::{ConstrainedDynamics, Options, RobotModel};
    let mut table = load(&workspace().join("scenarios/arms/panda_plane_force.yaml"));
    table.duration = 3.0;
    let recording = run::run(&table, &mut |_| {}).unwrap();
    let header = recording.csv_header();
    assert!(
        header.contains(",fz,vx,vy,vz,wx,wy,wz,tau_null1,") && header.ends_with("tau_null7"),
        "{header}"
    );
    let samples = &recording.samples;
    let panda = projdyn_robots::panda::Panda;
    let mut largest = 0.0_f64;
    for k in 1..samples.len() - 1 {
        let (before, s, after) = (&samples[k - 1], &samples[k], &samples[k + 1]);
        let q = SVector::<f64, 7>::from_column_slice(&s.q);
        let qd = SVector::<f64, 7>::from_column_slice(&s.qd);
        let v = panda.jacobian(&q) * qd;
        for a in 0..6 {
            assert!(
                (s.tool_velocity[a] - v[a]).abs() <= 1e-12 * (1.0 + v.amax()),
                "t = {}: J qd",
                s.t
            );
        }
        if s.t > 1.0 {
            for a in 0..3 {
                let slope = (after.x[a] - before.x[a]) / (after.t - before.t);
                assert!(
                    (slope - s.tool_velocity[a]).abs() < 1e-5 + 1e-3 * v.amax(),
                    "t = {}: v{a} {} against {slope}",
                    s.t,
                    s.tool_velocity[a]
                );
            }
        }
        let plane = ToolPlane::new(Vector3::z(), s.x[2]).unwrap();
        let d = ConstrainedDynamics::<7, 1>::evaluate(&panda, &plane, &q, &qd, &Options::default())
            .unwrap();
        let tau_null = SVector::<f64, 7>::from_column_slice(&s.null_space_torque);
        let J_tool = panda.jacobian(&q);
        let J = SMatrix::<f64, 4, 7>::from_fn(|r, c| J_tool[([0, 1, 3, 4][r], c)]);
        let scale = 1e-9 * (1.0 + tau_null.amax()) * d.Mp_inv.amax();
        assert!(
            (J * d.Mp_inv * d.P * tau_null).amax() < scale,
            "t = {}: the null-space torque accelerates the task",
            s.t
        );
        assert!(
            (d.P * tau_null - tau_null).amax() < 1e-9 * (1.0 + tau_null.amax()),
            "t = {}: outside range(P)",
            s.t
        );
        largest = largest.max(tau_null.amax());
    }
    assert!(largest > 0.05, "the posture's torque: {largest} N m");

    let setpoint = load(&workspace().join("scenarios/thesis/5_3b_task_hybrid_setpoint.yaml"));
    let recording = run::run(&setpoint, &mut |_| {}).unwrap();
    let torque = recording
        .samples
        .iter()
        .flat_map(|s| &s.tau)
        .fold(0.0_f64, |m, t| m.max(t.abs()));
    let null = recording
        .samples
        .iter()
        .flat_map(|s| &s.null_space_torque)
        .fold(0.0_f64, |m, t| m.max(t.abs()));
    assert!(
        torque > 1e-3 && null < 1e-9 * torque,
        "no null space, yet {null} N m of {torque}"
    );

    let joint = load(&workspace().join("scenarios/thesis/5_1_1a_joint_space.yaml"));
    let recording = run::run(&joint, &mut |_| {}).unwrap();
    assert!(!recording.csv_header().contains("tau_null"));
    assert!(recording
        .samples
        .iter()
        .all(|s| s.null_space_torque.is_empty()));
}

/// Friction at rest (docs/control.md §5.6) on the UR5 with joint friction:
/// the model's Coulomb compensation takes the free pose task and the table
/// task to the target, and the table's force to the desired one, where
/// the same runs without it stick millimetres short and 1.5 % off in
/// force; under encoder noise a rest band keeps the compensation working;
/// integral action takes away the steady error of a model 10 % too heavy.
#[test]
fn friction_compensation_and_integral_action_reach_what_a_pd_law_cannot() {
    let steady =
        |recording: &projdyn_scenario::Recording| Summary::of(recording).steady_position_error;
    let run_with = |file: &str, change: &dyn Fn(&mut format::Scenario)| {
        let mut scenario = load(&workspace().join(file));
        change(&mut scenario);
        run::run(&scenario, &mut |_| {}).unwrap()
    };
    let force_error = |recording: &projdyn_scenario::Recording| {
        recording
            .samples
            .iter()
            .filter(|s| s.t >= recording.scenario.settle)
            .map(|s| (s.lambda[0] - s.lambda_d[0]).abs())
            .fold(0.0, f64::max)
    };
    let free = "scenarios/arms/ur5_friction_free_pose.yaml";
    let (with, without) = (
        run_with(free, &|_| {}),
        run_with(free, &|s| s.friction_compensation = None),
    );
    assert!(steady(&with) < 1e-9, "{:?}", steady(&with));
    assert!(steady(&without) > 1e-3, "{:?}", steady(&without));

    let table = "scenarios/arms/ur5_friction_table.yaml";
    let (with, without) = (
        run_with(table, &|_| {}),
        run_with(table, &|s| s.friction_compensation = None),
    );
    assert!(
        steady(&with) < 1e-9 && force_error(&with) < 1e-6 * 10.0,
        "{:?} {}",
        steady(&with),
        force_error(&with)
    );
    assert!(
        steady(&without) > 1e-3 && force_error(&without) > 0.01 * 10.0,
        "{:?} {}",
        steady(&without),
        force_error(&without)
    );
    // The table stays a table: the tool never lifts off nor sinks in.
    assert!(with.samples.iter().all(|s| s.lambda[0] < 0.0));

    // Under encoder noise (1e-6 rad, the velocity filtered at 150 rad/s) no
    // measured speed is exactly zero: compensation at rest needs a band.
    let noisy = |band: Option<f64>| {
        let recording = run_with(free, &|s| {
            s.noise = Some(format::NoiseSpec {
                encoder: 1e-6,
                filter_wn: Some(150.0),
                torque: vec![0.0; 6],
                seed: 1,
            });
            s.friction_compensation = band;
        });
        steady(&recording)
    };
    let (none, exact, banded) = (noisy(None), noisy(Some(0.0)), noisy(Some(0.002)));
    assert!(none > 1e-3 && exact > 1e-3, "{none:e} {exact:e}");
    assert!(banded < 1e-4, "a 0.002 rad/s band: {banded:e} m");

    let heavier = "scenarios/arms/ur5_heavier_model_integral.yaml";
    let (with, without) = (
        run_with(heavier, &|_| {}),
        run_with(heavier, &|s| s.integral = None),
    );
    assert!(steady(&with) < 1e-6, "{:?}", steady(&with));
    assert!(steady(&without) > 1e-2, "{:?}", steady(&without));
}
