//! `projdyn simulate`: runs scenario files (or every `*.yaml` of a folder),
//! writes a CSV and PNG figures per scenario and prints the results table.

use crate::{prepare_output, print_out, remove_unused, USAGE};
use projdyn_input::{write_atomically, AtomicFile};
use projdyn_scenario::record::Sample;
use projdyn_scenario::{plot, report, run, Error, ErrorKind, Recording, Summary};
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// `projdyn simulate`'s arguments.
pub(crate) struct Arguments {
    inputs: Vec<PathBuf>,
    output: PathBuf,
    duration: Option<f64>,
    plots: bool,
}

/// Parses the arguments after `simulate`.
pub(crate) fn arguments(mut args: impl Iterator<Item = String>) -> Result<Arguments, String> {
    let mut parsed = Arguments {
        inputs: vec![],
        output: PathBuf::from("out"),
        duration: None,
        plots: true,
    };
    let mut output_given = false;
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "-o" | "--output" => {
                if std::mem::replace(&mut output_given, true) {
                    return Err("-o is given twice".to_string());
                }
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
    // What a robot file raised that is allowed, as a build of it would say;
    // once, when the controller's `model:` is the plant's own file.
    let mut said: Vec<&String> = Vec::new();
    for warning in scenario
        .robot
        .warnings()
        .iter()
        .chain(scenario.model.warnings())
    {
        if !said.contains(&warning) {
            eprintln!("warning: {display}: {warning}");
            said.push(warning);
        }
    }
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
    let mut warn = |message: &str| eprintln!("warning: {display}: {message}");
    let recording = match run::run_streaming(&scenario, &mut progress, &mut rows, &mut warn) {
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
    // A refused run took no step: it leaves no series and no figures.
    if let Some(why) = &recording.refusal {
        drop(file);
        if new_folder {
            let _ = std::fs::remove_dir(&folder);
        }
        let expected = if scenario.expect_refused {
            ", as the file expects"
        } else {
            ""
        };
        eprintln!("refused{expected}: {display}: {why}");
        return Ok(Summary::of(&recording));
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

/// Runs `projdyn simulate`: exit code 0 if every run met its bounds, 1 if
/// one failed, 2 for bad input.
pub(crate) fn command(args: &Arguments) -> Result<ExitCode, ExitCode> {
    let files = match scenario_files(&args.inputs) {
        Ok(files) => files,
        Err(e) => {
            eprintln!("error: {e}");
            return Ok(ExitCode::from(2));
        }
    };
    let created = match prepare_output(&args.output) {
        Ok(created) => created,
        Err(message) => {
            eprintln!("error: {message}");
            return Ok(ExitCode::from(2));
        }
    };
    let (mut summaries, mut bad_input, mut failed) = (vec![], false, false);
    for file in &files {
        match simulate(file, args) {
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
    if summaries.is_empty() {
        remove_unused(&created);
    } else {
        print_out(&format!(
            "\n{} scenarios; CSV and figures in {}\n",
            summaries.len(),
            args.output.display()
        ))?;
    }
    Ok(if bad_input {
        ExitCode::from(2)
    } else if failed {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    })
}
