//! `projdyn simulate`: runs scenario files (or every `*.yaml` of a folder),
//! writes a CSV and PNG figures per scenario and prints the results table.

use projdyn_codegen::write_atomically;
use projdyn_scenario::{plot, report, run, Error, ErrorKind, Summary};
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

const USAGE: &str = "usage: projdyn simulate <scenario.yaml | folder>... [-o <output folder>] [--duration <s>] [--no-plots]

  Runs each scenario, writes <output>/<scenario>/series.csv and its PNG figures,
  <output>/results.md, and prints the results table. Output defaults to `out`.
  --duration caps every run at that many simulated seconds.
  Exit code: 0 all ran and met their bounds, 1 a run failed or missed a bound, 2 bad input.";

struct Arguments {
    inputs: Vec<PathBuf>,
    output: PathBuf,
    duration: Option<f64>,
    plots: bool,
}

fn arguments() -> Result<Arguments, String> {
    let mut args = std::env::args().skip(1);
    match args.next().as_deref() {
        Some("simulate") => {}
        Some("-h" | "--help") | None => return Err(USAGE.to_string()),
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
            "-h" | "--help" => return Err(USAGE.to_string()),
            flag if flag.starts_with('-') => {
                return Err(format!("unknown option `{flag}`\n{USAGE}"))
            }
            path => parsed.inputs.push(PathBuf::from(path)),
        }
    }
    if parsed.inputs.is_empty() {
        return Err(format!("no scenario given\n{USAGE}"));
    }
    Ok(parsed)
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
    let recording = run::run(&scenario, &mut progress)?;
    if interactive && started.elapsed().as_secs_f64() > 1.0 {
        eprintln!();
    }
    let folder = args.output.join(&scenario.name);
    std::fs::create_dir_all(&folder).map_err(|e| io_error(&folder, e))?;
    let csv = folder.join("series.csv");
    write_atomically(&csv, recording.csv()).map_err(|e| io_error(&csv, e))?;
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
    let args = match arguments() {
        Ok(args) => args,
        Err(message) => {
            eprintln!("{message}");
            return ExitCode::from(2);
        }
    };
    let files = match scenario_files(&args.inputs) {
        Ok(files) => files,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let (mut summaries, mut bad_input, mut failed) = (vec![], false, false);
    for file in &files {
        match simulate(file, &args) {
            Ok(summary) => {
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
    let table = report::table(&summaries);
    if !summaries.is_empty() {
        print!("{table}");
    }
    let results = args.output.join("results.md");
    if let Err(e) =
        std::fs::create_dir_all(&args.output).and_then(|_| write_atomically(&results, &table))
    {
        eprintln!("error: {}: {e}", results.display());
        failed = true;
    }
    println!(
        "\n{} scenarios; CSV and figures in {}",
        summaries.len(),
        args.output.display()
    );
    if bad_input {
        ExitCode::from(2)
    } else if failed {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}
