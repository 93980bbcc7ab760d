//! The build-script API end to end, in a process of its own (it sets OUT_DIR):
//! good files are written, every bad one is reported, names are unique.

// Helpers unwrap: a failed set-up is a failed test.
#![allow(clippy::unwrap_used)]

use projdyn_codegen::build::{generate_dir, INDEX_FILE};

const ARM: &str = "name: arm
convention: modified
joints:
  - {name: j1, type: revolute, a: 0, alpha: 0, d: 0, theta: 0, link: {mass: 1, com: [0.1, 0, 0], inertia: [0.01, 0.01, 0.01, 0, 0, 0]}}
";

#[test]
fn a_folder_generates_its_good_files_and_reports_every_bad_one() {
    let root = std::env::temp_dir().join(format!("projdyn-build-api-{}", std::process::id()));
    let (robots, out) = (root.join("robots"), root.join("out"));
    let _ = std::fs::remove_dir_all(&root);
    std::fs::create_dir_all(&robots).unwrap();
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(robots.join("arm.yaml"), ARM).unwrap();
    std::fs::write(robots.join("bad.yaml"), ARM.replace("mass: 1", "mass: -1")).unwrap();
    std::fs::write(robots.join("copy.yaml"), ARM).unwrap();
    std::fs::write(robots.join("notes.txt"), "not a robot").unwrap();
    std::env::set_var("OUT_DIR", &out);
    let error = generate_dir(&robots).unwrap_err();
    assert_eq!(
        error.messages,
        [
            "robots/bad.yaml: joint 1 (j1): link.mass: is negative (-1 kg); a mass must be zero or positive",
            "robots/copy.yaml: name: robot name `arm` is already used by robots/arm.yaml",
        ]
    );
    let written = std::fs::read_to_string(out.join("arm.rs")).unwrap();
    assert!(written.contains("pub struct Arm;"));
    std::fs::remove_file(robots.join("bad.yaml")).unwrap();
    std::fs::remove_file(robots.join("copy.yaml")).unwrap();
    let modules = generate_dir(&robots).unwrap();
    assert_eq!(modules.len(), 1);
    assert_eq!(
        (modules[0].name.as_str(), modules[0].type_name.as_str()),
        ("arm", "Arm")
    );
    assert_eq!(modules[0].file, out.join("arm.rs"));
    // A robot named `robots` (or `index`) is a module like any other, and
    // leaves the index's file alone.
    std::fs::write(out.join(INDEX_FILE), "// the index").unwrap();
    for name in ["robots", "index", "robot_index"] {
        std::fs::write(
            robots.join(format!("{name}.yaml")),
            ARM.replace("name: arm", &format!("name: {name}")),
        )
        .unwrap();
    }
    let modules = generate_dir(&robots).unwrap();
    assert_eq!(modules.len(), 4);
    assert!(modules.iter().all(|m| m.file != out.join(INDEX_FILE)));
    assert_eq!(
        std::fs::read_to_string(out.join(INDEX_FILE)).unwrap(),
        "// the index"
    );
    let _ = std::fs::remove_dir_all(&root);
}
