//! Bad robot files give one clear message naming the file, the joint and the
//! field; none panics. Every file in `bad_robots/` is covered by one snapshot
//! of all their messages, and the key formats are asserted literally.

use projdyn_codegen::parse::parse_robot;
use projdyn_codegen::{generate_file, Options};
use projdyn_tests::workspace;

fn message(file: &str) -> String {
    let path = workspace().join(file);
    match generate_file(&path, file, &Options::default()) {
        Ok(_) => format!("{file}: accepted"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn every_bad_robot_file_is_rejected_with_its_message() {
    let folder = workspace().join("tests/bad_robots");
    let mut files: Vec<String> = std::fs::read_dir(&folder)
        .map(|entries| {
            entries
                .filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|name| name.ends_with(".yaml"))
                .collect()
        })
        .unwrap_or_default();
    files.sort();
    assert!(
        files.len() >= 20,
        "expected the bad_robots corpus, found {files:?}"
    );
    let messages: Vec<String> = files
        .iter()
        .map(|f| message(&format!("tests/bad_robots/{f}")))
        .collect();
    for m in &messages {
        assert!(!m.ends_with(": accepted"), "{m}");
    }
    insta::assert_snapshot!("bad_robot_messages", messages.join("\n"));
}

const GOOD: &str = "
name: arm
convention: modified
joints:
  - name: shoulder
    type: revolute
    a: 0
    alpha: 0
    d: 0
    theta: 0
    link: {mass: 1, com: [0, 0, 0], inertia: [0.01, 0.01, 0.01, 0, 0, 0]}
  - name: elbow
    type: revolute
    a: 0.3
    alpha: -pi/2
    d: 0
    theta: 0
    link: {mass: 1, com: [0.1, 0, 0], inertia: [0.01, 0.01, 0.01, 0, 0, 0]}
";

fn error_of(text: &str) -> String {
    match parse_robot(text, "robots/arm.yaml") {
        Ok(_) => "accepted".to_string(),
        Err(e) => e.to_string(),
    }
}

#[test]
fn the_good_base_file_is_accepted() {
    assert_eq!(error_of(GOOD), "accepted");
}

#[test]
fn an_indefinite_inertia_names_file_joint_field_and_eigenvalue() {
    let text = GOOD.replace(
        "inertia: [0.01, 0.01, 0.01, 0, 0, 0]}\n  - name: elbow",
        "inertia: [0.01, 0.01, 0.01, 0.05, 0, 0]}\n  - name: elbow",
    );
    assert_eq!(
        error_of(&text),
        "robots/arm.yaml: joint 1 (shoulder): link.inertia: is not positive semi-definite (eigenvalue -0.04)"
    );
}

#[test]
fn a_yaml_type_error_carries_line_and_column() {
    let text = GOOD.replace("type: revolute\n    a: 0.3", "type: revolute\n    a: [0.3]");
    let e = error_of(&text);
    assert!(e.starts_with("robots/arm.yaml:14:8: "), "{e}");
    assert!(e.contains("a number or an expression"), "{e}");
}

#[test]
fn an_unknown_field_lists_the_valid_ones() {
    let e = error_of(&GOOD.replace("alpha: -pi/2", "alpah: -pi/2"));
    assert!(
        e.contains("unknown field `alpah`") && e.contains("expected one of"),
        "{e}"
    );
}

#[test]
fn a_malformed_expression_quotes_its_text() {
    let e = error_of(&GOOD.replace("alpha: -pi/2", "alpha: -pi/"));
    assert_eq!(e, "robots/arm.yaml: joint 2 (elbow): alpha: malformed expression `-pi/`: expected a number, a name or `(`, found the end");
}

#[test]
fn warnings_become_errors_only_when_strict() {
    // The bundled PUMA acknowledges its published violations: it builds quietly.
    let bundled = workspace().join("robots/puma560.yaml");
    let quiet = generate_file(&bundled, "robots/puma560.yaml", &Options::default());
    assert!(quiet.is_ok_and(|g| g.warnings.is_empty()));
    // Without the acknowledgement, each violation warns, and --strict refuses.
    let text = std::fs::read_to_string(&bundled).unwrap();
    let unacknowledged: String = text
        .lines()
        .filter(|l| !l.contains("known_violations"))
        .map(|l| format!("{l}\n"))
        .collect();
    let dir = workspace().join("target/bad-input");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("puma560.yaml");
    std::fs::write(&path, unacknowledged).unwrap();
    let lenient = generate_file(&path, "puma560.yaml", &Options::default());
    assert!(lenient.is_ok_and(|g| g.warnings.len() == 2));
    let strict = generate_file(
        &path,
        "puma560.yaml",
        &Options {
            strict: true,
            ..Options::default()
        },
    );
    let e = strict.map(|_| ()).unwrap_err().to_string();
    assert!(
        e.starts_with(
            "puma560.yaml: joint 1 (waist): link.inertia: breaks the triangle inequality"
        ),
        "{e}"
    );
}

/// Values that are almost certainly unit mistakes warn with what was meant.
#[test]
fn unit_mistakes_warn_with_what_was_probably_meant() {
    let text = GOOD
        .replace("alpha: -pi/2", "alpha: 90")
        .replace("a: 0.3", "a: 300")
        .replacen("link: {mass: 1,", "link: {mass: 5000,", 1);
    let (_, warnings) = parse_robot(&text, "units.yaml").unwrap();
    let messages: Vec<String> = warnings.iter().map(|w| w.to_string()).collect();
    assert_eq!(
        messages,
        [
            "units.yaml: joint 1 (shoulder): link.mass: is 5000 kg; grams? (5000 g is 5 kg)",
            "units.yaml: joint 2 (elbow): alpha: is 90 rad, more than a full turn; degrees? (90 degrees is 1.570796327 rad)",
            "units.yaml: joint 2 (elbow): a: is 300 m; millimetres? (300 mm is 0.3 m)",
        ],
        "{messages:#?}"
    );
    let near = GOOD.replace("alpha: -pi/2", "alpha: -1.5708");
    let (_, warnings) = parse_robot(&near, "near.yaml").unwrap();
    assert_eq!(
        warnings[0].to_string(),
        "near.yaml: joint 2 (elbow): alpha: is -1.5708, within 1e-4 of -1 * pi/2 but not equal: write it with pi (e.g. `pi/2`) for exact zeros, which make the generated code cheaper"
    );
}

/// A number whose products would overflow is refused with its field.
#[test]
fn huge_lengths_are_refused_not_folded_to_infinity() {
    let text = GOOD.replace("a: 0.3", "a: 1e160");
    let e = parse_robot(&text, "huge.yaml").unwrap_err().to_string();
    assert_eq!(
        e,
        "huge.yaml: joint 2 (elbow): a: is 1e160; a length must be within +-1e6 m"
    );
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig { failure_persistence: None, ..Default::default() })]
    /// Arbitrary text, and arbitrary edits of a good file, never panic the parser.
    #[test]
    fn arbitrary_input_never_panics(text in ".{0,200}", cut in 0usize..600, insert in "[ -~\n]{0,8}") {
        let _ = parse_robot(&text, "fuzz.yaml");
        let mut edited = GOOD.to_string();
        let at = cut.min(edited.len());
        if edited.is_char_boundary(at) {
            edited.insert_str(at, &insert);
            let _ = parse_robot(&edited, "fuzz.yaml");
        }
    }
}

/// A UTF-8 byte-order mark before the document is not part of it.
#[test]
fn a_byte_order_mark_is_skipped() {
    let with_mark = format!("\u{feff}{GOOD}");
    let (robot, _) = parse_robot(&with_mark, "bom.yaml").unwrap();
    assert_eq!(
        robot.joints.len(),
        parse_robot(GOOD, "plain.yaml").unwrap().0.joints.len()
    );
    assert_eq!(robot.name, "arm");
}

/// 100,000 levels of flow nesting are refused by the depth check before any
/// YAML parse (the URDF-form probe parsed the whole text first: 67 s).
#[test]
fn deep_flow_nesting_is_refused_before_any_parse() {
    let depth = 100_000;
    let text = format!(
        "name: deep\nconvention: modified\njoints: {}{}\n",
        "[".repeat(depth),
        "]".repeat(depth)
    );
    let dir = workspace().join("target/bad-input");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("deep.yaml");
    std::fs::write(&path, text).unwrap();
    let e = projdyn_codegen::parse::load_chain(&path, "deep.yaml", None)
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("deep.yaml:3:"), "{e}");
    assert!(e.contains("brackets nest more than 32 deep"), "{e}");
}
