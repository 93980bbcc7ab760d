//! `projdyn simulate`: runs scenario files (or every `*.yaml` of a folder),
//! writes a CSV and PNG figures per scenario and prints the results table.

use projdyn_codegen::{write_atomically, AtomicFile};
use projdyn_scenario::record::Sample;
use projdyn_scenario::{plot, report, run, Error, ErrorKind, Recording, Summary};
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

const USAGE: &str = "usage: projdyn simulate <scenario.yaml | folder>... [-o <output folder>] [--duration <s>] [--no-plots]
       projdyn identify <robot> <samples.csv> [-o <output folder>] [--cutoff <Hz>] [--decimate <k>]
                        [--torque-lag <s>] [--validate <other samples.csv>]
       projdyn excite <robot> [-o <trajectory.csv>] [--harmonics <h>] [--frequency <Hz>] [--iterations <n>] [--seed <s>]

  simulate: runs each scenario, writes <output>/<scenario>/series.csv and its PNG
  figures, <output>/results.md, and prints the results table. Output defaults to `out`.
  --duration caps every run at that many simulated seconds.
  Exit code: 0 all ran and met their bounds, 1 a run failed or missed a bound, 2 bad input.

  identify: fits a bundled robot's base parameters to measured torques (weighted
  least squares); the CSV has columns t, q1.., tau1.. and optionally qd1.., qdd1..
  (else estimated: zero-phase low-pass at --cutoff, 10 Hz, and central differences,
  then every k = floor(0.4 fs / fc)-th sample kept unless --decimate says).
  --torque-lag: the torques belong to the motion that long before (negative: after;
  -T/2 for torques held over a control period T from their sample's time).
  --validate: the fit's torque prediction error per joint on other samples.
  Writes <output>/identified.yaml and <output>/prediction.png (default out/identify)
  and prints the parameters with their relative standard deviations.
  Exit code: 0 fitted, 2 bad input or data that cannot be fitted.

  excite: a finite Fourier series per joint (5 harmonics of 0.1 Hz by default)
  optimised for the condition number of the base observation matrix, within the
  robot's position, speed and effort limits; writes t, q, qd, qdd at 100 Hz over
  one period (default out/excitation.csv) and prints its condition number.";

struct Arguments {
    inputs: Vec<PathBuf>,
    output: PathBuf,
    duration: Option<f64>,
    plots: bool,
}

/// `projdyn identify`'s arguments.
struct IdentifyArguments {
    robot: String,
    samples: PathBuf,
    output: PathBuf,
    preparation: projdyn_scenario::measured::Preparation,
    /// Other samples to check the fit's torque prediction on.
    validation: Option<PathBuf>,
}

/// `projdyn excite`'s arguments.
struct ExciteArguments {
    robot: String,
    output: PathBuf,
    options: projdyn_scenario::excite::ExciteOptions,
}

/// What the command line asks for.
enum Request {
    Excite(ExciteArguments),
    Simulate(Arguments),
    Identify(IdentifyArguments),
    /// `--help` or `--version`: print this and exit 0.
    Print(String),
}

fn arguments() -> Result<Request, String> {
    let mut args = std::env::args().skip(1);
    match args.next().as_deref() {
        Some("simulate") => {}
        Some("identify") => return identify_arguments(args).map(Request::Identify),
        Some("excite") => return excite_arguments(args).map(Request::Excite),
        Some("-h" | "--help") => return Ok(Request::Print(format!("{USAGE}\n"))),
        Some("-V" | "--version") => {
            return Ok(Request::Print(format!(
                "projdyn {}\n",
                env!("CARGO_PKG_VERSION")
            )))
        }
        None => return Err(USAGE.to_string()),
        Some(other) => return Err(format!("unknown command `{other}`\n{USAGE}")),
    }
    let mut parsed = Arguments {
        inputs: vec![],
        output: PathBuf::from("out"),
        duration: None,
        plots: true,
    };
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "-o" | "--output" => {
                parsed.output = args.next().map(PathBuf::from).ok_or("-o needs a folder")?
            }
            "--duration" => {
                let value = args.next().ok_or("--duration needs a number of seconds")?;
                let seconds: f64 = value
                    .parse()
                    .map_err(|_| format!("--duration: `{value}` is not a number of seconds"))?;
                if !(seconds.is_finite() && seconds > 0.0) {
                    return Err(format!("--duration must be positive (got {value})"));
                }
                parsed.duration = Some(seconds);
            }
            "--no-plots" => parsed.plots = false,
            "-h" | "--help" => return Ok(Request::Print(format!("{USAGE}\n"))),
            flag if flag.starts_with('-') => {
                return Err(format!("unknown option `{flag}`\n{USAGE}"))
            }
            path => parsed.inputs.push(PathBuf::from(path)),
        }
    }
    if parsed.inputs.is_empty() {
        return Err(format!("no scenario given\n{USAGE}"));
    }
    Ok(Request::Simulate(parsed))
}

fn identify_arguments(mut args: impl Iterator<Item = String>) -> Result<IdentifyArguments, String> {
    let mut positional = vec![];
    let mut parsed = IdentifyArguments {
        robot: String::new(),
        samples: PathBuf::new(),
        output: PathBuf::from("out/identify"),
        preparation: projdyn_scenario::measured::Preparation::default(),
        validation: None,
    };
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "-o" | "--output" => {
                parsed.output = args.next().map(PathBuf::from).ok_or("-o needs a folder")?
            }
            "--cutoff" => {
                parsed.preparation.cutoff = number(
                    &arg,
                    args.next(),
                    |f: &f64| f.is_finite() && *f > 0.0,
                    "a positive number of Hz",
                )?
            }
            "--decimate" => {
                parsed.preparation.decimate = Some(number(
                    &arg,
                    args.next(),
                    |k: &usize| *k >= 1,
                    "a whole number from 1",
                )?)
            }
            "--validate" => {
                parsed.validation = Some(
                    args.next()
                        .map(PathBuf::from)
                        .ok_or("--validate needs a samples file")?,
                )
            }
            "--torque-lag" => {
                parsed.preparation.torque_lag = number(
                    &arg,
                    args.next(),
                    |s: &f64| s.is_finite(),
                    "a number of seconds (negative: the torque leads)",
                )?
            }
            flag if flag.starts_with('-') => {
                return Err(format!("unknown option `{flag}`\n{USAGE}"))
            }
            value => positional.push(value.to_string()),
        }
    }
    match positional.as_slice() {
        [robot, samples] => {
            parsed.robot = robot.clone();
            parsed.samples = PathBuf::from(samples);
            Ok(parsed)
        }
        _ => Err(format!(
            "identify needs a robot and a samples file\n{USAGE}"
        )),
    }
}

/// `value` of `flag` parsed, or a message naming what is valid.
fn number<T: std::str::FromStr>(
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

fn excite_arguments(mut args: impl Iterator<Item = String>) -> Result<ExciteArguments, String> {
    let mut robot = None;
    let mut parsed = ExciteArguments {
        robot: String::new(),
        output: PathBuf::from("out/excitation.csv"),
        options: projdyn_scenario::excite::ExciteOptions::default(),
    };
    while let Some(arg) = args.next() {
        let o = &mut parsed.options;
        match arg.as_str() {
            "-o" | "--output" => {
                parsed.output = args.next().map(PathBuf::from).ok_or("-o needs a file")?
            }
            "--harmonics" => {
                o.harmonics = number(
                    &arg,
                    args.next(),
                    |h: &usize| (1..=20).contains(h),
                    "a whole number from 1 to 20",
                )?
            }
            "--frequency" => {
                o.frequency = number(
                    &arg,
                    args.next(),
                    |f: &f64| f.is_finite() && *f > 0.0,
                    "a positive number of Hz",
                )?
            }
            "--iterations" => {
                o.iterations = number(
                    &arg,
                    args.next(),
                    |n: &usize| *n <= 100_000,
                    "a whole number up to 100000",
                )?
            }
            "--seed" => o.seed = number(&arg, args.next(), |_: &u64| true, "a whole number")?,
            flag if flag.starts_with('-') => {
                return Err(format!("unknown option `{flag}`\n{USAGE}"))
            }
            value if robot.is_none() => robot = Some(value.to_string()),
            value => {
                return Err(format!(
                    "excite takes one robot (got `{value}` too)\n{USAGE}"
                ))
            }
        }
    }
    parsed.robot = robot.ok_or(format!("excite needs a robot\n{USAGE}"))?;
    Ok(parsed)
}

/// Runs `projdyn excite`: exit code 0, or 2 with one line.
fn excite_command(args: &ExciteArguments) -> Result<ExitCode, ExitCode> {
    let excited = match projdyn_scenario::excite_command::run(&args.robot, &args.options) {
        Ok(excited) => excited,
        Err(e) => {
            eprintln!("error: {e}");
            return Ok(ExitCode::from(2));
        }
    };
    if let Some(folder) = args.output.parent().filter(|p| !p.as_os_str().is_empty()) {
        if let Err(message) = prepare_output(folder) {
            eprintln!("error: {message}");
            return Ok(ExitCode::from(2));
        }
    }
    if let Err(e) = write_atomically(&args.output, &excited.csv) {
        eprintln!("error: {}: {e}", args.output.display());
        return Ok(ExitCode::FAILURE);
    }
    print_out(&excited.summary)?;
    print_out(&format!("written: {}\n", args.output.display()))?;
    Ok(ExitCode::SUCCESS)
}

/// Runs `projdyn identify`: exit code 0, or 2 with one line.
fn identify_command(args: &IdentifyArguments) -> Result<ExitCode, ExitCode> {
    if let Err(message) = prepare_output(&args.output) {
        eprintln!("error: {message}");
        return Ok(ExitCode::from(2));
    }
    let identified = match projdyn_scenario::identify_command::run(
        &args.robot,
        &args.samples,
        args.validation.as_deref(),
        &args.preparation,
    ) {
        Ok(identified) => identified,
        Err(e) => {
            eprintln!("error: {e}");
            return Ok(ExitCode::from(if e.is_bad_input() { 2 } else { 1 }));
        }
    };
    for (name, contents) in [
        ("identified.yaml", identified.yaml.into_bytes()),
        ("prediction.png", identified.figure),
    ] {
        let path = args.output.join(name);
        if let Err(e) = write_atomically(&path, contents) {
            eprintln!("error: {}: {e}", path.display());
            return Ok(ExitCode::FAILURE);
        }
    }
    print_out(&identified.table)?;
    print_out(&format!(
        "\nwritten: {}\n",
        args.output.join("identified.yaml").display()
    ))?;
    Ok(ExitCode::SUCCESS)
}

/// Writes to stdout. A closed pipe (`| head`) ends the program quietly with
/// success; any other failure is an error naming stdout.
fn print_out(text: &str) -> Result<(), ExitCode> {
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

/// The output folder, made and found writable before any run starts.
fn prepare_output(folder: &Path) -> Result<(), String> {
    if folder.exists() && !folder.is_dir() {
        return Err(format!(
            "{}: the output (-o) is a file; it must be a folder",
            folder.display()
        ));
    }
    std::fs::create_dir_all(folder).map_err(|e| format!("{}: {e}", folder.display()))?;
    let probe = folder.join(format!(".projdyn-write-test.{}", std::process::id()));
    std::fs::write(&probe, b"")
        .and_then(|()| std::fs::remove_file(&probe))
        .map_err(|e| format!("{}: cannot write into it: {e}", folder.display()))
}

/// The scenario files named by `inputs`, folders expanded to their `*.yaml`, sorted.
fn scenario_files(inputs: &[PathBuf]) -> Result<Vec<PathBuf>, Error> {
    let mut files = vec![];
    for input in inputs {
        if input.is_dir() {
            let entries = std::fs::read_dir(input).map_err(|e| {
                Error::at(
                    &input.display().to_string(),
                    "",
                    ErrorKind::Read(e.to_string()),
                )
            })?;
            let mut found: Vec<PathBuf> = entries
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == "yaml" || x == "yml"))
                .collect();
            found.sort();
            if found.is_empty() {
                return Err(Error::invalid(
                    &input.display().to_string(),
                    "",
                    "folder holds no .yaml scenario",
                ));
            }
            files.extend(found);
        } else {
            files.push(input.clone());
        }
    }
    Ok(files)
}

fn io_error(path: &Path, e: std::io::Error) -> Error {
    Error::at(
        &path.display().to_string(),
        "",
        ErrorKind::Write(e.to_string()),
    )
}

/// Loads, runs and writes one scenario.
fn simulate(file: &Path, args: &Arguments) -> Result<Summary, Error> {
    let display = file.display().to_string();
    let mut scenario = projdyn_scenario::load(file, &display)?;
    if let Some(cap) = args.duration {
        if cap < scenario.duration {
            scenario.settle *= cap / scenario.duration;
            scenario.duration = cap;
        }
    }
    let started = Instant::now();
    let interactive = std::io::stderr().is_terminal();
    let mut progress = |fraction: f64| {
        // A bar only once a run has taken a second: short runs stay quiet.
        if interactive && started.elapsed().as_secs_f64() > 1.0 {
            let filled = (fraction * 30.0) as usize;
            eprint!(
                "\r{:24} [{}{}] {:3.0}%",
                scenario.name,
                "#".repeat(filled),
                " ".repeat(30 - filled.min(30)),
                fraction * 100.0
            );
            let _ = std::io::stderr().flush();
        }
    };
    let folder = args.output.join(&scenario.name);
    let new_folder = !folder.exists();
    std::fs::create_dir_all(&folder).map_err(|e| io_error(&folder, e))?;
    // The CSV is written as the run goes, and appears only if the run ends.
    let csv = folder.join("series.csv");
    let file = AtomicFile::create(&csv).map_err(|e| io_error(&csv, e))?;
    let mut file = std::io::BufWriter::new(file);
    let mut written: std::io::Result<bool> = Ok(false);
    let mut rows = |recording: &Recording, sample: &Sample| {
        if let Ok(started) = &written {
            let header = (!*started).then(|| format!("{}\n", recording.csv_header()));
            let line = Recording::csv_row(sample);
            written = header
                .map_or(Ok(()), |h| file.write_all(h.as_bytes()))
                .and_then(|()| file.write_all(line.as_bytes()))
                .map(|()| true);
        }
    };
    let recording = match run::run_streaming(&scenario, &mut progress, &mut rows) {
        Ok(recording) => recording,
        Err(e) => {
            // Nothing of a failed run stays: its CSV was never put in place.
            drop(file);
            if new_folder {
                let _ = std::fs::remove_dir(&folder);
            }
            return Err(e);
        }
    };
    if interactive && started.elapsed().as_secs_f64() > 1.0 {
        eprintln!();
    }
    if let Some(q) = &recording.projected_start {
        let given: Vec<String> = scenario.q0.iter().map(|v| format!("{v:.4}")).collect();
        let moved: Vec<String> = q.iter().map(|v| format!("{v:.4}")).collect();
        eprintln!(
            "note: {display}: initial.q lies off the constraint; the run starts from its projection [{}] (given [{}])",
            moved.join(", "),
            given.join(", ")
        );
    }
    written.map_err(|e| io_error(&csv, e))?;
    let file = file
        .into_inner()
        .map_err(|e| io_error(&csv, e.into_error()))?;
    file.commit().map_err(|e| io_error(&csv, e))?;
    if args.plots {
        let figures = plot::figures(&recording).map_err(|e| {
            Error::at(
                &display,
                "",
                ErrorKind::Write(format!("plotting failed: {e}")),
            )
        })?;
        for (stem, png) in figures {
            let path = folder.join(format!("{stem}.png"));
            write_atomically(&path, png).map_err(|e| io_error(&path, e))?;
        }
    }
    Ok(Summary::of(&recording))
}

fn main() -> ExitCode {
    match run_command() {
        Ok(code) | Err(code) => code,
    }
}

fn run_command() -> Result<ExitCode, ExitCode> {
    let args = match arguments() {
        Ok(Request::Simulate(args)) => args,
        Ok(Request::Identify(args)) => return identify_command(&args),
        Ok(Request::Excite(args)) => return excite_command(&args),
        Ok(Request::Print(text)) => {
            print_out(&text)?;
            return Ok(ExitCode::SUCCESS);
        }
        Err(message) => {
            eprintln!("{message}");
            return Ok(ExitCode::from(2));
        }
    };
    let files = match scenario_files(&args.inputs) {
        Ok(files) => files,
        Err(e) => {
            eprintln!("error: {e}");
            return Ok(ExitCode::from(2));
        }
    };
    if let Err(message) = prepare_output(&args.output) {
        eprintln!("error: {message}");
        return Ok(ExitCode::from(2));
    }
    let (mut summaries, mut bad_input, mut failed) = (vec![], false, false);
    for file in &files {
        match simulate(file, &args) {
            Ok(summary) => {
                if let Some(why) = &summary.failure {
                    eprintln!("failed: {}: {why}", file.display());
                }
                failed |= summary.bounds_met == Some(false);
                summaries.push(summary);
            }
            Err(e) => {
                eprintln!("error: {e}");
                bad_input |= e.is_bad_input();
                failed = true;
            }
        }
    }
    // Only runs that produced figures make a table; without any, the
    // previous results.md stays as it was.
    if !summaries.is_empty() {
        let mut table = report::table(&summaries);
        let compared = report::comparison_table(&summaries);
        if !compared.is_empty() {
            table.push_str("\nAgainst the thesis's numbers:\n\n");
            table.push_str(&compared);
        }
        print_out(&table)?;
        let results = args.output.join("results.md");
        if let Err(e) = write_atomically(&results, &table) {
            eprintln!("error: {}: {e}", results.display());
            failed = true;
        }
    }
    print_out(&format!(
        "\n{} scenarios; CSV and figures in {}\n",
        summaries.len(),
        args.output.display()
    ))?;
    Ok(if bad_input {
        ExitCode::from(2)
    } else if failed {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    })
}
