//! `projdyn eval ROBOT --function NAME [--tip LINK] < states.csv > values.csv`:
//! any generated function's values for a bundled robot or a robot file, at
//! the states of a CSV, without writing code.
//!
//! ```text
//! input   a header naming q1..qN, qd1..qN, qdd1..qN or tau1..tauN as the
//!         function needs (other columns ignored), then one state a row
//! output  a header out1..outK, then one row per input row: the result
//!         flattened row-major (matrices row by row, the parts of a result
//!         such as dynamics' M, b, g, friction one after the other)
//! robot   a bundled robot's name (its compiled module), or a robot file
//!         (YAML of either form, or a URDF with --tip), compiled at load
//! ```

use crate::robots::{bundled_robots, check_tip, ensure_bundled, is_robot_file};
use crate::{print_out, USAGE};
use projdyn_input::table::read_table_checked;
use projdyn_input::{Error, Table};
use projdyn_jit::dynamic::row_major;
use projdyn_jit::{CompiledIn, DynRobot, Function, LoadOptions, Part, Robot};
use std::fmt::Write as _;
use std::process::ExitCode;

/// The largest states file read from standard input (bytes).
const MAX_STATES_BYTES: u64 = 256 << 20;

/// `projdyn eval`'s arguments.
pub(crate) struct Arguments {
    robot: String,
    function: Function,
    tip: Option<String>,
}

/// Parses the arguments after `eval`.
pub(crate) fn arguments(mut args: impl Iterator<Item = String>) -> Result<Arguments, String> {
    let (mut robot, mut function, mut tip) = (None, None, None);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--function" | "-f" => {
                let name = args.next().ok_or("--function needs a function name")?;
                let found = Function::from_name(&name).ok_or_else(|| {
                    let names: Vec<&str> = Function::ALL.iter().map(|f| f.name()).collect();
                    format!(
                        "--function: `{name}` is not a function; the functions: {}",
                        names.join(", ")
                    )
                })?;
                if function.replace(found).is_some() {
                    return Err("--function is given twice".to_string());
                }
            }
            "--tip" => {
                let link = args.next().ok_or("--tip needs a link name")?;
                if tip.replace(link).is_some() {
                    return Err("--tip is given twice".to_string());
                }
            }
            flag if flag.starts_with('-') => {
                return Err(format!("unknown option `{flag}`\n{USAGE}"))
            }
            value if robot.is_none() => robot = Some(value.to_string()),
            value => return Err(format!("eval takes one robot (got `{value}` too)\n{USAGE}")),
        }
    }
    Ok(Arguments {
        robot: robot.ok_or(format!("eval needs a robot\n{USAGE}"))?,
        function: function.ok_or(format!("eval needs --function NAME\n{USAGE}"))?,
        tip,
    })
}

/// The argument columns of `table` for `function`, row by row.
fn argument_columns(
    table: &Table,
    function: Function,
    dof: usize,
) -> Result<Vec<Vec<Vec<f64>>>, Error> {
    function
        .arguments()
        .iter()
        .map(|name| {
            table
                .joint_columns(name, dof, true)
                .map(|columns| columns.unwrap_or_default())
        })
        .collect()
}

/// Runs `projdyn eval`: exit code 0, or 2 with one line.
pub(crate) fn command(args: &Arguments) -> Result<ExitCode, ExitCode> {
    match values(args) {
        Ok(csv) => {
            print_out(&csv)?;
            Ok(ExitCode::SUCCESS)
        }
        Err(message) => {
            eprintln!("error: {message}");
            Ok(ExitCode::from(2))
        }
    }
}

/// The output CSV, or the one-line reason there is none. The robot comes
/// first, so the states' header is checked for the columns the function
/// needs before their rows are read.
fn values(args: &Arguments) -> Result<String, String> {
    check_tip(&args.robot, args.tip.as_deref()).map_err(|e| e.to_string())?;
    if is_robot_file(&args.robot) {
        let options = LoadOptions {
            tip: args.tip.clone(),
            functions: vec![args.function],
            ..LoadOptions::default()
        };
        let robot =
            Robot::load(args.robot.as_ref(), &args.robot, &options).map_err(|e| e.to_string())?;
        crate::robots::warn_about(&robot);
        return evaluated(&robot, args.function).map_err(|e| e.to_string());
    }
    ensure_bundled(&args.robot).map_err(|e| e.to_string())?;
    macro_rules! dispatch {
        ($module:ident, $type:ident, $file:literal) => {
            if args.robot == stringify!($module) {
                let robot = CompiledIn::<
                    _,
                    { projdyn_robots::$module::DOF },
                    { projdyn_robots::$module::STANDARD_PARAMETER_COUNT },
                    { projdyn_robots::$module::BASE_PARAMETER_COUNT },
                >(projdyn_robots::$module::$type);
                return evaluated(&robot, args.function).map_err(|e| e.to_string());
            }
        };
    }
    projdyn_robots::for_each_robot!(dispatch);
    Err(format!(
        "unknown robot `{}`; bundled robots: {}",
        args.robot,
        bundled_robots().join(", ")
    ))
}

/// The CSV of `rows` results of `count` entries each.
fn csv(count: usize, rows: usize, mut row: impl FnMut(usize, &mut [f64])) -> String {
    let header: Vec<String> = (1..=count).map(|k| format!("out{k}")).collect();
    let mut out = header.join(",");
    out.push('\n');
    let mut values = vec![0.0; count];
    for s in 0..rows {
        row(s, &mut values);
        let cells: Vec<String> = values.iter().map(f64::to_string).collect();
        let _ = writeln!(out, "{}", cells.join(","));
    }
    out
}

/// `function` of `robot` at every state of standard input, as CSV.
fn evaluated(robot: &dyn DynRobot, function: Function) -> Result<String, Error> {
    let dof = robot.dof();
    let needs = |header: &Table| argument_columns(header, function, dof).map(drop);
    let input = std::io::stdin().lock();
    let table = &read_table_checked(input, "<stdin>", MAX_STATES_BYTES, needs)?;
    let columns = argument_columns(table, function, dof)?;
    let parts = robot.parts(function);
    let count = parts.iter().map(Part::len).sum();
    let mut entries = vec![0.0; count];
    let mut failure = None;
    let out = csv(count, table.len(), |s, values| {
        let arguments: Vec<Vec<f64>> = columns
            .iter()
            .map(|argument| argument.iter().map(|joint| joint[s]).collect())
            .collect();
        let slices: Vec<&[f64]> = arguments.iter().map(Vec::as_slice).collect();
        if let Err(e) = robot.evaluate(function, &slices, &mut entries) {
            failure.get_or_insert(e.to_string());
        }
        row_major(&parts, &entries, values);
    });
    match failure {
        Some(message) => Err(Error::invalid(&table.file, "", message)),
        None => Ok(out),
    }
}
