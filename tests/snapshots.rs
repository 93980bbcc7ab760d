//! One insta snapshot per robot: a change to a model or to the generator
//! shows in `cargo insta review` as a diff a reviewer can read. The small
//! robots ([`FULL`]) keep their whole generated source; the others a summary
//! of it ([`summary_of`]): every constant (limits, friction, parameters, the
//! base parameters' combinations) and every function's signature with its
//! operation count, so a model change still shows, line by line, without
//! megabytes of bodies. Before insta's diff, a failing snapshot prints one
//! line: the robot, the items that changed and how many lines.

use projdyn_tests::{generated, workspace};

/// The robots whose whole source is the snapshot.
const FULL: [&str; 2] = ["planar_2r", "phantom_omni"];

fn generated_source(file: &str) -> String {
    generated(file).source.clone()
}

/// The stored snapshot's body (after insta's header), if there is one.
fn stored(robot: &str) -> Option<String> {
    let path = workspace().join(format!("tests/snapshots/main__snapshots__{robot}.snap"));
    let text = std::fs::read_to_string(path).ok()?;
    let body = text.splitn(3, "---\n").nth(2)?;
    Some(body.to_string())
}

/// The source cut into items, each named by its `fn`, `const`, `struct` or
/// `impl` line and holding the doc and attribute lines above it.
fn items(source: &str) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = Vec::new();
    let mut preamble = String::new();
    for line in source.lines() {
        let starts = ["pub fn ", "fn ", "pub const ", "pub struct ", "impl "]
            .iter()
            .find_map(|p| line.strip_prefix(p));
        if let Some(rest) = starts {
            let name: String = rest
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            out.push((name, std::mem::take(&mut preamble)));
        } else if line.starts_with("///") || line.starts_with("#[") {
            preamble.push_str(line);
            preamble.push('\n');
            continue;
        }
        if let Some((_, text)) = out.last_mut() {
            text.push_str(&preamble);
            preamble.clear();
            text.push_str(line);
            text.push('\n');
        }
    }
    out
}

/// The reviewable summary of a generated module: its constants whole, except
/// the combinations' data (their doc, which writes each out, stays); each
/// public function's operation count and signature on one line each; the
/// unit struct and the traits it implements. Bodies are left out.
fn summary_of(source: &str) -> String {
    let mut out = String::from(
        "// Summary of the generated module: constants, signatures, operation counts.\n",
    );
    for (name, text) in items(source) {
        let first = text
            .lines()
            .position(|l| !l.starts_with("///") && !l.starts_with("#["));
        let Some(first) = first else { continue };
        let head = text.lines().nth(first).unwrap_or_default();
        let docs = text.lines().take(first).filter(|l| l.starts_with("///"));
        if head.starts_with("pub const ") && name != "BASE_PARAMETER_COMBINATIONS" {
            if name == "BASE_PARAMETER_NAMES" {
                docs.for_each(|l| out.push_str(&format!("{l}\n")));
            }
            let body: String = text.lines().skip(first).collect::<Vec<_>>().join("\n");
            out.push_str(&format!("{body}\n"));
        } else if head.starts_with("pub fn ") {
            let operations = docs
                .filter(|l| l.contains("Operations:"))
                .collect::<String>();
            let signature = opening(&text, first);
            out.push_str(&format!("{operations}\n{signature}\n"));
        } else if head.starts_with("pub struct ")
            || head.starts_with("impl ") && !head.contains("Body")
        {
            out.push_str(&format!("{}\n", opening(&text, first)));
        }
    }
    out
}

/// An item's opening from line `first` to the `{` (or `;`) that ends it, on one line.
fn opening(text: &str, first: usize) -> String {
    let mut opening = String::new();
    for line in text.lines().skip(first) {
        opening.push_str(line.trim());
        opening.push(' ');
        if line.ends_with('{') || line.ends_with(';') {
            break;
        }
    }
    let opening = opening
        .replace("( ", "(")
        .replace(", )", ")")
        .replace("< ", "<")
        .replace(", >", ">");
    opening.trim_end().trim_end_matches(" {").to_string()
}

/// Lines one text has more often than the other, the larger side: the size
/// of a diff without aligning it.
fn lines_changed(old: &str, new: &str) -> usize {
    let mut count: std::collections::HashMap<&str, i64> = std::collections::HashMap::new();
    for line in old.lines() {
        *count.entry(line).or_default() += 1;
    }
    for line in new.lines() {
        *count.entry(line).or_default() -= 1;
    }
    let removed: i64 = count.values().filter(|c| **c > 0).sum();
    let added: i64 = -count.values().filter(|c| **c < 0).sum::<i64>();
    removed.max(added) as usize
}

/// One line saying what differs between the stored snapshot and `source`.
fn summary(robot: &str, source: &str) -> Option<String> {
    let Some(old) = stored(robot) else {
        return Some(format!(
            "snapshot {robot}: new robot, {} lines of generated source and no stored snapshot; \
             review it with `cargo insta review`, or accept it with `INSTA_UPDATE=always cargo test -p projdyn-tests`",
            source.lines().count()
        ));
    };
    if old.trim_end() == source.trim_end() {
        return None;
    }
    let (before, after) = (items(&old), items(source));
    let changed: Vec<&str> = after
        .iter()
        .filter(|item| !before.contains(item))
        .map(|(name, _)| name.as_str())
        .collect();
    let lines_changed = lines_changed(&old, source);
    Some(format!(
        "snapshot {robot}: {} of {} items changed ({}), about {lines_changed} lines; insta's diff follows",
        changed.len(),
        after.len(),
        changed.join(", ")
    ))
}

/// What robot `robot`'s snapshot holds: its source, or its summary.
fn snapshot_of(robot: &str, file: &str) -> String {
    let source = generated_source(file);
    if FULL.contains(&robot) {
        source
    } else {
        summary_of(&source)
    }
}

macro_rules! snapshot_tests {
    ($robot:ident, $ty:ident, $file:literal) => {
        #[test]
        fn $robot() {
            let source = snapshot_of(stringify!($robot), $file);
            if let Some(line) = summary(stringify!($robot), &source) {
                eprintln!("{line}");
            }
            insta::assert_snapshot!(stringify!($robot), source);
        }
    };
}

projdyn_robots::for_each_robot!(snapshot_tests);
// The URDF front end's output, through the test fixture.
snapshot_tests!(panda_urdf, PandaUrdf, "tests/fixtures/panda_urdf.yaml");

#[test]
fn a_changed_snapshot_is_summarised_by_item() {
    let source = generated_source("robots/planar_2r.yaml");
    assert_eq!(summary("planar_2r", &source), None);
    let edited = source.replacen("pub fn gravity(", "pub fn gravity_renamed(", 1);
    let line = summary("planar_2r", &edited).unwrap();
    assert!(line.starts_with("snapshot planar_2r: 1 of "), "{line}");
    assert!(line.contains("(gravity_renamed), about 1 lines"), "{line}");
    assert!(summary("no_such_robot", &source)
        .unwrap()
        .contains("new robot"));
}

#[test]
fn a_summary_keeps_constants_signatures_and_counts_and_drops_bodies() {
    let source = generated_source("robots/puma560.yaml");
    let summary = summary_of(&source);
    assert!(
        summary.lines().count() * 10 < source.lines().count(),
        "{summary}"
    );
    assert!(summary.contains("pub const DOF: usize = 6;"), "{summary}");
    assert!(summary.contains("pub const EFFORT_LIMITS"), "{summary}");
    assert!(summary.contains("ZZ1R = ZZ1 + Ia1"), "{summary}");
    let inverse = summary
        .lines()
        .position(|l| l.starts_with("pub fn inverse_dynamics("))
        .unwrap();
    assert!(
        summary
            .lines()
            .nth(inverse - 1)
            .unwrap()
            .contains("Operations: "),
        "{summary}"
    );
    assert!(
        summary
            .lines()
            .nth(inverse)
            .unwrap()
            .ends_with("-> SVector<f64, DOF>"),
        "{summary}"
    );
    assert!(!summary.contains("let "), "a body leaked into the summary");
    assert!(
        summary.contains("impl projdyn::generated::RobotModel<DOF> for Puma560"),
        "{summary}"
    );
}

#[test]
fn the_emitter_writes_for_the_runtime_s_contract() {
    assert_eq!(
        projdyn_codegen::emit::contract::VERSION,
        projdyn::generated::CONTRACT
    );
    let source = generated_source("robots/planar_2r.yaml");
    assert!(
        source.contains("const _: () = assert!(\n    projdyn::generated::CONTRACT == 6,"),
        "{}",
        &source[..600]
    );
}
