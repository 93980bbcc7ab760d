//! `projdyn excite ROBOT`: an optimised excitation trajectory of a bundled
//! robot, as a CSV of t, q, qd and qdd at 100 Hz over one period.

use crate::{number, prepare_output, print_out, USAGE};
use projdyn_ident::excite::{
    excite_base, Excitation, ExciteOptions, Frames, Workspace, FREQUENCY_RANGE,
};
use projdyn_ident::{BaseRegressor, Linear};
use projdyn_input::{write_atomically, Error};
use std::fmt::Write;
use std::path::PathBuf;
use std::process::ExitCode;

/// No bound on any axis.
const FREE: Workspace = Workspace {
    lower: [f64::NEG_INFINITY; 3],
    upper: [f64::INFINITY; 3],
};

/// `--box xmin,ymin,zmin,xmax,ymax,zmax`: six finite numbers, each
/// minimum under its maximum.
fn parse_box(text: &str) -> Result<Workspace, String> {
    let wrong = || {
        format!(
            "--box takes xmin,ymin,zmin,xmax,ymax,zmax in m, each min under its max (got `{text}`)"
        )
    };
    let values: Vec<f64> = text
        .split(',')
        .map(|v| v.trim().parse::<f64>().ok().filter(|x| x.is_finite()))
        .collect::<Option<Vec<f64>>>()
        .ok_or_else(wrong)?;
    match values[..] {
        [x0, y0, z0, x1, y1, z1] if x0 < x1 && y0 < y1 && z0 < z1 => Ok(Workspace {
            lower: [x0, y0, z0],
            upper: [x1, y1, z1],
        }),
        _ => Err(wrong()),
    }
}

/// `projdyn excite`'s arguments.
pub(crate) struct Arguments {
    robot: String,
    /// The tip link of a `.urdf` robot file.
    tip: Option<String>,
    output: PathBuf,
    options: ExciteOptions,
    /// `--links`: the links (1-based) whose origins the box bounds too;
    /// empty for every link.
    links: Option<Vec<usize>>,
}

/// `--links all` or `--links 2,3,4`: the links whose origins keep inside
/// the box (empty for all).
fn parse_links(text: &str) -> Result<Vec<usize>, String> {
    if text == "all" {
        return Ok(vec![]);
    }
    text.split(',')
        .map(|v| v.trim().parse::<usize>().ok().filter(|&k| k >= 1))
        .collect::<Option<Vec<usize>>>()
        .ok_or_else(|| {
            format!("--links takes `all` or link numbers from 1, comma separated (got `{text}`)")
        })
}

/// Parses the arguments after `excite`.
pub(crate) fn arguments(mut args: impl Iterator<Item = String>) -> Result<Arguments, String> {
    let mut robot = None;
    let mut parsed = Arguments {
        robot: String::new(),
        tip: None,
        output: PathBuf::from("out/excitation.csv"),
        options: ExciteOptions::default(),
        links: None,
    };
    let mut output_given = false;
    while let Some(arg) = args.next() {
        let o = &mut parsed.options;
        match arg.as_str() {
            "-o" | "--output" => {
                if std::mem::replace(&mut output_given, true) {
                    return Err("-o is given twice".to_string());
                }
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
                let (low, high) = FREQUENCY_RANGE;
                o.frequency = number(
                    &arg,
                    args.next(),
                    |f: &f64| (low..=high).contains(f),
                    &format!(
                        "a number of Hz from {low} to {high} (a period of {} s to {} s)",
                        1.0 / high,
                        1.0 / low
                    ),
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
            "--tip" => {
                let link = args.next().ok_or("--tip needs a link name")?;
                if parsed.tip.replace(link).is_some() {
                    return Err("--tip is given twice".to_string());
                }
            }
            "--seed" => o.seed = number(&arg, args.next(), |_: &u64| true, "a whole number")?,
            "--box" => {
                let text = args
                    .next()
                    .ok_or("--box needs xmin,ymin,zmin,xmax,ymax,zmax (m)")?;
                let corners = parse_box(&text)?;
                let w = o.workspace.get_or_insert(FREE);
                for i in 0..3 {
                    w.lower[i] = w.lower[i].max(corners.lower[i]);
                    w.upper[i] = w.upper[i].min(corners.upper[i]);
                }
            }
            "--links" => {
                let text = args.next().ok_or("--links needs `all` or link numbers")?;
                if parsed.links.replace(parse_links(&text)?).is_some() {
                    return Err("--links is given twice".to_string());
                }
            }
            "--above" => {
                let z = number(&arg, args.next(), |z: &f64| z.is_finite(), "a height in m")?;
                let w = o.workspace.get_or_insert(FREE);
                w.lower[2] = w.lower[2].max(z);
            }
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
    if parsed.links.is_some() && parsed.options.workspace.is_none() {
        return Err(
            "--links bounds link origins by the box: give --box or --above too".to_string(),
        );
    }
    Ok(parsed)
}

/// Runs `projdyn excite`: exit code 0, or 2 with one line.
pub(crate) fn command(args: &Arguments) -> Result<ExitCode, ExitCode> {
    let excited = match run(
        &args.robot,
        args.tip.as_deref(),
        &args.options,
        args.links.as_deref(),
    ) {
        Ok(excited) => excited,
        Err(e) => {
            eprintln!("error: {e}");
            return Ok(ExitCode::from(2));
        }
    };
    let named = args.output.as_os_str().to_string_lossy();
    if named.ends_with('/') || named.ends_with(std::path::MAIN_SEPARATOR) || args.output.is_dir() {
        eprintln!(
            "error: {}: the output (-o) is a folder; give the trajectory's file (e.g. {}excitation.csv)",
            args.output.display(),
            if named.ends_with('/') { named.to_string() } else { format!("{named}/") }
        );
        return Ok(ExitCode::from(2));
    }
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

/// The CSV and the printed summary.
struct Excited {
    /// `t,q1..,qd1..,qdd1..` rows.
    csv: String,
    /// What the command prints.
    summary: String,
}

/// Rows per second of the written trajectory.
const RATE: f64 = 100.0;

/// Optimises an excitation of `robot`: a bundled robot's name, or a robot
/// file (with `tip` for a `.urdf`) compiled at run time.
///
/// # Errors
/// An unknown robot, or options or limits that allow no trajectory (bad input).
fn run(
    robot: &str,
    tip: Option<&str>,
    options: &ExciteOptions,
    links: Option<&[usize]>,
) -> Result<Excited, Error> {
    crate::robots::check_tip(robot, tip)?;
    let mut options = options.clone();
    if crate::robots::is_robot_file(robot) {
        let loaded = crate::robots::load(robot, tip)?;
        if let Some(links) = links {
            options.links = Some(
                Frames::of(loaded.chain(), links)
                    .map_err(|e| Error::invalid(robot, "", format!("--links: {e}")))?,
            );
        }
        let options = &options;
        return crate::robots::dispatch_loaded!(loaded, model, N => {
            excite_robot::<_, N>(&model, robot, options)
        });
    }
    crate::robots::ensure_bundled(robot)?;
    if let Some(links) = links {
        let chain = crate::robots::bundled_chain(robot)?;
        options.links = Some(
            Frames::of(&chain, links)
                .map_err(|e| Error::invalid(robot, "", format!("--links: {e}")))?,
        );
    }
    let options = &options;
    macro_rules! dispatch {
        ($module:ident, $type:ident, $file:literal) => {
            if robot == stringify!($module) {
                let model = Linear::<
                    _,
                    { projdyn_robots::$module::STANDARD_PARAMETER_COUNT },
                    { projdyn_robots::$module::BASE_PARAMETER_COUNT },
                >(&projdyn_robots::$module::$type);
                return excite_robot::<_, { projdyn_robots::$module::DOF }>(&model, robot, options);
            }
        };
    }
    projdyn_robots::for_each_robot!(dispatch);
    unreachable!("robot `{robot}` is bundled but not dispatched")
}

fn excite_robot<R: BaseRegressor<N>, const N: usize>(
    model: &R,
    robot: &str,
    options: &ExciteOptions,
) -> Result<Excited, Error> {
    let e = excite_base(model, options).map_err(|e| Error::invalid(robot, "", e.to_string()))?;
    let mut summary = format!(
        "{}: {} harmonics at {} Hz, one period of {} s; condition number of the base observation matrix {:.1} ({} samples a period)\n",
        model.name(),
        options.harmonics,
        options.frequency,
        e.period(),
        e.condition,
        options.samples
    );
    // What the box costs: the same search without it.
    if let Some(w) = options.workspace {
        let free = ExciteOptions {
            workspace: None,
            links: None,
            ..options.clone()
        };
        if let Ok(unbounded) = excite_base(model, &free) {
            let _ = writeln!(
                summary,
                "the tool{} stays inside the box from {:?} to {:?} m; without it the condition number is {:.1}: the box costs {:+.0} %",
                options.links.as_ref().map_or(String::new(), |f| {
                    let links: Vec<String> = f.bounded.iter().map(usize::to_string).collect();
                    format!(" (and the origins of links {})", links.join(", "))
                }),
                w.lower,
                w.upper,
                unbounded.condition,
                100.0 * (e.condition / unbounded.condition - 1.0)
            );
        }
    }
    Ok(Excited {
        csv: csv(&e),
        summary,
    })
}

fn csv<const N: usize>(e: &Excitation<N>) -> String {
    let names = |prefix: &str| (1..=N).map(|j| format!(",{prefix}{j}")).collect::<String>();
    let mut out = format!("t{}{}{}\n", names("q"), names("qd"), names("qdd"));
    let rows = (e.period() * RATE).round() as usize;
    for s in 0..=rows {
        let t = s as f64 / RATE;
        let (q, qd, qdd) = e.at(t);
        let _ = write!(out, "{t}");
        for x in q.iter().chain(qd.iter()).chain(qdd.iter()) {
            let _ = write!(out, ",{x}");
        }
        out.push('\n');
    }
    out
}
