//! `projdyn-codegen`: generate or check the closed-form dynamics of a robot file.

use projdyn_codegen::{generate_file, write_atomically, Options};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

const HELP: &str = "\
projdyn-codegen: closed-form robot dynamics from a DH table or a URDF file

USAGE:
    projdyn-codegen generate ROBOT [-o FILE.rs] [--strict] [--tip LINK]
    projdyn-codegen check ROBOT [--strict] [--tip LINK]
    projdyn-codegen --help

ROBOT is robot YAML (a DH table, or the URDF form naming a .urdf file) or a
.urdf file itself.

COMMANDS:
    generate   Write the generated Rust module (stdout, or FILE.rs written atomically)
    check      Validate the file and print DOF, convention and each function's operation count

OPTIONS:
    -o, --output FILE   Where `generate` writes (default: stdout)
    --strict            Treat warnings (e.g. inertia triangle-inequality violations) as errors
    --tip LINK          The chain's last link, for a .urdf file (default: its only leaf link)
    -h, --help          Print this help

The format is described in the project's robot-yaml spec. Bad input exits with code 2.
";

/// Exit code for bad input or usage.
const BAD_INPUT: u8 = 2;

struct Command {
    name: String,
    robot: PathBuf,
    output: Option<PathBuf>,
    strict: bool,
    tip: Option<String>,
}

fn parse_arguments(arguments: &[String]) -> Result<Option<Command>, String> {
    let mut name = None;
    let mut robot = None;
    let mut output = None;
    let mut strict = false;
    let mut tip = None;
    let mut rest = arguments.iter();
    while let Some(argument) = rest.next() {
        match argument.as_str() {
            "-h" | "--help" => return Ok(None),
            "--strict" => strict = true,
            "--tip" => match rest.next() {
                Some(link) => tip = Some(link.clone()),
                None => return Err("`--tip` needs a link name".to_string()),
            },
            "-o" | "--output" => match rest.next() {
                Some(file) => output = Some(PathBuf::from(file)),
                None => return Err(format!("`{argument}` needs a file name")),
            },
            flag if flag.starts_with('-') => return Err(format!("unknown option `{flag}`")),
            word if name.is_none() => name = Some(word.to_string()),
            word if robot.is_none() => robot = Some(PathBuf::from(word)),
            word => return Err(format!("unexpected argument `{word}`")),
        }
    }
    let name = name.ok_or("missing command (generate or check)")?;
    if name != "generate" && name != "check" {
        return Err(format!(
            "unknown command `{name}`; expected generate or check"
        ));
    }
    let robot = robot.ok_or_else(|| format!("`{name}` needs a robot file"))?;
    if name == "check" && output.is_some() {
        return Err("`check` writes nothing; `-o` goes with `generate`".to_string());
    }
    Ok(Some(Command {
        name,
        robot,
        output,
        strict,
        tip,
    }))
}

fn run(command: &Command) -> Result<(), (u8, String)> {
    let display = command.robot.display().to_string();
    let options = Options {
        strict: command.strict,
        tip: command.tip.clone(),
    };
    let generated = generate_file(&command.robot, &display, &options)
        .map_err(|e| (BAD_INPUT, e.to_string()))?;
    for warning in &generated.warnings {
        eprintln!("warning: {warning}");
    }
    if command.name == "check" {
        let chain = &generated.chain;
        println!("robot: {}", chain.name);
        println!("dof: {}", chain.dof());
        println!("convention: {}", chain.origin.name());
        println!("operations:");
        for (name, counts) in &generated.counts {
            println!("  {name:<20} {counts} ({} total)", counts.total());
        }
        return Ok(());
    }
    match &command.output {
        None => {
            print!("{}", generated.source);
            Ok(())
        }
        Some(path) => write_atomically(Path::new(path), &generated.source)
            .map_err(|e| (1, format!("{}: cannot write: {e}", path.display()))),
    }
}

fn main() -> ExitCode {
    let arguments: Vec<String> = std::env::args().skip(1).collect();
    let command = match parse_arguments(&arguments) {
        Ok(Some(command)) => command,
        Ok(None) => {
            print!("{HELP}");
            return ExitCode::SUCCESS;
        }
        Err(message) => {
            eprintln!("error: {message}\n\nRun `projdyn-codegen --help` for usage.");
            return ExitCode::from(BAD_INPUT);
        }
    };
    match run(&command) {
        Ok(()) => ExitCode::SUCCESS,
        Err((code, message)) => {
            eprintln!("error: {message}");
            ExitCode::from(code)
        }
    }
}
