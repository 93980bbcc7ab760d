//! Workspace tests: generated code against the numeric reference and the
//! identities of docs/control.md, snapshots of the generated source, bad input, the
//! thesis's printed equations and textbook closed forms.

// Test helpers outside `#[test]` functions unwrap too: a failed set-up is a failed test.
#![allow(clippy::unwrap_used, clippy::panic)]

mod agreement;
mod arms;
mod bad_input;
mod batch;
mod closed_form;
mod closed_loop;
mod contact;
mod controllers;
mod friction;
mod fuzz;
mod generality;
mod identities;
mod limits;
mod no_panic;
mod operations;
mod parameters;
mod passive_arms;
mod payload;
mod projection;
mod scenario_models;
mod scenarios;
mod simulation;
mod single;
mod snapshots;
mod thesis;
mod urdf;

/// Asserts `got` is within `tol` of `reference` (relative, floor 1), naming robot, function, seed and entry.
#[macro_export]
macro_rules! assert_close {
    ($robot:expr, $function:expr, $seed:expr, $got:expr, $reference:expr, $tol:expr) => {{
        // A match keeps the temporaries behind the slices alive.
        match ($got, $reference) {
            (got, reference) => {
        let got: &[f64] = got;
        let reference: &[f64] = reference;
        let (error, entry) = projdyn_tests::relative_error(got, reference);
        assert!(
            error <= $tol,
            "{}: {}: state {}: entry {} differs by {:.3e} (relative, tolerance {:.0e})\n  got       {:?}\n  reference {:?}",
            $robot, $function, $seed, entry, error, $tol, got, reference
        );
            }
        }
    }};
}
