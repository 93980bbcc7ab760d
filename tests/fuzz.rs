//! Mutation tests of the front ends: every bundled robot file, every
//! thesis scenario and a samples file for identification, mutated byte by
//! byte, is either accepted or rejected with one line that names the file;
//! nothing panics. excite over options far outside their range ends. The generator's CLI on
//! mutated files exits 0 or 2, and writes nothing when it refuses.

use projdyn_codegen::parse::parse_robot;
use projdyn_scenario::format;
use projdyn_tests::{mutate, workspace};
use std::process::Command;

fn texts(folder: &str) -> Vec<String> {
    let mut files: Vec<_> = std::fs::read_dir(workspace().join(folder))
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
        .collect();
    files.sort();
    files
        .iter()
        .map(|p| std::fs::read_to_string(p).unwrap())
        .filter(|t| !t.contains("\nurdf:"))
        .collect()
}

/// The PHANTOM's samples as `projdyn identify` reads them: the first 300
/// rows of its committed excitation with constant torques added.
fn samples_text() -> String {
    let text = std::fs::read_to_string(
        workspace().join("scenarios/identification/phantom_omni_excitation.csv"),
    )
    .unwrap();
    let mut lines = text.lines();
    let mut out = format!("{},tau1,tau2,tau3\n", lines.next().unwrap());
    for line in lines.take(300) {
        out.push_str(&format!("{line},0.01,0.02,0.005\n"));
    }
    out
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig { cases: 64, failure_persistence: None, ..Default::default() })]

    /// A mutated samples file is read, prepared and fitted, or refused with
    /// one line naming it; nothing panics or hangs (huge values, shuffled
    /// or repeated times, lone CRs, missing columns).
    #[test]
    fn mutated_samples_files_never_panic(seed in proptest::prelude::any::<u64>()) {
        use projdyn_ident::measured::{observations, Preparation};
        let text = mutate(&samples_text(), seed);
        let check = |m: String| {
            proptest::prop_assert!(m.starts_with("mutated.csv") && !m.contains('\n'), "{}", m);
            Ok(())
        };
        match projdyn_input::table::read_table(text.as_bytes(), "mutated.csv", 1 << 24) {
            Err(e) => check(e.to_string())?,
            Ok(table) => match observations::<3>(&table, &Preparation::default()) {
                Err(e) => check(e.to_string())?,
                Ok(prepared) => {
                    let fit = projdyn_ident::identify(&projdyn_robots::phantom_omni::PhantomOmni, &prepared.observations);
                    if let Ok(fit) = fit {
                        proptest::prop_assert!(fit.values.iter().all(|v| v.is_finite()));
                    }
                }
            },
        }
    }

    /// excite over options far outside their range ends at once, with a
    /// trajectory whose period is finite and condition bounded, or an error.
    #[test]
    fn excite_ends_for_any_options(
        log_frequency in -320.0f64..300.0,
        harmonics in 0usize..30,
        samples in 0usize..300,
        seed in proptest::prelude::any::<u64>(),
    ) {
        use projdyn_ident::excite::{excite, ExciteOptions, MAX_CONDITION};
        let options = ExciteOptions {
            harmonics,
            frequency: 10f64.powf(log_frequency),
            iterations: 3,
            samples,
            seed,
            workspace: None,
            links: None,
        };
        let robot = projdyn_robots::phantom_omni::PhantomOmni;
        if let Ok(e) = excite::<
            _,
            3,
            { projdyn_robots::phantom_omni::STANDARD_PARAMETER_COUNT },
            { projdyn_robots::phantom_omni::BASE_PARAMETER_COUNT },
        >(&robot, &options) {
            proptest::prop_assert!(e.period().is_finite() && e.condition <= MAX_CONDITION);
        }
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig { cases: 400, failure_persistence: None, ..Default::default() })]

    /// A mutated DH robot file parses, validates and generates, or is one line naming it.
    #[ignore = "slow tier: cargo test --workspace -- --ignored"]
    #[test]
    fn mutated_robot_files_never_panic(seed in proptest::prelude::any::<u64>(), which in 0usize..6) {
        let robots = texts("robots");
        let text = mutate(&robots[which % robots.len()], seed);
        match parse_robot(&text, "mutated.yaml") {
            Ok((robot, _)) => {
                let chain = projdyn_codegen::parse::dh::chain_from_dh(&robot, "mutated.yaml");
                if let Err(e) = projdyn_codegen::generate_chain(chain) {
                    let m = e.to_string();
                    proptest::prop_assert!(m.starts_with("mutated.yaml") && !m.contains('\n'), "{}", m);
                }
            }
            Err(e) => {
                let m = e.to_string();
                proptest::prop_assert!(m.starts_with("mutated.yaml") && !m.contains('\n'), "{}", m);
            }
        }
    }

    /// A mutated scenario file loads and validates, or is one line naming it.
    #[test]
    fn mutated_scenario_files_never_panic(seed in proptest::prelude::any::<u64>(), which in 0usize..18) {
        let scenarios = texts("scenarios/thesis");
        let text = mutate(&scenarios[which % scenarios.len()], seed);
        if let Err(e) = format::parse(&text, "mutated.yaml", "mutated") {
            let m = e.to_string();
            proptest::prop_assert!(m.starts_with("mutated.yaml") && !m.contains('\n'), "{}", m);
        }
    }
}

/// The CLI on mutated robot files: exit 0 with the module written, or exit 2
/// with one line on stderr and nothing written.
#[ignore = "slow tier: cargo test --workspace -- --ignored"]
#[test]
fn the_generator_cli_on_mutated_files_exits_0_or_2_and_writes_only_on_success() {
    let dir = workspace().join("target/fuzz-cli");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let robots = texts("robots");
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| workspace().join("target"));
    let binary = target.join("debug/projdyn-codegen");
    let built = Command::new(env!("CARGO"))
        .args([
            "build",
            "--quiet",
            "-p",
            "projdyn-codegen",
            "--bin",
            "projdyn-codegen",
        ])
        .current_dir(workspace())
        .status()
        .unwrap();
    assert!(built.success());
    for seed in 0..40u64 {
        let file = dir.join(format!("m{seed}.yaml"));
        let output = dir.join(format!("m{seed}.rs"));
        std::fs::write(&file, mutate(&robots[seed as usize % robots.len()], seed)).unwrap();
        let run = Command::new(&binary)
            .arg("generate")
            .arg(&file)
            .arg("-o")
            .arg(&output)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&run.stderr);
        let errors: Vec<&str> = stderr
            .lines()
            .filter(|l| !l.starts_with("warning: "))
            .collect();
        match run.status.code() {
            Some(0) => assert!(output.exists(), "seed {seed}: exit 0 but no output"),
            Some(2) => {
                assert!(
                    !output.exists(),
                    "seed {seed}: refused but wrote {output:?}"
                );
                assert_eq!(errors.len(), 1, "seed {seed}: {stderr}");
                assert!(
                    errors[0].starts_with(&format!("error: {}", file.display())),
                    "{stderr}"
                );
            }
            code => panic!("seed {seed}: exit {code:?}: {stderr}"),
        }
    }
}
