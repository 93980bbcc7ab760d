//! `projdyn identify ROBOT SAMPLES.csv`: the base parameters of a bundled
//! robot fitted to measured torques, written as YAML with a torque
//! prediction figure, and printed as a table.

use crate::{number, prepare_output, print_out, USAGE};
use nalgebra::{DMatrix, DVector, SVector};
use projdyn_ident::measured::{observations, Preparation, MAX_CSV_BYTES};
use projdyn_ident::noise::{explained, Explained};
use projdyn_ident::payload::identify_payload_prepared;
use projdyn_ident::physical::Consistent;
use projdyn_ident::{identify_prepared, BaseRegressor, Fit, Linear, Observation, PayloadRegressor};
use projdyn_input::table::read_csv;
use projdyn_input::{atomic::AtomicFile, Error, ErrorKind, Table};
use std::fmt::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// `projdyn identify`'s arguments.
pub(crate) struct Arguments {
    robot: String,
    /// The tip link of a `.urdf` robot file.
    tip: Option<String>,
    samples: PathBuf,
    output: PathBuf,
    preparation: Preparation,
    /// Other samples to check the fit's torque prediction on.
    validation: Option<PathBuf>,
    /// Fit a payload on the tool, the robot's parameters as its file has them.
    payload: bool,
    /// Also the physically consistent parameters nearest the fit, as a robot file.
    physical: bool,
}

/// Parses the arguments after `identify`.
pub(crate) fn arguments(mut args: impl Iterator<Item = String>) -> Result<Arguments, String> {
    let mut positional = vec![];
    let mut parsed = Arguments {
        robot: String::new(),
        tip: None,
        samples: PathBuf::new(),
        output: PathBuf::from("out/identify"),
        preparation: Preparation::default(),
        validation: None,
        payload: false,
        physical: false,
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
            "--tip" => {
                let link = args.next().ok_or("--tip needs a link name")?;
                if parsed.tip.replace(link).is_some() {
                    return Err("--tip is given twice".to_string());
                }
            }
            "--payload" => parsed.payload = true,
            "--physical" => parsed.physical = true,
            "--validate" => {
                parsed.validation = Some(
                    args.next()
                        .map(PathBuf::from)
                        .ok_or("--validate needs a samples file")?,
                )
            }
            "--reversal-window" => {
                parsed.preparation.reversal_window = Some(number(
                    &arg,
                    args.next(),
                    |s: &f64| s.is_finite() && *s >= 0.0,
                    "a number of seconds from 0 (0: only rows where qd is zero are left out)",
                )?)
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

/// Runs `projdyn identify`: exit code 0, or 2 with one line.
pub(crate) fn command(args: &Arguments) -> Result<ExitCode, ExitCode> {
    if args.payload && args.validation.is_some() {
        eprintln!(
            "error: --validate checks a fit of the base parameters; it does not go with --payload"
        );
        return Ok(ExitCode::from(2));
    }
    if args.payload && args.physical {
        eprintln!(
            "error: --physical makes a fit of the robot's parameters consistent; --payload fits a payload with the robot's known"
        );
        return Ok(ExitCode::from(2));
    }
    let identified = match run(args) {
        Ok(identified) => identified,
        Err(e) => {
            eprintln!("error: {e}");
            return Ok(ExitCode::from(if e.is_bad_input() { 2 } else { 1 }));
        }
    };
    // The folder once the inputs are read and fitted: a bad input leaves
    // no folder behind.
    if let Err(message) = prepare_output(&args.output) {
        eprintln!("error: {message}");
        return Ok(ExitCode::from(2));
    }
    // Both written before either is put in place, the figure first: a
    // failure leaves the previous identified.yaml as it was.
    let mut files = vec![];
    let written = identified.files.last().map(|(name, _)| *name).unwrap_or("");
    for (name, contents) in identified.files {
        let path = args.output.join(name);
        let written = AtomicFile::create(&path).and_then(|mut file| {
            std::io::Write::write_all(&mut file, &contents)?;
            Ok(file)
        });
        match written {
            Ok(file) => files.push((path, file)),
            Err(e) => {
                eprintln!("error: {}: {e}", path.display());
                return Ok(ExitCode::FAILURE);
            }
        }
    }
    for (path, file) in files {
        if let Err(e) = file.commit() {
            eprintln!("error: {}: {e}", path.display());
            return Ok(ExitCode::FAILURE);
        }
    }
    for warning in &identified.warnings {
        eprintln!("warning: {warning}");
    }
    print_out(&identified.table)?;
    print_out(&format!(
        "\nwritten: {}\n",
        args.output.join(written).display()
    ))?;
    Ok(ExitCode::SUCCESS)
}

/// What `identify` writes and prints.
struct Identified {
    /// The printed table.
    table: String,
    /// Each file's name in the output folder and its contents, the YAML
    /// last (`prediction.png`, `identified.yaml`; `payload.yaml`).
    files: Vec<(&'static str, Vec<u8>)>,
    /// What the user should know of the fit (stderr and the YAML).
    warnings: Vec<String>,
}

/// Fits bundled robot `robot` to the samples of `csv`.
///
/// # Errors
/// An unknown robot, a bad samples file, or samples that cannot be fitted
/// (all bad input).
fn run(args: &Arguments) -> Result<Identified, Error> {
    let (robot, tip, csv) = (args.robot.as_str(), args.tip.as_deref(), &args.samples);
    let (validation, preparation) = (args.validation.as_deref(), &args.preparation);
    let payload = args.payload;
    let read = |path: &Path| read_csv(path, &path.display().to_string(), MAX_CSV_BYTES);
    crate::robots::check_tip(robot, tip)?;
    if crate::robots::is_robot_file(robot) {
        let loaded = crate::robots::load(robot, tip)?;
        let table = read(csv)?;
        let validation = validation.map(read).transpose()?;
        let physical = args.physical.then(|| loaded.chain().clone());
        return crate::robots::dispatch_loaded!(loaded, model, N => {
            if payload {
                fit_payload::<_, N>(&model, &table, preparation)
            } else {
                fit_robot::<_, N>(&model, &table, validation.as_ref(), preparation, physical.as_ref())
            }
        });
    }
    crate::robots::ensure_bundled(robot)?;
    let physical = match args.physical {
        true => Some(crate::robots::bundled_chain(robot)?),
        false => None,
    };
    let physical = physical.as_ref();
    let table = read(csv)?;
    let validation = validation.map(read).transpose()?;
    macro_rules! dispatch {
        ($module:ident, $type:ident, $file:literal) => {
            if robot == stringify!($module) {
                let model = Linear::<
                    _,
                    { projdyn_robots::$module::STANDARD_PARAMETER_COUNT },
                    { projdyn_robots::$module::BASE_PARAMETER_COUNT },
                >(&projdyn_robots::$module::$type);
                if payload {
                    return fit_payload::<_, { projdyn_robots::$module::DOF }>(
                        &model,
                        &table,
                        preparation,
                    );
                }
                return fit_robot::<_, { projdyn_robots::$module::DOF }>(
                    &model,
                    &table,
                    validation.as_ref(),
                    preparation,
                    physical,
                );
            }
        };
    }
    projdyn_robots::for_each_robot!(dispatch);
    unreachable!("robot `{robot}` is bundled but not dispatched")
}

/// Fits `model` to the samples of `table`; with `physical` (the chain of
/// its robot file), also the consistent parameters as a robot file.
fn fit_robot<R: BaseRegressor<N>, const N: usize>(
    model: &R,
    table: &Table,
    validation: Option<&Table>,
    preparation: &Preparation,
    physical: Option<&projdyn_codegen::chain::Chain>,
) -> Result<Identified, Error> {
    let prepared = observations::<N>(table, preparation)?;
    let (t, samples) = (&prepared.t, &prepared.observations);
    let fit = identify_prepared(model, &prepared).map_err(|e| {
        // A sample by its time: its index counts the samples kept (after
        // the filter's edges and the decimation), not the file's rows.
        let at = e.sample().and_then(|s| t.get(s));
        let mut message = match at {
            Some(t) => format!("at t = {t} s, {e}"),
            None => e.to_string(),
        };
        // Say where the file's samples went, when the preparation dropped some.
        if matches!(e, projdyn_ident::IdentifyError::TooFewSamples { .. }) && samples.len() < table.len() {
            message.push_str(&format!(
                " ({} of the file's {} rows are kept: the low-pass filter's settling at both ends and the decimation by {} drop the rest; record longer, or give qd1.. and qdd1.. columns)",
                samples.len(),
                table.len(),
                prepared.decimate
            ));
        }
        Error::invalid(&table.file, "", message)
    })?;
    let measured: Vec<Vec<f64>> = samples
        .iter()
        .map(|o| o.tau.iter().copied().collect())
        .collect();
    let mut predict = predictor(model, &fit.values);
    let predicted: Vec<Vec<f64>> = samples
        .iter()
        .map(|o| predict(o).iter().copied().collect())
        .collect();
    let other = validation
        .map(|other| observations::<N>(other, preparation))
        .transpose()?;
    let validated = validation
        .zip(other.as_ref())
        .map(|(table, prepared)| Validation {
            file: table.file.clone(),
            samples: prepared.observations.len(),
            rms: prediction_rms(&prepared.observations, &prepared.sliding, predict),
        });
    let title = format!(
        "{}: measured and predicted torque ({} samples)",
        model.name(),
        samples.len()
    );
    let figure = projdyn_scenario::plot::torque_prediction(&title, t, &measured, &predicted)
        .map_err(|e| Error::at(&table.file, "", ErrorKind::Write(e)))?;
    let file_values = model.base_values();
    let explained = prepared
        .noise
        .as_ref()
        .map(|noise| explained(model, samples, &fit.residual_rms, noise));
    let warnings = warnings(explained.as_deref());
    let outcome = Outcome {
        fit: &fit,
        file_values: &file_values,
        explained: explained.as_deref(),
        warnings: &warnings,
    };
    let mut yaml = yaml(
        model.name(),
        &table.file,
        samples.len(),
        preparation,
        prepared.decimate,
        &outcome,
    );
    let samples_file = table.file.clone();
    let mut table = printed(model.name(), samples.len(), &outcome);
    if let Some(v) = &validated {
        v.write(&mut table, &mut yaml);
    }
    let mut files = vec![("prediction.png", figure)];
    let mut warnings = warnings;
    if let Some(file) = physical {
        let physical = made_physical(model, &fit, file, &prepared, other.as_ref(), &samples_file)?;
        physical.write(&mut table, &mut yaml, &mut warnings);
        files.push(("physical.urdf", physical.urdf.into_bytes()));
        files.push(("physical.yaml", physical.yaml.into_bytes()));
    }
    files.push(("identified.yaml", yaml.into_bytes()));
    Ok(Identified {
        table,
        files,
        warnings,
    })
}

/// Y_b(q, qd, qdd) theta for each sample: a model's torques at base parameters `theta`.
fn predictor<'a, R: BaseRegressor<N>, const N: usize>(
    model: &'a R,
    theta: &[f64],
) -> impl FnMut(&Observation<N>) -> SVector<f64, N> + 'a {
    let theta = DVector::from_column_slice(theta);
    let mut block = vec![0.0; N * theta.len()];
    let mut y_b = DMatrix::zeros(N, theta.len());
    move |o: &Observation<N>| {
        model.fill_base_regressor(&o.q, &o.qd, &o.qdd, &mut block);
        y_b.copy_from_slice(&block);
        SVector::<f64, N>::from_iterator((&y_b * &theta).iter().copied())
    }
}

/// The physically consistent parameters nearest a fit, written as a robot file.
struct Physical {
    consistent: Consistent,
    /// The robot with them: its bodies and actuators.
    chain: projdyn_codegen::chain::Chain,
    /// The base parameters' names.
    names: Vec<String>,
    /// Each joint's RMS torque residual of the fit and of the consistent
    /// parameters, over the rows the fit took.
    residual: Vec<(f64, f64)>,
    /// Each base parameter's move from the fit, in its deviations.
    moves: Vec<f64>,
    /// With `--validate`: each joint's prediction error RMS on the other
    /// samples, of the fit and of the consistent parameters.
    validation: Option<Vec<(f64, f64)>>,
    yaml: String,
    urdf: String,
}

/// The consistent parameters nearest `fit` of `model`, `file` the chain of
/// its robot file (the bodies to write).
fn made_physical<R: BaseRegressor<N>, const N: usize>(
    model: &R,
    fit: &Fit,
    file: &projdyn_codegen::chain::Chain,
    prepared: &projdyn_ident::measured::Prepared<N>,
    other: Option<&projdyn_ident::measured::Prepared<N>>,
    samples_file: &str,
) -> Result<Physical, Error> {
    let fail = |e: String| Error::invalid(samples_file, "", e);
    let consistent =
        projdyn_ident::physical::consistent(model, fit).map_err(|e| fail(e.to_string()))?;
    // The chain alone: nothing of it is called here, so nothing is compiled.
    let chain =
        projdyn_codegen::derive::regressor::with_standard_parameters(file, &consistent.standard)
            .map_err(|e| {
                fail(format!(
                    "the consistent parameters do not make a robot: {e}"
                ))
            })?;
    let (samples, sliding) = (&prepared.observations, &prepared.sliding);
    let fitted = prediction_rms(samples, sliding, predictor(model, &fit.values));
    let made = prediction_rms(samples, sliding, predictor(model, &consistent.base));
    let validation = other.map(|o| {
        let rms =
            |theta: &[f64]| prediction_rms(&o.observations, &o.sliding, predictor(model, theta));
        rms(&fit.values)
            .into_iter()
            .zip(rms(&consistent.base))
            .collect()
    });
    let name = format!("{}_physical", chain.name);
    let header = format!(
        "# projdyn identify --physical: {}'s physically consistent parameters nearest the fit to {samples_file}\n# (chi-squared {:.4e} from the fit; the robot file's own values {:.4e})\n",
        model.name(),
        consistent.chi_squared,
        consistent.file_chi_squared
    );
    let (yaml, urdf) =
        projdyn_codegen::chain::write::robot_files(&chain, &name, &header, "physical.urdf");
    Ok(Physical {
        moves: consistent.std_devs_from_fit(fit),
        validation,
        names: fit.names.clone(),
        residual: fitted.into_iter().zip(made).collect(),
        consistent,
        chain,
        yaml,
        urdf,
    })
}

impl Physical {
    /// Appends the consistent parameters to the table and identified.yaml;
    /// a warning where the search stopped short.
    fn write(&self, table: &mut String, yaml: &mut String, warnings: &mut Vec<String>) {
        let c = &self.consistent;
        let (worst, by) = self
            .moves
            .iter()
            .enumerate()
            .fold((0, 0.0_f64), |(w, m), (i, d)| {
                if d.abs() > m.abs() {
                    (i, *d)
                } else {
                    (w, m)
                }
            });
        let worst_name = self.names.get(worst).map_or("-", String::as_str);
        let _ = write!(
            table,
            "\nphysically consistent parameters (physical.yaml, physical.urdf): chi-squared {:.4e} from the fit over {} base parameters (the robot file's values: {:.4e}); the largest move {worst_name} by {by:+.2} std devs; {} Newton steps\n\n| joint | mass (kg) | centre of mass (m, body frame) | armature | viscous | Coulomb | residual RMS, fit | residual RMS, consistent |\n|---|---|---|---|---|---|---|---|\n",
            c.chi_squared,
            c.base.len(),
            c.file_chi_squared,
            c.steps
        );
        let _ = write!(
            yaml,
            "physical:\n  robot_file: physical.yaml\n  chi_squared: {:e}\n  file_chi_squared: {:e}\n  steps: {}\n  converged: {}\n  joints:\n",
            c.chi_squared, c.file_chi_squared, c.steps, c.converged
        );
        for (j, (body, (fitted, made))) in self.chain.bodies.iter().zip(&self.residual).enumerate()
        {
            let (i, a) = (&body.inertia, &body.actuator);
            let [x, y, z] = i.com;
            let _ = writeln!(
                table,
                "| {} {} | {:.4} | ({x:.4}, {y:.4}, {z:.4}) | {:.3e} | {:.3e} | {:.3e} | {fitted:.4e} | {made:.4e} |",
                j + 1,
                body.name,
                i.mass,
                a.armature,
                a.friction.viscous,
                a.friction.coulomb
            );
            let _ = writeln!(
                yaml,
                "    - {{ joint: {}, mass: {:e}, residual_rms_fit: {fitted:e}, residual_rms: {made:e} }}",
                j + 1,
                i.mass
            );
        }
        if let Some(validation) = &self.validation {
            table.push_str("\n| joint | prediction error RMS on the other samples, fit | consistent |\n|---|---|---|\n");
            yaml.push_str("  validation:\n");
            for (j, (fitted, made)) in validation.iter().enumerate() {
                let _ = writeln!(table, "| {} | {fitted:.4e} | {made:.4e} |", j + 1);
                let _ = writeln!(
                    yaml,
                    "    - {{ joint: {}, prediction_rms_fit: {fitted:e}, prediction_rms: {made:e} }}",
                    j + 1
                );
            }
        }
        if !c.converged {
            warnings.push(format!("the search for consistent parameters stopped after {} steps short of its tolerance: they are consistent, maybe not the nearest", c.steps));
        }
    }
}

/// Fits a payload on `model`'s tool to the samples of `table`, the robot's
/// parameters as its file has them.
fn fit_payload<R: PayloadRegressor<N>, const N: usize>(
    model: &R,
    table: &Table,
    preparation: &Preparation,
) -> Result<Identified, Error> {
    let prepared = observations::<N>(table, preparation)?;
    let (t, samples) = (&prepared.t, &prepared.observations);
    let fitted = identify_payload_prepared(model, &prepared).map_err(|e| {
        let message = match e.sample().and_then(|s| t.get(s)) {
            Some(t) => format!("at t = {t} s, {e}"),
            None => e.to_string(),
        };
        Error::invalid(&table.file, "", message)
    })?;
    let (fit, p) = (&fitted.fit, &fitted.payload);
    let std_dev = fit.std_dev();
    let (com, inertia) = (fitted.com(), fitted.inertia_about_com());
    let mut out = format!(
        "{}: a payload on the tool from {} samples; condition number of W {:.3e}\n\nmass {:.4} kg, centre of mass ({:.4}, {:.4}, {:.4}) m in the tool frame\n\n| parameter | identified | std dev | relative std dev |\n|---|---|---|---|\n",
        model.name(),
        samples.len(),
        fit.condition,
        p.mass,
        com.x,
        com.y,
        com.z
    );
    let mut yaml = format!(
        "# projdyn identify --payload: a payload on the tool, the robot's parameters from its file\nrobot: {}\nsamples_file: {:?}\nsamples: {}\ncondition_number: {:e}\nmass: {:e}\ncom: [{:e}, {:e}, {:e}]\ninertia_about_com: [[{:e}, {:e}, {:e}], [{:e}, {:e}, {:e}], [{:e}, {:e}, {:e}]]\nparameters:\n",
        model.name(),
        table.file,
        samples.len(),
        fit.condition,
        p.mass,
        com.x,
        com.y,
        com.z,
        inertia[(0, 0)],
        inertia[(0, 1)],
        inertia[(0, 2)],
        inertia[(1, 0)],
        inertia[(1, 1)],
        inertia[(1, 2)],
        inertia[(2, 0)],
        inertia[(2, 1)],
        inertia[(2, 2)],
    );
    for (i, name) in fit.names.iter().enumerate() {
        let (value, relative) = (fit.values[i], fit.relative_std_dev[i]);
        let _ = writeln!(
            out,
            "| {name} | {value:.6e} | {:.3e} | {relative:.3} % |",
            std_dev[i]
        );
        let _ = writeln!(
            yaml,
            "  - {{ name: {name}, value: {value:e}, std_dev: {:e} }}",
            std_dev[i]
        );
    }
    out.push_str("\n| joint | residual RMS |\n|---|---|\n");
    for (j, rms) in fit.residual_rms.iter().enumerate() {
        let _ = writeln!(out, "| {} | {rms:.4e} |", j + 1);
    }
    Ok(Identified {
        table: out,
        files: vec![("payload.yaml", yaml.into_bytes())],
        warnings: vec![],
    })
}

/// A warning for each joint whose residual is well above what the data's
/// noise explains, or for a noise that could not be read.
fn warnings(explained: Option<&[Explained]>) -> Vec<String> {
    let Some(explained) = explained else {
        return vec!["the samples' noise could not be read (a sampling step that is not uniform, or too few samples), so the residual is not checked against it".to_string()];
    };
    explained
        .iter()
        .enumerate()
        .filter(|(_, e)| e.is_well_above_noise())
        .map(|(j, e)| {
            format!(
                "joint {}: the residual RMS {:.3e} is well above the {:.3e} the samples' own noise explains ({:.3e} unexplained): the model misses something the arm does (Coulomb friction near reversals, a payload, joint flexibility, a torque lag: --torque-lag), or the robot file is not this arm's",
                j + 1,
                e.residual,
                e.expected,
                e.unexplained()
            )
        })
        .collect()
}

/// The fit's torque prediction on other samples: its error per joint.
struct Validation {
    file: String,
    samples: usize,
    rms: Vec<f64>,
}

impl Validation {
    /// Appends the prediction errors to the printed table and the YAML.
    fn write(&self, table: &mut String, yaml: &mut String) {
        let _ = write!(
            table,
            "\nprediction on {} ({} samples; each joint's rows away from its reversals, as the fit takes them):\n\n| joint | prediction error RMS |\n|---|---|\n",
            self.file, self.samples
        );
        let _ = write!(
            yaml,
            "validation:\n  samples_file: {:?}\n  samples: {}\n  joints:\n",
            self.file, self.samples
        );
        for (j, rms) in self.rms.iter().enumerate() {
            let _ = writeln!(table, "| {} | {rms:.4e} |", j + 1);
            let _ = writeln!(
                yaml,
                "    - {{ joint: {}, prediction_rms: {rms:e} }}",
                j + 1
            );
        }
    }
}

/// Per joint, the RMS of measured minus predicted torque over the rows of
/// `samples` that a fit would take (`sliding`, away from reversals).
fn prediction_rms<const N: usize>(
    samples: &[Observation<N>],
    sliding: &[[bool; N]],
    mut predict: impl FnMut(&Observation<N>) -> SVector<f64, N>,
) -> Vec<f64> {
    let (mut sum, mut count) = ([0.0; N], [0usize; N]);
    for (o, rows) in samples.iter().zip(sliding) {
        let error = o.tau - predict(o);
        for j in (0..N).filter(|&j| rows[j]) {
            sum[j] += error[j] * error[j];
            count[j] += 1;
        }
    }
    sum.iter()
        .zip(count)
        .map(|(s, n)| (s / n.max(1) as f64).sqrt())
        .collect()
}

/// One base parameter as the table and identified.yaml show it.
struct Row<'a> {
    name: &'a str,
    value: f64,
    relative_std_dev: f64,
    file_value: f64,
    /// (identified - file value) / std dev; `None` where the fit does not
    /// determine it (an infinite or zero deviation).
    from_file: Option<f64>,
}

/// The fit's base parameters beside the robot file's values `file`.
fn rows<'a>(fit: &'a Fit, file: &'a [f64]) -> impl Iterator<Item = Row<'a>> {
    fit.names
        .iter()
        .zip(&fit.values)
        .zip(&fit.relative_std_dev)
        .zip(fit.std_dev())
        .zip(file)
        .map(
            |((((name, &value), &relative_std_dev), std_dev), &file_value)| Row {
                name,
                value,
                relative_std_dev,
                file_value,
                from_file: (std_dev.is_finite() && std_dev > 0.0)
                    .then(|| (value - file_value) / std_dev),
            },
        )
}

/// The fit and what is said of it, as the table and identified.yaml show them.
struct Outcome<'a> {
    fit: &'a Fit,
    /// The robot file's base parameters.
    file_values: &'a [f64],
    /// Each joint's residual beside the samples' noise, where it was read.
    explained: Option<&'a [Explained]>,
    warnings: &'a [String],
}

/// The printed table: each base parameter's file value, identified value,
/// relative deviation and distance from the file's value in deviations;
/// then how many lie within 3, and each joint's rows left out, noise,
/// residual and what of it the samples' noise explains.
fn printed(robot: &str, samples: usize, outcome: &Outcome) -> String {
    let (fit, file, explained) = (outcome.fit, outcome.file_values, outcome.explained);
    let mut out = format!(
        "{robot}: {} base parameters from {samples} samples; condition number of W {:.3e}\n\n| parameter | file value | identified | relative std dev | identified - file, in std devs |\n|---|---|---|---|---|\n",
        fit.names.len(),
        fit.condition
    );
    for row in rows(fit, file) {
        // As identified.yaml says it (.inf): a value of zero, or a fit
        // that does not determine it.
        let deviation = if row.relative_std_dev.is_finite() {
            format!("{:.3} %", row.relative_std_dev)
        } else {
            "inf".to_string()
        };
        let off = row
            .from_file
            .map_or("-".to_string(), |d| format!("{d:+.2}"));
        let (name, file, value) = (row.name, row.file_value, row.value);
        let _ = writeln!(
            out,
            "| {name} | {file:.6e} | {value:.6e} | {deviation} | {off} |"
        );
    }
    let determined: Vec<f64> = rows(fit, file).filter_map(|r| r.from_file).collect();
    let within = determined.iter().filter(|d| d.abs() <= 3.0).count();
    let _ = writeln!(
        out,
        "\n{within} of the {} determined base parameters lie within 3 standard deviations of the robot file's values (for data from that robot, about 99.7 % should; fewer say the file, or the model of friction and of the samples, is not the arm's)",
        determined.len()
    );
    out.push_str("\n| joint | rows left out near reversals | noise sigma | residual RMS | the samples' noise explains | unexplained |\n|---|---|---|---|---|---|\n");
    for (j, (sigma, rms)) in fit.joint_sigma.iter().zip(&fit.residual_rms).enumerate() {
        let (expected, unexplained) =
            explained
                .and_then(|e| e.get(j))
                .map_or(("-".to_string(), "-".to_string()), |e| {
                    (
                        format!("{:.4e}", e.expected),
                        format!("{:.4e}", e.unexplained()),
                    )
                });
        let _ = writeln!(
            out,
            "| {} | {} of {samples} | {sigma:.4e} | {rms:.4e} | {expected} | {unexplained} |",
            j + 1,
            fit.left_out[j]
        );
    }
    out
}

fn yaml(
    robot: &str,
    file: &str,
    samples: usize,
    preparation: &Preparation,
    decimate: usize,
    outcome: &Outcome,
) -> String {
    let (fit, file_values) = (outcome.fit, outcome.file_values);
    let (explained, warnings) = (outcome.explained, outcome.warnings);
    let mut out = format!(
        "# projdyn identify: base parameters by weighted least squares\nrobot: {robot}\nsamples_file: {file:?}\nsamples: {samples}\ncutoff_hz: {}\ndecimate: {decimate}\ntorque_lag_s: {}\ncondition_number: {:e}\nbase_parameters:\n",
        preparation.cutoff, preparation.torque_lag, fit.condition
    );
    for row in rows(fit, file_values) {
        let deviation = if row.relative_std_dev.is_finite() {
            format!("{:e}", row.relative_std_dev)
        } else {
            ".inf".to_string()
        };
        let off = row
            .from_file
            .map_or(".nan".to_string(), |d| format!("{d:e}"));
        let (name, value, file) = (row.name, row.value, row.file_value);
        let _ = writeln!(
            out,
            "  - {{ name: {name}, value: {value:e}, relative_std_dev_percent: {deviation}, file_value: {file:e}, std_devs_from_file: {off} }}"
        );
    }
    out.push_str("joints:\n");
    for (j, (sigma, rms)) in fit.joint_sigma.iter().zip(&fit.residual_rms).enumerate() {
        let noise = explained.and_then(|e| e.get(j)).map_or(String::new(), |e| {
            format!(
                ", explained_by_noise: {:e}, unexplained: {:e}",
                e.expected,
                e.unexplained()
            )
        });
        let _ = writeln!(
            out,
            "  - {{ joint: {}, rows_left_out: {}, noise_sigma: {sigma:e}, residual_rms: {rms:e}{noise} }}",
            j + 1,
            fit.left_out[j]
        );
    }
    if !warnings.is_empty() {
        out.push_str("warnings:\n");
        for warning in warnings {
            let _ = writeln!(out, "  - {warning:?}");
        }
    }
    out
}
