//! One insta snapshot of each robot's generated source: a change to a model
//! or to the generator shows in `cargo insta review` as a diff of the code.

use projdyn_codegen::{generate_file, Options};
use projdyn_tests::workspace;

fn generated_source(file: &str) -> String {
    match generate_file(&workspace().join(file), file, &Options::default()) {
        Ok(generated) => generated.source,
        Err(e) => unreachable!("bundled robot does not generate: {e}"),
    }
}

macro_rules! snapshot_tests {
    ($robot:ident, $ty:ident, $file:literal) => {
        #[test]
        fn $robot() {
            insta::assert_snapshot!(stringify!($robot), generated_source($file));
        }
    };
}

projdyn_robots::for_each_robot!(snapshot_tests);
