//! From the raw YAML to a [`Scenario`]: every number evaluated, every
//! value checked against the robot it names, each error naming its field.

use super::raw::*;
use super::types::*;
use crate::error::{Error, ErrorKind};
use projdyn::control::Compensation;
use projdyn_input::{expr, Scalar};
use std::path::Path;

/// Checks one file's fields, naming the file in every error, and each
/// per-joint entry as "joint i (name)", 1-based, once the robot is known.
pub(super) struct Validator<'a> {
    pub(super) file: &'a str,
    /// The folder files the scenario names are read relative to.
    pub(super) folder: &'a Path,
    /// The plant's joint names.
    pub(super) joints: &'a [String],
}

impl Validator<'_> {
    /// Entry `i` of `field`: "field, joint i+1 (name)" for a list with one
    /// value per joint, "field[i]" for any other list.
    fn entry(&self, field: &str, i: usize, per_joint: bool) -> String {
        match self.joints.get(i) {
            Some(name) if per_joint => format!("{field}, joint {} ({name})", i + 1),
            _ => format!("{field}[{i}]"),
        }
    }

    fn invalid(&self, field: &str, message: impl Into<String>) -> Error {
        Error::invalid(self.file, field, message)
    }

    pub(super) fn number(&self, field: &str, scalar: &Scalar) -> Result<f64, Error> {
        let value = match scalar {
            Scalar::Number(x) => *x,
            Scalar::Text(text) => {
                let expression = |reason: String| {
                    Error::at(
                        self.file,
                        field,
                        ErrorKind::Expression {
                            text: text.clone(),
                            reason,
                        },
                    )
                };
                let parsed = expr::parse(text).map_err(expression)?;
                // The robot files' evaluator, with no parameters: only `pi` is a name.
                expr::Scope::default()
                    .evaluate(&parsed)
                    .map_err(|e| match e {
                        expr::ScopeError::Unknown(n) => {
                            expression(format!("unknown name `{n}` (only pi is defined)"))
                        }
                        other => expression(format!("{other:?}")),
                    })?
            }
        };
        if value.is_finite() {
            Ok(value)
        } else {
            Err(self.invalid(field, format!("must be finite (got {value})")))
        }
    }

    fn non_negative(&self, field: &str, scalar: &Scalar) -> Result<f64, Error> {
        let value = self.number(field, scalar)?;
        if value < 0.0 {
            return Err(self.invalid(field, format!("must be >= 0 (got {value})")));
        }
        Ok(value)
    }

    fn positive(&self, field: &str, scalar: &Scalar) -> Result<f64, Error> {
        let value = self.number(field, scalar)?;
        if value <= 0.0 {
            return Err(self.invalid(field, format!("must be > 0 (got {value})")));
        }
        Ok(value)
    }

    /// `expected` numbers for `of` (e.g. "a normal"), entries named `field[i]`.
    fn numbers(
        &self,
        field: &str,
        scalars: &[Scalar],
        expected: usize,
        of: &str,
    ) -> Result<Vec<f64>, Error> {
        self.list_of_numbers(field, scalars, expected, of, false)
    }

    /// One number per joint of the robot (`robot_has` says which robot and
    /// `dof`), entries named "joint i (name)".
    fn joint_numbers(
        &self,
        field: &str,
        scalars: &[Scalar],
        dof: usize,
        robot_has: &str,
    ) -> Result<Vec<f64>, Error> {
        self.list_of_numbers(field, scalars, dof, robot_has, true)
    }

    fn list_of_numbers(
        &self,
        field: &str,
        scalars: &[Scalar],
        expected: usize,
        of: &str,
        per_joint: bool,
    ) -> Result<Vec<f64>, Error> {
        if scalars.len() != expected {
            return Err(self.invalid(
                field,
                format!("has {} values, {of} needs {expected}", scalars.len()),
            ));
        }
        scalars
            .iter()
            .enumerate()
            .map(|(i, s)| self.number(&self.entry(field, i, per_joint), s))
            .collect()
    }

    fn anchor(&self, field: &str, scalar: &Scalar) -> Result<Anchor, Error> {
        match scalar {
            Scalar::Text(t) if t.trim() == "start" => Ok(Anchor::Start),
            other => Ok(Anchor::Value(self.number(field, other)?)),
        }
    }

    fn signal(&self, field: &str, raw: &RawSignal) -> Result<Signal, Error> {
        match raw {
            RawSignal::Scalar(Scalar::Text(t)) if t.trim() == "solve" => Ok(Signal::Solve),
            RawSignal::Scalar(Scalar::Text(t)) if t.trim() == "start" => Ok(Signal::Start),
            RawSignal::Scalar(s) => Ok(Signal::Constant(self.number(field, s)?)),
            RawSignal::Map(map) if map.to.is_some() => self.moved(field, map).map(Signal::Move),
            RawSignal::Map(map) => self.sine(field, map),
        }
    }

    /// `{amplitude, omega, offset, phase}`: A sin(omega t + phase) + offset
    /// (its keys checked when read, RawSignalMap::mixed_keys).
    fn sine(&self, field: &str, map: &RawSignalMap) -> Result<Signal, Error> {
        let number = |name: &str, value: &Option<Scalar>| {
            value
                .as_ref()
                .map_or(Ok(0.0), |s| self.number(&format!("{field}.{name}"), s))
        };
        Ok(Signal::Sine {
            amplitude: number("amplitude", &map.amplitude)?,
            omega: number("omega", &map.omega)?,
            offset: number("offset", &map.offset)?,
            phase: number("phase", &map.phase)?,
        })
    }

    /// `{move, duration, from, at, profile}`: a point-to-point move
    /// (crate::moves).
    fn moved(&self, field: &str, map: &RawSignalMap) -> Result<Move, Error> {
        let points = match &map.to {
            Some(RawPerJoint::All(s)) => vec![self.number(&format!("{field}.move"), s)?],
            Some(RawPerJoint::Each(list)) => list
                .iter()
                .enumerate()
                .map(|(i, s)| self.number(&format!("{field}.move[{i}]"), s))
                .collect::<Result<Vec<f64>, Error>>()?,
            None => vec![],
        };
        if points.is_empty() {
            return Err(self.invalid(
                &format!("{field}.move"),
                "names no point; give the target, or the via points then the target",
            ));
        }
        let durations = self.durations(field, map.duration.as_ref(), points.len())?;
        let from = match &map.from {
            None => None,
            Some(Scalar::Text(t)) if t.trim() == "start" => None,
            Some(s) => Some(self.number(&format!("{field}.from"), s)?),
        };
        let at = match &map.at {
            None => 0.0,
            Some(s) => self.number(&format!("{field}.at"), s)?,
        };
        // Finite: `number` refuses the rest.
        if at < 0.0 {
            return Err(self.invalid(
                &format!("{field}.at"),
                format!("is {at}; a move starts at 0 s or later"),
            ));
        }
        let profile = match map.profile.as_deref().map(str::trim) {
            None | Some("quintic") => Profile::Quintic,
            Some("trapezoid") => Profile::Trapezoid,
            Some(other) => {
                return Err(self.invalid(
                    &format!("{field}.profile"),
                    format!("unknown profile `{other}`; quintic (through the via points, the default) or trapezoid (stopping at each)"),
                ))
            }
        };
        Ok(Move {
            from,
            points,
            durations,
            at,
            profile,
        })
    }

    /// A move's segment durations: one for every segment or one per point,
    /// each at least [`crate::trajectory::MIN_STEP`].
    fn durations(
        &self,
        field: &str,
        raw: Option<&RawPerJoint>,
        segments: usize,
    ) -> Result<Vec<f64>, Error> {
        let field = format!("{field}.duration");
        let durations = match raw {
            None => {
                return Err(self.invalid(
                    &field,
                    format!("missing: each segment's time (s), one number for all {segments} or one per point"),
                ))
            }
            Some(RawPerJoint::All(s)) => vec![self.number(&field, s)?; segments],
            Some(RawPerJoint::Each(list)) => {
                if list.len() != segments {
                    return Err(self.invalid(
                        &field,
                        format!("has {} values for {segments} points; give one duration for every segment or one per point", list.len()),
                    ));
                }
                list.iter()
                    .enumerate()
                    .map(|(i, s)| self.number(&format!("{field}[{i}]"), s))
                    .collect::<Result<_, _>>()?
            }
        };
        let shortest = crate::trajectory::MIN_STEP;
        if let Some(d) = durations.iter().find(|d| **d < shortest) {
            return Err(self.invalid(
                &field,
                format!("is {d}; a segment takes at least {shortest:e} s"),
            ));
        }
        Ok(durations)
    }

    /// `expected` signals, one per joint (`per_joint`: entries named
    /// "joint i (name)") or per task axis of `of`.
    fn signals(
        &self,
        field: &str,
        raw: &[RawSignal],
        expected: usize,
        of: &str,
        per_joint: bool,
    ) -> Result<Vec<Signal>, Error> {
        if raw.len() != expected {
            return Err(self.invalid(
                field,
                format!("has {} components, {of} needs {expected}", raw.len()),
            ));
        }
        raw.iter()
            .enumerate()
            .map(|(i, s)| self.signal(&self.entry(field, i, per_joint), s))
            .collect()
    }

    pub(super) fn scenario(
        &self,
        raw: RawScenario,
        name: &str,
        robot: RobotSource,
        model: ModelSource,
    ) -> Result<Scenario, Error> {
        let dof = self.joints.len();
        let robot_has = format!("{} ({dof} joints)", robot.label());
        let constraint = self.constraint(raw.constraint.as_ref(), dof)?;
        let passive = self.passive(&raw.passive, dof)?;
        let controller = self.controller(&raw.controller)?;
        let law = controller.law;
        let task_axes = self.task_axes(&raw.controller, law)?;
        let trajectory = self.trajectory(&raw.reference, law, dof, &task_axes)?;
        let (joint_trajectory, task_trajectory) = match law.is_task_space() {
            true => (None, trajectory),
            false => (trajectory, None),
        };
        let (q0, qd0) = self.initial(
            raw.initial.as_ref(),
            joint_trajectory.as_ref(),
            dof,
            &robot_has,
        )?;
        let (joint_reference, task_reference) = self.references(
            &raw.reference,
            law,
            dof,
            &robot_has,
            &task_axes,
            &constraint,
        )?;
        let force = self.force(raw.force.as_ref(), law, dof, &constraint)?;
        let timing = self.timing(&raw)?;
        let orientation = self.orientation(&raw.reference, &task_axes)?;
        let posture = self.posture(raw.controller.posture.as_ref(), law, dof, &robot_has)?;
        let integral = self.integral(raw.controller.integral.as_ref(), law)?;
        let friction_compensation = match &raw.controller.friction_compensation {
            None | Some(RawFrictionCompensation::Flag(false)) => None,
            Some(RawFrictionCompensation::Flag(true)) => Some(0.0),
            Some(RawFrictionCompensation::Band(b)) => {
                Some(self.non_negative("controller.friction_compensation.rest_band", &b.rest_band)?)
            }
        };
        if friction_compensation.is_some() {
            self.task_laws_only("controller.friction_compensation", law)?;
        }
        let (plant_friction, limits) = self.plant(raw.plant.as_ref(), dof, &robot_has)?;
        let contact = self.contact(raw.plant.as_ref(), &constraint)?;
        let (thesis, compare) = self.thesis(raw.thesis.as_ref(), dof)?;
        let expect_orientation = self.optional_positive(
            "expect.steady_orientation_error",
            &raw.expect.steady_orientation_error,
        )?;
        if expect_orientation.is_some() && !task_axes.iter().any(|a| *a >= 3) {
            return Err(self.invalid(
                "expect.steady_orientation_error",
                "needs a rotation among controller.task (rx, ry, rz)",
            ));
        }
        Ok(Scenario {
            name: name.to_string(),
            file: self.file.to_string(),
            description: raw.description.trim().to_string(),
            angles: raw
                .angles
                .as_deref()
                .map(str::trim)
                .filter(|a| !a.is_empty())
                .map(str::to_string),
            robot,
            model,
            constraint,
            passive,
            law,
            kp: controller.kp,
            kd: controller.kd,
            force_gain: controller.force_gain,
            task_axes,
            posture,
            integral,
            friction_compensation,
            orientation,
            aghili: controller.aghili,
            compensation: controller.compensation,
            q0,
            qd0,
            joint_reference,
            joint_trajectory,
            task_reference,
            task_trajectory,
            force,
            duration: timing.duration,
            dt: timing.dt,
            settle: timing.settle,
            output_dt: timing.output_dt,
            saturation: self.saturation(raw.saturation.as_ref(), dof, &robot_has)?,
            noise: self.noise(raw.noise.as_ref(), dof, &robot_has)?,
            expect_position: self
                .optional_positive("expect.steady_error", &raw.expect.steady_error)?,
            expect_max: self.optional_positive("expect.max_error", &raw.expect.max_error)?,
            expect_force: self
                .optional_positive("expect.steady_force_error", &raw.expect.steady_force_error)?,
            expect_orientation,
            expect_refused: raw.expect.refused,
            expect_saturation: self
                .optional_positive("expect.saturation", &raw.expect.saturation)?
                .unwrap_or(DEFAULT_SATURATION),
            plant_friction,
            contact,
            limits,
            thesis,
            compare,
        })
    }

    /// Passive joints, 1-based in the file, 0-based here; each once.
    fn passive(&self, joints: &[usize], dof: usize) -> Result<Vec<usize>, Error> {
        let mut passive = vec![];
        for (i, &joint) in joints.iter().enumerate() {
            if joint == 0 || joint > dof {
                return Err(self.invalid(
                    &format!("passive[{i}]"),
                    format!("joint {joint} does not exist; joints are 1 to {dof}"),
                ));
            }
            if passive.contains(&(joint - 1)) {
                return Err(self.invalid(
                    &format!("passive[{i}]"),
                    format!("joint {joint} is listed twice; name each passive joint once"),
                ));
            }
            passive.push(joint - 1);
        }
        Ok(passive)
    }

    /// The law and its gains.
    fn controller(&self, c: &RawController) -> Result<Controller, Error> {
        let law = Law::NAMES
            .iter()
            .find(|(n, _)| *n == c.law)
            .map(|(_, l)| *l)
            .ok_or_else(|| {
                let names: Vec<_> = Law::NAMES.iter().map(|(n, _)| *n).collect();
                self.invalid(
                    "controller.law",
                    format!("unknown law `{}`; laws: {}", c.law, names.join(", ")),
                )
            })?;
        let gain = |field: &str, scalar: &Option<Scalar>| {
            scalar
                .as_ref()
                .map_or(Ok(0.0), |s| self.non_negative(field, s))
        };
        let force_gain = c
            .force_gain
            .as_ref()
            .map_or(Ok(0.0), |s| self.number("controller.force_gain", s))?;
        if force_gain.abs() >= 1.0 {
            return Err(self.invalid("controller.force_gain", format!("must lie in (-1, 1) for the sampled force loop to converge (got {force_gain}), docs/control.md §4.2")));
        }
        let aghili = match c.inertia.as_deref() {
            None | Some("mistry_righetti") => false,
            Some("aghili") => true,
            Some(other) => {
                return Err(self.invalid(
                    "controller.inertia",
                    format!("unknown `{other}`; use mistry_righetti or aghili"),
                ))
            }
        };
        let compensation = match c.compensation.as_deref() {
            None | Some("inertia_weighted") => Compensation::InertiaWeighted,
            Some("acceleration") => Compensation::Acceleration,
            Some("minimum_norm") => Compensation::MinimumNorm,
            Some(other) => {
                return Err(self.invalid(
                    "controller.compensation",
                    format!("unknown `{other}`; use inertia_weighted (the default), acceleration or minimum_norm (docs/control.md §5.5)"),
                ))
            }
        };
        Ok(Controller {
            law,
            compensation,
            kp: gain("controller.kp", &c.kp)?,
            kd: gain("controller.kd", &c.kd)?,
            force_gain,
            aghili,
        })
    }

    /// Duration, control period, settle time and output interval, in order.
    fn timing(&self, raw: &RawScenario) -> Result<Timing, Error> {
        let duration = self.positive("duration", &raw.duration)?;
        let dt = raw
            .dt
            .as_ref()
            .map_or(Ok(1e-3), |s| self.positive("dt", s))?;
        if dt > duration {
            return Err(self.invalid(
                "dt",
                format!("is longer than the duration ({dt} > {duration})"),
            ));
        }
        let settle = raw
            .settle
            .as_ref()
            .map_or(Ok(0.8 * duration), |s| self.non_negative("settle", s))?;
        if settle >= duration {
            return Err(self.invalid(
                "settle",
                format!("must come before the end of the run ({settle} >= {duration})"),
            ));
        }
        let output_dt = raw
            .output_dt
            .as_ref()
            .map_or(Ok(dt.max(0.005)), |s| self.positive("output_dt", s))?;
        if output_dt < dt {
            return Err(self.invalid(
                "output_dt",
                format!("must be at least dt ({output_dt} < {dt})"),
            ));
        }
        Ok(Timing {
            duration,
            dt,
            settle,
            output_dt,
        })
    }

    /// The PHANTOM-style current limits: torque constants, channel and total (A).
    #[allow(clippy::type_complexity)] // the Scenario field's own type
    fn saturation(
        &self,
        raw: Option<&RawSaturation>,
        dof: usize,
        robot_has: &str,
    ) -> Result<Option<(Vec<f64>, f64, f64)>, Error> {
        let Some(s) = raw else { return Ok(None) };
        let kt = self.joint_numbers(
            "saturation.torque_constant",
            &s.torque_constant,
            dof,
            robot_has,
        )?;
        if let Some(i) = kt.iter().position(|k| *k <= 0.0) {
            return Err(self.invalid(
                &self.entry("saturation.torque_constant", i, true),
                "must be > 0 (N m/A)",
            ));
        }
        let channel = s
            .channel
            .as_ref()
            .map_or(Ok(1.6), |x| self.positive("saturation.channel", x))?;
        let total = s
            .total
            .as_ref()
            .map_or(Ok(2.2), |x| self.positive("saturation.total", x))?;
        Ok(Some((kt, channel, total)))
    }

    /// Encoder and torque noise, the velocity filter's natural frequency and the seed.
    fn noise(
        &self,
        raw: Option<&RawNoise>,
        dof: usize,
        robot_has: &str,
    ) -> Result<Option<NoiseSpec>, Error> {
        let Some(n) = raw else { return Ok(None) };
        let field = "noise.torque";
        let torque = match &n.torque {
            None => vec![0.0; dof],
            Some(RawPerJoint::All(x)) => vec![self.non_negative(field, x)?; dof],
            Some(RawPerJoint::Each(xs)) => {
                let values = self.joint_numbers(field, xs, dof, robot_has)?;
                for (i, x) in values.iter().enumerate() {
                    if *x < 0.0 {
                        let entry = self.entry(field, i, true);
                        return Err(self.invalid(&entry, format!("must be >= 0 (got {x})")));
                    }
                }
                values
            }
        };
        Ok(Some(NoiseSpec {
            encoder: n
                .encoder
                .as_ref()
                .map_or(Ok(0.0), |x| self.non_negative("noise.encoder", x))?,
            filter_wn: n
                .filter_wn
                .as_ref()
                .map(|x| self.positive("noise.filter_wn", x))
                .transpose()?,
            torque,
            seed: n.seed,
        }))
    }

    /// `reference.trajectory`'s file, read relative to the scenario's
    /// folder: joint positions for a joint law, the linear task axes'
    /// coordinates for a task law.
    fn trajectory(
        &self,
        raw: &RawReference,
        law: Law,
        dof: usize,
        task_axes: &[usize],
    ) -> Result<Option<Trajectory>, Error> {
        let field = "reference.trajectory";
        let Some(given) = &raw.trajectory else {
            return Ok(None);
        };
        let (other, given_too) = match law.is_task_space() {
            true => ("reference.task", raw.task.is_some()),
            false => ("reference.joints", raw.joints.is_some()),
        };
        if given_too {
            return Err(self.invalid(
                field,
                format!("give {other} or reference.trajectory, not both"),
            ));
        }
        let axes: Vec<&str> = task_axes
            .iter()
            .filter(|a| **a < 3)
            .map(|a| ["x", "y", "z"][*a])
            .collect();
        if law.is_task_space() && axes.is_empty() {
            return Err(self.invalid(
                field,
                "a task trajectory gives the linear axes' coordinates, and controller.task has none (x, y, z)",
            ));
        }
        let (file, periodic) = match given {
            RawTrajectory::File(file) => (file, false),
            RawTrajectory::Given(t) => (&t.file, t.periodic),
        };
        let path = self.folder.join(file);
        // Named as the user would reach it: beside the scenario as given.
        let display = Path::new(self.file)
            .parent()
            .unwrap_or(Path::new(""))
            .join(file)
            .display()
            .to_string();
        let loaded = match law.is_task_space() {
            true => Trajectory::load_task(&path, &display, &axes, periodic),
            false => Trajectory::load(&path, &display, dof, periodic),
        };
        match loaded {
            Ok(trajectory) => Ok(Some(trajectory)),
            // A file that cannot be read is the scenario's error; one that
            // reads badly names its own line and column.
            Err(Error {
                kind: ErrorKind::Read(reason),
                ..
            }) => Err(Error::at(
                self.file,
                field,
                ErrorKind::Read(format!("cannot read {display}: {reason}")),
            )),
            Err(e) => Err(e),
        }
    }

    /// `initial`'s q and qd; without it, the trajectory's first sample.
    fn initial(
        &self,
        raw: Option<&RawInitial>,
        trajectory: Option<&Trajectory>,
        dof: usize,
        robot_has: &str,
    ) -> Result<(Vec<f64>, Vec<f64>), Error> {
        let Some(initial) = raw else {
            return match trajectory {
                Some(t) => {
                    let [q, qd, _] = t.first();
                    Ok((q, qd))
                }
                None => Err(self.invalid(
                    "initial",
                    "missing: initial.q, one value per joint (only a joint law's reference.trajectory supplies its own start)",
                )),
            };
        };
        let q0 = self.joint_numbers("initial.q", &initial.q, dof, robot_has)?;
        let qd0 = match &initial.qd {
            Some(qd) => self.joint_numbers("initial.qd", qd, dof, robot_has)?,
            None => vec![0.0; dof],
        };
        Ok((q0, qd0))
    }

    fn optional_positive(
        &self,
        field: &str,
        scalar: &Option<Scalar>,
    ) -> Result<Option<f64>, Error> {
        scalar.as_ref().map(|s| self.positive(field, s)).transpose()
    }

    fn constraint(&self, raw: Option<&RawConstraint>, dof: usize) -> Result<ConstraintSpec, Error> {
        let Some(raw) = raw else {
            return Ok(ConstraintSpec::None);
        };
        let given = [
            raw.plane.is_some(),
            raw.point.is_some(),
            raw.joint.is_some(),
        ]
        .iter()
        .filter(|x| **x)
        .count();
        if given != 1 {
            return Err(self.invalid(
                "constraint",
                format!(
                    "needs exactly one of plane, point, joint (got {given}); leave it out for none"
                ),
            ));
        }
        if let Some(plane) = &raw.plane {
            let n = self.numbers("constraint.plane.normal", &plane.normal, 3, "a normal")?;
            if n.iter().all(|x| *x == 0.0) {
                return Err(self.invalid("constraint.plane.normal", "must not be zero"));
            }
            return Ok(ConstraintSpec::Plane {
                normal: [n[0], n[1], n[2]],
                offset: self.anchor("constraint.plane.offset", &plane.offset)?,
                unilateral: plane.unilateral,
            });
        }
        match &raw.point {
            Some(RawPoint::Named(name)) if name.trim() == "start" => {
                return Ok(ConstraintSpec::Point(None))
            }
            Some(RawPoint::Named(name)) => {
                return Err(self.invalid(
                    "constraint.point",
                    format!("`{name}` is not a point; give [x, y, z] or `start`"),
                ));
            }
            Some(RawPoint::At(point)) => {
                let p = self.numbers("constraint.point", point, 3, "a point")?;
                return Ok(ConstraintSpec::Point(Some([p[0], p[1], p[2]])));
            }
            None => {}
        }
        let Some(joint) = &raw.joint else {
            return Ok(ConstraintSpec::None);
        };
        if joint.index == 0 || joint.index > dof {
            return Err(self.invalid(
                "constraint.joint.index",
                format!(
                    "joint {} does not exist; joints are 1 to {dof}",
                    joint.index
                ),
            ));
        }
        Ok(ConstraintSpec::Joint {
            index: joint.index - 1,
            value: self.anchor("constraint.joint.value", &joint.value)?,
        })
    }

    /// R_d of the angular axes: `start` (None), roll-pitch-yaw (URDF's fixed
    /// x-y-z angles) or a unit quaternion (w, x, y, z).
    fn orientation(
        &self,
        raw: &RawReference,
        task_axes: &[usize],
    ) -> Result<Option<[[f64; 3]; 3]>, Error> {
        let field = "reference.orientation";
        let Some(orientation) = &raw.orientation else {
            return Ok(None);
        };
        if !task_axes.iter().any(|a| *a >= 3) {
            return Err(self.invalid(
                field,
                "only rotation axes (rx, ry, rz in controller.task) follow an orientation",
            ));
        }
        let rotation = match orientation {
            RawOrientation::Named(name) if name.trim() == "start" => return Ok(None),
            RawOrientation::Named(name) => {
                return Err(self.invalid(
                    field,
                    format!("`{name}` is not an orientation; give `start`, {{rpy: [r, p, y]}} or {{quaternion: [w, x, y, z]}}"),
                ))
            }
            RawOrientation::Given(RawRotation { rpy: Some(rpy), quaternion: None }) => {
                let a = self.numbers(&format!("{field}.rpy"), rpy, 3, "roll, pitch, yaw")?;
                nalgebra::Rotation3::from_euler_angles(a[0], a[1], a[2]).into_inner()
            }
            RawOrientation::Given(RawRotation { rpy: None, quaternion: Some(q) }) => {
                let q = self.numbers(&format!("{field}.quaternion"), q, 4, "w, x, y, z")?;
                let q = nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]);
                if q.norm() < 1e-9 {
                    return Err(self.invalid(&format!("{field}.quaternion"), "must not be zero"));
                }
                nalgebra::UnitQuaternion::from_quaternion(q)
                    .to_rotation_matrix()
                    .into_inner()
            }
            RawOrientation::Given(_) => {
                return Err(self.invalid(field, "needs exactly one of rpy, quaternion"))
            }
        };
        Ok(Some(core::array::from_fn(|i| {
            core::array::from_fn(|j| rotation[(i, j)])
        })))
    }

    /// The thesis's words and numbers; each number names a metric and an
    /// axis the run reports (`e1`... per joint, a task axis, `f1`... or
    /// `lambda1`... for forces) and how ours must relate to it.
    fn thesis(
        &self,
        raw: Option<&RawThesis>,
        dof: usize,
    ) -> Result<(Option<String>, Vec<Comparison>), Error> {
        let numbers = match raw {
            None => return Ok((None, vec![])),
            Some(RawThesis::Text(text)) => return Ok((Some(text.clone()), vec![])),
            Some(RawThesis::Numbers(numbers)) => numbers,
        };
        let mut compare = vec![];
        for (i, c) in numbers.compare.iter().enumerate() {
            let field = format!("thesis.compare[{i}]");
            let metric = Metric::NAMES
                .iter()
                .find(|(name, _)| *name == c.metric)
                .map(|(_, m)| *m)
                .ok_or_else(|| {
                    let names: Vec<_> = Metric::NAMES.iter().map(|(n, _)| *n).collect();
                    self.invalid(
                        &format!("{field}.metric"),
                        format!(
                            "unknown metric `{}`; metrics: {}",
                            c.metric,
                            names.join(", ")
                        ),
                    )
                })?;
            let known_axis = |prefix: &str| {
                c.axis
                    .strip_prefix(prefix)
                    .and_then(|n| n.parse::<usize>().ok())
                    .is_some_and(|n| (1..=dof).contains(&n))
            };
            let valid = known_axis("e")
                || known_axis("f")
                || known_axis("f_hat")
                || known_axis("lambda")
                || AXIS_NAMES.contains(&c.axis.as_str());
            if !valid {
                return Err(self.invalid(
                    &format!("{field}.axis"),
                    format!(
                        "unknown axis `{}`; axes are e1 to e{dof} (joints), f1 to f{dof} (joint forces), f_hat1 to f_hat{dof} (their sensorless estimates), lambda1... (constraint rows), or a task axis ({})",
                        c.axis,
                        AXIS_NAMES.join(", ")
                    ),
                ));
            }
            let agreement = match (c.upper_bound, &c.factor, c.differs) {
                (true, None, false) => Agreement::UpperBound,
                (false, None, true) => Agreement::Differs,
                (false, Some(f), false) => {
                    let factor = self.positive(&format!("{field}.factor"), f)?;
                    if factor < 1.0 {
                        return Err(self.invalid(
                            &format!("{field}.factor"),
                            format!("must be at least 1 (got {factor})"),
                        ));
                    }
                    Agreement::Factor(factor)
                }
                _ => {
                    return Err(self.invalid(
                        &field,
                        "needs exactly one of upper_bound: true, factor: F, differs: true",
                    ))
                }
            };
            compare.push(Comparison {
                metric,
                axis: c.axis.clone(),
                thesis: self.positive(&format!("{field}.value"), &c.value)?,
                agreement,
                why: c.why.clone().unwrap_or_default(),
            });
        }
        Ok((Some(numbers.reports.clone()), compare))
    }

    /// The integral action of a task law: Ki and the most acceleration it commands.
    fn integral(&self, raw: Option<&RawIntegral>, law: Law) -> Result<Option<IntegralSpec>, Error> {
        let Some(i) = raw else { return Ok(None) };
        self.task_laws_only("controller.integral", law)?;
        Ok(Some(IntegralSpec {
            ki: self.positive("controller.integral.ki", &i.ki)?,
            limit: self.positive("controller.integral.limit", &i.limit)?,
            zone: match &i.zone {
                Some(zone) => self.positive("controller.integral.zone", zone)?,
                None => f64::INFINITY,
            },
        }))
    }

    /// An error naming `field` unless `law` is a task law.
    fn task_laws_only(&self, field: &str, law: Law) -> Result<(), Error> {
        match law.is_task_space() {
            true => Ok(()),
            false => Err(self.invalid(
                field,
                format!(
                    "is for task laws (task_motion, task_hybrid), not `{}`",
                    law.name()
                ),
            )),
        }
    }

    /// The posture of a task law: q (or `start`), Kq and Dq.
    fn posture(
        &self,
        raw: Option<&RawPosture>,
        law: Law,
        dof: usize,
        robot_has: &str,
    ) -> Result<Option<PostureSpec>, Error> {
        let Some(p) = raw else { return Ok(None) };
        if !law.is_task_space() {
            return Err(self.invalid(
                "controller.posture",
                format!(
                    "a posture fills a task's null space; `{}` is a joint law, whose reference sets every joint",
                    law.name()
                ),
            ));
        }
        let q = match &p.q {
            RawPoint::Named(name) if name.trim() == "start" => None,
            RawPoint::Named(name) => {
                return Err(self.invalid(
                    "controller.posture.q",
                    format!("`{name}` is not a posture; give one value per joint or `start`"),
                ))
            }
            RawPoint::At(q) => {
                Some(self.joint_numbers("controller.posture.q", q, dof, robot_has)?)
            }
        };
        Ok(Some(PostureSpec {
            q,
            kp: self.non_negative("controller.posture.kp", &p.kp)?,
            kd: self.non_negative("controller.posture.kd", &p.kd)?,
        }))
    }

    /// The plant's friction (`model` by default) and whether limits apply (yes by default).
    fn plant(
        &self,
        raw: Option<&RawPlant>,
        dof: usize,
        robot_has: &str,
    ) -> Result<(PlantFriction, bool), Error> {
        let Some(plant) = raw else {
            return Ok((PlantFriction::Model, true));
        };
        let friction = match &plant.friction {
            None => PlantFriction::Model,
            Some(RawPlantFriction::Named(name)) => match name.trim() {
                "model" => PlantFriction::Model,
                "none" => PlantFriction::Joints(vec![[0.0; 3]; dof]),
                other => {
                    return Err(self.invalid(
                        "plant.friction",
                        format!("unknown `{other}`; give model, none, or one {{viscous, coulomb, offset}} per joint"),
                    ))
                }
            },
            Some(RawPlantFriction::Joints(joints)) => {
                if joints.len() != dof {
                    return Err(self.invalid(
                        "plant.friction",
                        format!("has {} entries, {robot_has} needs {dof}", joints.len()),
                    ));
                }
                let mut out = vec![];
                for (i, j) in joints.iter().enumerate() {
                    let field = |name: &str| format!("{}: {name}", self.entry("plant.friction", i, true));
                    let or_zero = |name: &str, s: &Option<Scalar>, signed: bool| {
                        s.as_ref().map_or(Ok(0.0), |s| {
                            if signed {
                                self.number(&field(name), s)
                            } else {
                                self.non_negative(&field(name), s)
                            }
                        })
                    };
                    out.push([
                        or_zero("viscous", &j.viscous, false)?,
                        or_zero("coulomb", &j.coulomb, false)?,
                        or_zero("offset", &j.offset, true)?,
                    ]);
                }
                PlantFriction::Joints(out)
            }
        };
        Ok((friction, plant.limits.unwrap_or(true)))
    }

    /// `plant.contact`: the plane or point constraint, compliant in the plant.
    fn contact(
        &self,
        raw: Option<&RawPlant>,
        constraint: &ConstraintSpec,
    ) -> Result<Option<ContactSpec>, Error> {
        let Some(c) = raw.and_then(|p| p.contact.as_ref()) else {
            return Ok(None);
        };
        let friction = match &c.friction {
            Some(mu) => self.non_negative("plant.contact.friction", mu)?,
            None => 0.0,
        };
        match constraint {
            ConstraintSpec::Plane { .. } => {}
            ConstraintSpec::Point(_) if friction == 0.0 => {}
            ConstraintSpec::Point(_) => {
                return Err(self.invalid(
                    "plant.contact.friction",
                    "a point holds the tool every way, so nothing slides for friction to act on; leave it out (or 0) for a point",
                ))
            }
            _ => {
                return Err(self.invalid(
                    "plant.contact",
                    "is the plane or point constraint made compliant in the plant; give `constraint: {plane: ...}` or `{point: ...}` with it",
                ))
            }
        }
        Ok(Some(ContactSpec {
            stiffness: self.positive("plant.contact.stiffness", &c.stiffness)?,
            damping: self.non_negative("plant.contact.damping", &c.damping)?,
            friction,
        }))
    }

    fn task_axes(&self, c: &RawController, law: Law) -> Result<Vec<usize>, Error> {
        match (&c.task, law.is_task_space()) {
            (None, false) => Ok(vec![]),
            (Some(_), false) => Err(self.invalid(
                "controller.task",
                format!(
                    "only task laws take task axes; `{}` is a joint law",
                    law.name()
                ),
            )),
            (None, true) => Err(self.invalid(
                "controller.task",
                format!("`{}` needs the task axes, e.g. [x, y]", law.name()),
            )),
            (Some(axes), true) => {
                if !(1..=6).contains(&axes.len()) {
                    return Err(self.invalid(
                        "controller.task",
                        format!("needs 1 to 6 axes (got {})", axes.len()),
                    ));
                }
                let mut numbers: Vec<usize> = vec![];
                for name in axes {
                    let Some(axis) = AXIS_NAMES.iter().position(|n| n == name) else {
                        return Err(self.invalid(
                            "controller.task",
                            format!("unknown axis `{name}`; axes are {}", AXIS_NAMES.join(", ")),
                        ));
                    };
                    if numbers.contains(&axis) {
                        return Err(self
                            .invalid("controller.task", format!("axis `{name}` is given twice")));
                    }
                    numbers.push(axis);
                }
                Ok(numbers)
            }
        }
    }

    #[allow(clippy::type_complexity)]
    fn references(
        &self,
        raw: &RawReference,
        law: Law,
        dof: usize,
        robot_has: &str,
        task_axes: &[usize],
        constraint: &ConstraintSpec,
    ) -> Result<(Vec<Signal>, Vec<Signal>), Error> {
        if law.is_task_space() {
            if raw.joints.is_some() {
                return Err(self.invalid("reference.joints", "a task law follows reference.task"));
            }
            let task = match (&raw.task, &raw.trajectory) {
                (Some(task), _) => task,
                (None, Some(_)) => return Ok((vec![], vec![])),
                (None, None) => {
                    return Err(self.invalid(
                        "reference.task",
                        "missing: one signal per linear task axis (x, y, z), or a reference.trajectory file",
                    ))
                }
            };
            let linear = task_axes.iter().filter(|a| **a < 3).count();
            if task.len() != linear {
                return Err(self.invalid(
                    "reference.task",
                    format!(
                        "has {} components; controller.task has {linear} linear axes (x, y, z), one signal each (rotations follow reference.orientation)",
                        task.len()
                    ),
                ));
            }
            let signals = self.signals("reference.task", task, linear, "controller.task", false)?;
            if signals.contains(&Signal::Solve) || signals.contains(&Signal::Start) {
                return Err(self.invalid(
                    "reference.task",
                    "`solve` and `start` apply to joint references only",
                ));
            }
            return Ok((vec![], signals));
        }
        if raw.task.is_some() {
            return Err(self.invalid("reference.task", "a joint law follows reference.joints"));
        }
        let joints = match &raw.joints {
            Some(j) => self.signals("reference.joints", j, dof, robot_has, true)?,
            None if raw.trajectory.is_some() => return Ok((vec![], vec![])),
            None => {
                return Err(self.invalid(
                    "reference.joints",
                    format!(
                    "missing: `{}` follows one signal per joint, or a reference.trajectory file",
                    law.name()
                ),
                ))
            }
        };
        let solved = joints.iter().filter(|s| **s == Signal::Solve).count();
        let one_row = matches!(
            constraint,
            ConstraintSpec::Plane { .. } | ConstraintSpec::Joint { .. }
        );
        if solved > 1 || (solved == 1 && !one_row) {
            return Err(self.invalid(
                "reference.joints",
                "`solve` needs a one-row constraint (plane or joint) and at most one solved joint",
            ));
        }
        if let ConstraintSpec::Joint { index, .. } = constraint {
            let solved_joint = joints.iter().position(|s| *s == Signal::Solve);
            if solved_joint.is_some_and(|j| j != *index) {
                return Err(self.invalid(
                    "reference.joints",
                    format!(
                        "with joint {} held, `solve` can only stand for joint {}",
                        index + 1,
                        index + 1
                    ),
                ));
            }
        }
        Ok((joints, vec![]))
    }

    fn force(
        &self,
        raw: Option<&RawForce>,
        law: Law,
        dof: usize,
        constraint: &ConstraintSpec,
    ) -> Result<Option<ForceSpec>, Error> {
        let rows = match constraint {
            ConstraintSpec::None => 0,
            ConstraintSpec::Point(_) => 3,
            _ => 1,
        };
        let Some(raw) = raw else {
            if law.controls_force() {
                return Err(self.invalid(
                    "force",
                    format!(
                        "`{}` controls a contact force: give force.lambda or force.joint",
                        law.name()
                    ),
                ));
            }
            return Ok(None);
        };
        if !law.controls_force() {
            return Err(self.invalid(
                "force",
                format!("`{}` does not control a force", law.name()),
            ));
        }
        if rows == 0 {
            return Err(self.invalid("force", "a force law needs a constraint"));
        }
        match (&raw.lambda, &raw.joint) {
            (Some(l), None) => Ok(Some(ForceSpec::Lambda(self.numbers(
                "force.lambda",
                l,
                rows,
                "the constraint",
            )?))),
            (None, Some(j)) if law != Law::TaskHybrid => Ok(Some(ForceSpec::Joint(self.numbers(
                "force.joint",
                j,
                dof,
                "the robot",
            )?))),
            (None, Some(_)) => Err(self.invalid(
                "force.joint",
                "task_hybrid takes the force in constraint coordinates: force.lambda",
            )),
            _ => Err(self.invalid(
                "force",
                "give exactly one of lambda (constraint coordinates) or joint (N m per joint)",
            )),
        }
    }
}

/// The law and its gains, as validated.
struct Controller {
    law: Law,
    kp: f64,
    kd: f64,
    force_gain: f64,
    aghili: bool,
    compensation: Compensation,
}

/// The run's times, as validated.
struct Timing {
    duration: f64,
    dt: f64,
    settle: f64,
    output_dt: f64,
}
