//! `projdyn`: the command line over the scenario runner and identification.
//!
//! | command | module | what |
//! |---|---|---|
//! | `simulate` | [`simulate`] | runs scenario files: CSV, PNG figures, the results table |
//! | `identify` | [`identify`] | a robot's base parameters fitted to measured torques |
//! | `excite` | [`excite`] | an excitation trajectory for identification |
//! | `eval` | [`eval`] | any function's values at the states of a CSV |
//!
//! Bad input ends with one line on stderr and exit code 2.

mod eval;
mod excite;
mod identify;
mod robots;
mod simulate;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

pub(crate) const USAGE: &str = "usage: projdyn simulate <scenario.yaml | folder>... [-o <output folder>] [--duration <s>] [--no-plots]
       projdyn identify <robot | robot file> <samples.csv> [--tip <link>] [-o <output folder>] [--cutoff <Hz>] [--decimate <k>]
                        [--torque-lag <s>] [--reversal-window <s>] [--validate <other samples.csv>] [--payload | --physical]
       projdyn excite <robot | robot file> [--tip <link>] [-o <trajectory.csv>] [--harmonics <h>] [--frequency <Hz>] [--iterations <n>] [--seed <s>]
                      [--box <xmin,ymin,zmin,xmax,ymax,zmax>] [--above <z>] [--links <all | i,j,..>]
       projdyn eval <robot | robot file> --function <name> [--tip <link>] < states.csv > values.csv

  simulate: runs each scenario, writes <output>/<scenario>/series.csv and its PNG
  figures, <output>/results.md, and prints the results table. Output defaults to `out`.
  --duration caps every run at that many simulated seconds.
  Exit code: 0 all ran and met their bounds, 1 a run failed or missed a bound, 2 bad input.

  A robot is a bundled robot's name or a robot file (YAML of either form, or a URDF
  with --tip), compiled at run time with no rebuild (up to 12 joints for identify
  and excite).

  identify: fits a robot's base parameters to measured torques (weighted
  least squares); the CSV has columns t, q1.., tau1.. and optionally qd1.., qdd1..
  (else estimated: zero-phase low-pass at --cutoff, 10 Hz, and central differences,
  then every k = floor(0.4 fs / fc)-th sample kept unless --decimate says).
  --torque-lag: the torques belong to the motion that long before (negative: after;
  -T/2 for torques held over a control period T from their sample's time).
  --reversal-window: each joint's rows within that long of a sign change of its qd
  are left out (sticking, and the low-passed Coulomb step); 1 / cutoff by default
  where qd is estimated, 0 (only where qd is zero) where it is given.
  --validate: the fit's torque prediction error per joint on other samples.
  --payload: fits instead the 10 parameters of a payload on the tool (mass, centre
  of mass, inertia), the robot's own parameters as its file has them; writes
  <output>/payload.yaml.
  --physical: also the physically consistent standard parameters nearest the fit
  (every body's pseudo-inertia positive definite, armature and friction positive;
  the robot file's values decide what the data cannot see), written as a robot
  file, <output>/physical.yaml and the physical.urdf it names, that the generator
  and the run-time loader read as they are; prints how far they are from the fit.
  Writes <output>/identified.yaml and <output>/prediction.png (default out/identify)
  and prints the parameters with their relative standard deviations.
  Exit code: 0 fitted, 2 bad input or data that cannot be fitted.

  excite: a finite Fourier series per joint (5 harmonics of 0.1 Hz by default)
  optimised for the condition number of the base observation matrix, within the
  robot's position, speed and effort limits; writes t, q, qd, qdd at 100 Hz over
  one period (default out/excitation.csv) and prints its condition number.
  --box, --above: the tool's origin keeps inside that box of the base frame (m), or
  above that height (a table); the summary says what the bound costs in condition.
  --links: the origins of those links' frames (1-based, or all) keep inside it too
  (an elbow above the table).

  eval: a function's values at each state of a CSV read from standard input,
  whose header names q1..qN, qd1..qN, qdd1..qN or tau1..tauN as the function
  needs; writes a CSV with the header out1..outK, one row per state, the result
  flattened row by row (a result's parts one after the other). The robot is a
  bundled robot's name, or a robot file (YAML, or a URDF with --tip) compiled at
  run time, no rebuild. Functions: forward_kinematics, jacobian, jacobian_dot_qd,
  mass_matrix, coriolis, gravity, friction, dynamics, kinematics, inverse_dynamics,
  mass_matrix_inverse, forward_dynamics, jacobian_derivative,
  inverse_dynamics_derivatives, forward_dynamics_derivatives, regressor,
  base_regressor, payload_regressor.";

/// What the command line asks for.
enum Request {
    Excite(excite::Arguments),
    Eval(eval::Arguments),
    Simulate(simulate::Arguments),
    Identify(identify::Arguments),
    /// `--help` or `--version`: print this and exit 0.
    Print(String),
}

fn arguments() -> Result<Request, String> {
    let mut args = std::env::args().skip(1);
    let command = args.next();
    let rest: Vec<String> = args.collect();
    // `projdyn <command> --help` prints the usage, whatever else it is given.
    if command.is_some() && rest.iter().any(|a| a == "-h" || a == "--help") {
        return Ok(Request::Print(format!("{USAGE}\n")));
    }
    let args = rest.into_iter();
    match command.as_deref() {
        Some("simulate") => simulate::arguments(args).map(Request::Simulate),
        Some("identify") => identify::arguments(args).map(Request::Identify),
        Some("excite") => excite::arguments(args).map(Request::Excite),
        Some("eval") => eval::arguments(args).map(Request::Eval),
        Some("-h" | "--help") => Ok(Request::Print(format!("{USAGE}\n"))),
        Some("-V" | "--version") => Ok(Request::Print(format!(
            "projdyn {}\n",
            env!("CARGO_PKG_VERSION")
        ))),
        None => Err(USAGE.to_string()),
        Some(other) => Err(format!("unknown command `{other}`\n{USAGE}")),
    }
}

/// `value` of `flag` parsed, or a message naming what is valid.
pub(crate) fn number<T: std::str::FromStr>(
    flag: &str,
    value: Option<String>,
    valid: impl Fn(&T) -> bool,
    what: &str,
) -> Result<T, String> {
    let value = value.ok_or(format!("{flag} needs {what}"))?;
    value
        .parse()
        .ok()
        .filter(valid)
        .ok_or(format!("{flag} must be {what} (got {value})"))
}

/// Writes to stdout. A closed pipe (`| head`) ends the program quietly with
/// success; any other failure is an error naming stdout.
pub(crate) fn print_out(text: &str) -> Result<(), ExitCode> {
    let mut stdout = std::io::stdout().lock();
    match stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
    {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Err(ExitCode::SUCCESS),
        Err(e) => {
            eprintln!("error: cannot write to standard output: {e}");
            Err(ExitCode::FAILURE)
        }
    }
}

/// The output folder, made and found writable before any run starts;
/// the folders this made, outermost first (for [`remove_unused`]).
pub(crate) fn prepare_output(folder: &Path) -> Result<Vec<PathBuf>, String> {
    if folder.exists() && !folder.is_dir() {
        return Err(format!(
            "{}: the output (-o) is a file; it must be a folder",
            folder.display()
        ));
    }
    let mut missing: Vec<PathBuf> = folder
        .ancestors()
        .take_while(|a| !a.as_os_str().is_empty() && !a.exists())
        .map(Path::to_path_buf)
        .collect();
    missing.reverse();
    std::fs::create_dir_all(folder).map_err(|e| format!("{}: {e}", folder.display()))?;
    let probe = folder.join(format!(".projdyn-write-test.{}", std::process::id()));
    std::fs::write(&probe, b"")
        .and_then(|()| std::fs::remove_file(&probe))
        .map_err(|e| format!("{}: cannot write into it: {e}", folder.display()))?;
    Ok(missing)
}

/// Removes the folders [`prepare_output`] made that are still empty (no
/// run wrote anything), innermost first: bad input leaves no folder behind.
pub(crate) fn remove_unused(created: &[PathBuf]) {
    for folder in created.iter().rev() {
        // Fails, harmlessly, on a folder something was written into.
        if std::fs::remove_dir(folder).is_err() {
            break;
        }
    }
}

fn main() -> ExitCode {
    // Ctrl-C exits without destructors: remove the temporaries of files
    // being written first, so an interrupted run leaves the user's folder
    // as it was (128 + SIGINT, as a shell reports it).
    let _ = ctrlc::set_handler(|| {
        projdyn_input::atomic::remove_pending();
        std::process::exit(130);
    });
    match run_command() {
        Ok(code) | Err(code) => code,
    }
}

fn run_command() -> Result<ExitCode, ExitCode> {
    match arguments() {
        Ok(Request::Simulate(args)) => simulate::command(&args),
        Ok(Request::Identify(args)) => identify::command(&args),
        Ok(Request::Excite(args)) => excite::command(&args),
        Ok(Request::Eval(args)) => eval::command(&args),
        Ok(Request::Print(text)) => {
            print_out(&text)?;
            Ok(ExitCode::SUCCESS)
        }
        Err(message) => {
            eprintln!("{message}");
            Ok(ExitCode::from(2))
        }
    }
}
