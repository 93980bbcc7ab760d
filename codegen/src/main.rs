//! `projdyn-codegen`: generate or check the closed-form dynamics of a robot file.

use projdyn_codegen::{generate_file, write_atomically, Generated, Options};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

const HELP: &str = "\
projdyn-codegen: closed-form robot dynamics from a DH table or a URDF file

USAGE:
    projdyn-codegen generate ROBOT [-o FILE.rs] [--strict] [--tip LINK]
    projdyn-codegen check ROBOT... [--strict] [--tip LINK]
    projdyn-codegen --help | --version

ROBOT is robot YAML (a DH table, or the URDF form naming a .urdf file) or a
.urdf file itself.

COMMANDS:
    generate   Write the generated Rust module (stdout, or FILE.rs written atomically)
    check      Validate each file; one file prints DOF, convention and each
               function's operation count, several print one line each

OPTIONS:
    -o, --output FILE   Where `generate` writes (default: stdout)
    --strict            Treat warnings (e.g. inertia triangle-inequality violations) as errors
    --tip LINK          The chain's last link, for a .urdf file (default: its only leaf link)
    -h, --help          Print this help
    -V, --version       Print the version

The robot format is described in docs/robot-format.md of the projdyn
repository. Bad input exits with code 2.
";

/// Exit code for bad input or usage.
const BAD_INPUT: u8 = 2;

struct Command {
    name: String,
    robots: Vec<PathBuf>,
    output: Option<PathBuf>,
    options: Options,
}

/// What the command line asks for.
enum Request {
    Run(Command),
    /// `--help` or `--version`: print this and exit 0.
    Print(String),
}

fn parse_arguments(arguments: &[String]) -> Result<Request, String> {
    let mut name = None;
    let mut robots = Vec::new();
    let mut output = None;
    let mut options = Options::default();
    let mut rest = arguments.iter();
    while let Some(argument) = rest.next() {
        match argument.as_str() {
            "-h" | "--help" => return Ok(Request::Print(HELP.to_string())),
            "-V" | "--version" => {
                let version = format!("projdyn-codegen {}\n", env!("CARGO_PKG_VERSION"));
                return Ok(Request::Print(version));
            }
            "--strict" => options.strict = true,
            "--tip" => match rest.next() {
                Some(link) => options.tip = Some(link.clone()),
                None => return Err("`--tip` needs a link name".to_string()),
            },
            "-o" | "--output" => match rest.next() {
                Some(file) => output = Some(PathBuf::from(file)),
                None => return Err(format!("`{argument}` needs a file name")),
            },
            flag if flag.starts_with('-') => return Err(format!("unknown option `{flag}`")),
            word if name.is_none() => name = Some(word.to_string()),
            word => robots.push(PathBuf::from(word)),
        }
    }
    let name = name.ok_or("missing command (generate or check)")?;
    if name != "generate" && name != "check" {
        return Err(format!(
            "unknown command `{name}`; expected generate or check"
        ));
    }
    if robots.is_empty() {
        return Err(format!("`{name}` needs a robot file"));
    }
    if name == "generate" && robots.len() > 1 {
        return Err("`generate` takes one robot file".to_string());
    }
    if name == "check" && output.is_some() {
        return Err("`check` writes nothing; `-o` goes with `generate`".to_string());
    }
    Ok(Request::Run(Command {
        name,
        robots,
        output,
        options,
    }))
}

/// Why the program stops early: a closed pipe (quietly, success) or an error.
enum Stop {
    ClosedPipe,
    Failed(u8, String),
}

/// Writes to stdout; a reader that went away (`| head`) is not an error.
fn print_out(text: &str) -> Result<(), Stop> {
    let mut stdout = std::io::stdout().lock();
    match stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
    {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Err(Stop::ClosedPipe),
        Err(e) => Err(Stop::Failed(
            1,
            format!("cannot write to standard output: {e}"),
        )),
    }
}

fn generate(path: &Path, options: &Options) -> Result<Generated, Stop> {
    let display = path.display().to_string();
    let generated = generate_file(path, &display, options)
        .map_err(|e| Stop::Failed(BAD_INPUT, e.to_string()))?;
    for warning in &generated.warnings {
        eprintln!("warning: {warning}");
    }
    Ok(generated)
}

/// The summary of one robot: DOF, convention and each function's operations.
fn summary(generated: &Generated) -> String {
    let chain = &generated.chain;
    let mut text = format!(
        "robot: {}\ndof: {}\nconvention: {}\noperations:\n",
        chain.name,
        chain.dof(),
        chain.origin.name()
    );
    for (name, counts) in &generated.counts {
        text.push_str(&format!(
            "  {name:<20} {counts} ({} total)\n",
            counts.total()
        ));
    }
    text
}

/// `check` of several files: one line each, every file checked; the first
/// bad one sets the exit code.
fn check_all(command: &Command) -> Result<(), Stop> {
    let mut failure = None;
    for path in &command.robots {
        match generate(path, &command.options) {
            Ok(generated) => {
                let chain = &generated.chain;
                let total: usize = generated.counts.iter().map(|(_, c)| c.total()).sum();
                print_out(&format!(
                    "{}: ok: {} ({} DOF, {}), {total} operations in all\n",
                    path.display(),
                    chain.name,
                    chain.dof(),
                    chain.origin.name()
                ))?;
            }
            Err(Stop::Failed(code, message)) => {
                eprintln!("error: {message}");
                failure.get_or_insert(code);
            }
            Err(stop) => return Err(stop),
        }
    }
    match failure {
        None => Ok(()),
        Some(code) => Err(Stop::Failed(code, String::new())),
    }
}

fn run(command: &Command) -> Result<(), Stop> {
    if command.name == "check" && command.robots.len() > 1 {
        return check_all(command);
    }
    let generated = generate(&command.robots[0], &command.options)?;
    if command.name == "check" {
        return print_out(&summary(&generated));
    }
    match &command.output {
        None => print_out(&generated.source),
        Some(path) => write_atomically(path, &generated.source)
            .map_err(|e| Stop::Failed(1, format!("{}: cannot write: {e}", path.display()))),
    }
}

fn main() -> ExitCode {
    let arguments: Vec<String> = std::env::args().skip(1).collect();
    let command = match parse_arguments(&arguments) {
        Ok(Request::Run(command)) => command,
        Ok(Request::Print(text)) => {
            return match print_out(&text) {
                Ok(()) | Err(Stop::ClosedPipe) => ExitCode::SUCCESS,
                Err(Stop::Failed(code, message)) => {
                    eprintln!("error: {message}");
                    ExitCode::from(code)
                }
            };
        }
        Err(message) => {
            eprintln!("error: {message}\n\nRun `projdyn-codegen --help` for usage.");
            return ExitCode::from(BAD_INPUT);
        }
    };
    match run(&command) {
        Ok(()) | Err(Stop::ClosedPipe) => ExitCode::SUCCESS,
        Err(Stop::Failed(code, message)) => {
            if !message.is_empty() {
                eprintln!("error: {message}");
            }
            ExitCode::from(code)
        }
    }
}
