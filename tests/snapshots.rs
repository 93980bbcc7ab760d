//! One insta snapshot of each robot's generated source: a change to a model
//! or to the generator shows in `cargo insta review` as a diff of the code.
//! Before insta's diff, a failing snapshot prints one summary line: the
//! robot, the items that changed and how many lines.

use projdyn_codegen::{generate_file, Options};
use projdyn_tests::workspace;

fn generated_source(file: &str) -> String {
    match generate_file(&workspace().join(file), file, &Options::default()) {
        Ok(generated) => generated.source,
        Err(e) => unreachable!("bundled robot does not generate: {e}"),
    }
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

macro_rules! snapshot_tests {
    ($robot:ident, $ty:ident, $file:literal) => {
        #[test]
        fn $robot() {
            let source = generated_source($file);
            if let Some(line) = summary(stringify!($robot), &source) {
                eprintln!("{line}");
            }
            insta::assert_snapshot!(stringify!($robot), source);
        }
    };
}

projdyn_robots::for_each_robot!(snapshot_tests);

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
