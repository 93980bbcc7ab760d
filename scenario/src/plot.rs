//! PNG figures of a run in the style of the thesis's: joint positions and
//! velocities against the desired, input torques, constraint forces (the
//! plant's, the estimate and the desired), the end-effector force (the
//! multipliers and the tool force), the tool position and velocity, and
//! under a task law the null-space torque beneath the input.
//!
//! Rendered in memory with plotters and a bundled font (no system font or
//! graphics library), encoded with `png`, written atomically by the caller.

use crate::record::{Recording, Sample};
use plotters::prelude::*;
use plotters::style::FontStyle;

/// Width of every figure (pixels).
pub const WIDTH: u32 = 1000;
/// Height of every figure (pixels).
pub const HEIGHT: u32 = 720;

/// DejaVu Sans cut to ASCII (`assets/LICENSE-DejaVu.txt`).
static FONT: &[u8] = include_bytes!("../assets/DejaVuSans-ascii.ttf");

/// One curve: legend, colour, points.
struct Series {
    label: String,
    color: RGBColor,
    dashed: bool,
    points: Vec<(f64, f64)>,
}

/// A per-joint quantity of a sample: `(sample, joint) -> value`.
type JointValue<'a> = &'a dyn Fn(&Sample, usize) -> f64;

/// One panel: its y label and curves.
struct Panel {
    y_label: String,
    series: Vec<Series>,
}

const ACTUAL: RGBColor = RGBColor(31, 119, 180);
const DESIRED: RGBColor = RGBColor(214, 39, 40);
const ESTIMATE: RGBColor = RGBColor(44, 160, 44);
const PALETTE: [RGBColor; 7] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
];

fn series(
    label: impl Into<String>,
    color: RGBColor,
    samples: &[&Sample],
    value: impl Fn(&Sample) -> f64,
) -> Series {
    let dashed = color == DESIRED || color == ESTIMATE;
    Series {
        label: label.into(),
        color,
        dashed,
        points: samples.iter().map(|s| (s.t, value(s))).collect(),
    }
}

/// The figures of a run: `(file stem, PNG bytes)`.
///
/// # Errors
/// A message if plotting or encoding fails.
pub fn figures(recording: &Recording) -> Result<Vec<(&'static str, Vec<u8>)>, String> {
    let s: &[&Sample] = &recording.output_samples().collect::<Vec<_>>();
    let n = recording.dof;
    let name = &recording.scenario.name;
    let per_joint = |quantity: &str,
                     unit: &str,
                     actual: &dyn Fn(&Sample, usize) -> f64,
                     desired: Option<JointValue>| {
        (0..n)
            .map(|i| {
                let mut curves = vec![series(format!("{quantity}{}", i + 1), ACTUAL, s, |x| {
                    actual(x, i)
                })];
                if let Some(d) = desired {
                    curves.push(series(format!("{quantity}{}_d", i + 1), DESIRED, s, |x| {
                        d(x, i)
                    }));
                }
                Panel {
                    y_label: format!("{quantity}{} ({unit})", i + 1),
                    series: curves,
                }
            })
            .collect::<Vec<_>>()
    };
    let task = !recording.scenario.task_axes.is_empty();
    let joint_desired: Option<JointValue> = if task {
        None
    } else {
        Some(&|x: &Sample, i| x.q_d[i])
    };
    let velocity_desired: Option<JointValue> = if task {
        None
    } else {
        Some(&|x: &Sample, i| x.qd_d[i])
    };
    // The joint figures say what their angles are, where the file does.
    let angles = recording
        .scenario
        .angles
        .as_ref()
        .map_or(String::new(), |a| format!(" ({a})"));
    let mut out = vec![
        (
            "joints",
            render(
                &format!("{name}: joint positions{angles}"),
                &per_joint("q", "rad", &|x, i| x.q[i], joint_desired),
            )?,
        ),
        (
            "velocities",
            render(
                &format!("{name}: joint velocities{angles}"),
                &per_joint("qd", "rad/s", &|x, i| x.qd[i], velocity_desired),
            )?,
        ),
    ];
    let per_joint_curves = |label: &str, value: &dyn Fn(&Sample, usize) -> f64| {
        (0..n)
            .map(|i| {
                series(
                    format!("{label}{}", i + 1),
                    PALETTE[i % PALETTE.len()],
                    s,
                    |x| value(x, i),
                )
            })
            .collect()
    };
    let mut torques = vec![Panel {
        y_label: "torque (N m)".into(),
        series: per_joint_curves("tau", &|x, i| x.tau[i]),
    }];
    // Under a task law, the thesis's figures 5.14, 5.17 and 5.19 put the
    // null-space torque N_P tau beneath the input.
    if task {
        torques.push(Panel {
            y_label: "null-space torque (N m)".into(),
            series: per_joint_curves("tau_null", &|x, i| {
                x.null_space_torque.get(i).copied().unwrap_or(f64::NAN)
            }),
        });
    }
    let title = match task {
        true => format!("{name}: input and null-space torques"),
        false => format!("{name}: input torques"),
    };
    out.push(("torques", render(&title, &torques)?));
    if recording.rows > 0 {
        let forces: Vec<Panel> = (0..n)
            .map(|i| Panel {
                y_label: format!("Gamma_c{} (N m)", i + 1),
                series: vec![
                    series("plant", ACTUAL, s, |x| x.gamma_c[i]),
                    series("estimate", ESTIMATE, s, |x| x.gamma_c_hat[i]),
                    series("desired", DESIRED, s, |x| x.gamma_d[i]),
                ],
            })
            .collect();
        out.push((
            "forces",
            render(&format!("{name}: constraint forces"), &forces)?,
        ));
        let mut contact: Vec<Panel> = (0..recording.rows)
            .map(|k| Panel {
                y_label: format!("lambda{} (N)", k + 1),
                series: vec![
                    series("plant", ACTUAL, s, |x| x.lambda[k]),
                    series("desired", DESIRED, s, |x| x.lambda_d[k]),
                ],
            })
            .collect();
        let axes = ["F_x", "F_y", "F_z"];
        contact.extend((0..3).map(|a| Panel {
            y_label: format!("{} (N)", axes[a]),
            series: vec![series(axes[a], ACTUAL, s, |x| x.tool_force[a])],
        }));
        out.push((
            "contact",
            render(
                &format!("{name}: end-effector force on the environment"),
                &contact,
            )?,
        ));
    }
    let axes = ["x", "y", "z"];
    let tool: Vec<Panel> = (0..3)
        .map(|a| {
            let mut curves = vec![series(axes[a], ACTUAL, s, |x| x.x[a])];
            if let Some(k) = recording.scenario.linear_axes().position(|t| t == a) {
                curves.push(series(format!("{}_d", axes[a]), DESIRED, s, |x| x.x_d[k]));
            }
            Panel {
                y_label: format!("{} (m)", axes[a]),
                series: curves,
            }
        })
        .collect();
    out.push((
        "tool",
        render(&format!("{name}: end-effector position"), &tool)?,
    ));
    // The linear velocity always; the angular one when the task turns the tool.
    let angular = recording.scenario.task_axes.iter().any(|a| *a >= 3);
    let names = ["vx", "vy", "vz", "wx", "wy", "wz"];
    let velocity: Vec<Panel> = (0..if angular { 6 } else { 3 })
        .map(|a| Panel {
            y_label: format!("{} ({})", names[a], if a < 3 { "m/s" } else { "rad/s" }),
            series: vec![series(names[a], ACTUAL, s, |x| x.tool_velocity[a])],
        })
        .collect();
    out.push((
        "tool_velocity",
        render(&format!("{name}: end-effector velocity"), &velocity)?,
    ));
    // Rotation axes have no coordinate to plot against a target: their error
    // d . log(R_d R^T) is what converges.
    let rotations: Vec<Panel> = recording
        .scenario
        .task_axes
        .iter()
        .enumerate()
        .filter(|(_, a)| **a >= 3)
        .map(|(k, a)| {
            let label = format!("e_{}", crate::format::AXIS_NAMES[*a]);
            Panel {
                y_label: format!("{label} (rad)"),
                series: vec![series(label, ACTUAL, s, |x| x.task_error[k])],
            }
        })
        .collect();
    if !rotations.is_empty() {
        out.push((
            "orientation",
            render(&format!("{name}: tool orientation error"), &rotations)?,
        ));
    }
    Ok(out)
}

/// Measured against predicted torque, a panel per joint (up to 7): the
/// identification's check figure. `measured[k]` and `predicted[k]` are
/// sample k's torques.
///
/// # Errors
/// A message if plotting or encoding fails.
pub fn torque_prediction(
    title: &str,
    t: &[f64],
    measured: &[Vec<f64>],
    predicted: &[Vec<f64>],
) -> Result<Vec<u8>, String> {
    let joints = measured.first().map_or(0, Vec::len).min(PALETTE.len());
    let curve = |label: String, color, dashed, rows: &[Vec<f64>], j: usize| Series {
        label,
        color,
        dashed,
        points: t.iter().zip(rows).map(|(&t, row)| (t, row[j])).collect(),
    };
    let panels: Vec<Panel> = (0..joints)
        .map(|j| Panel {
            y_label: format!("tau{} (N m)", j + 1),
            series: vec![
                curve("measured".to_string(), ACTUAL, false, measured, j),
                curve("predicted".to_string(), DESIRED, true, predicted, j),
            ],
        })
        .collect();
    render(title, &panels)
}

fn render(title: &str, panels: &[Panel]) -> Result<Vec<u8>, String> {
    static REGISTER: std::sync::Once = std::sync::Once::new();
    REGISTER.call_once(|| {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
    let mut rgb = vec![0u8; (WIDTH * HEIGHT * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (WIDTH, HEIGHT)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let root = root
            .titled(title, ("sans-serif", 22))
            .map_err(|e| e.to_string())?;
        let areas = root.split_evenly((panels.len(), 1));
        for (i, (panel, area)) in panels.iter().zip(areas.iter()).enumerate() {
            draw_panel(panel, area, i + 1 == panels.len())?;
        }
        root.present().map_err(|e| e.to_string())?;
    }
    encode(&rgb)
}

fn draw_panel<DB: DrawingBackend>(
    panel: &Panel,
    area: &DrawingArea<DB, plotters::coord::Shift>,
    last: bool,
) -> Result<(), String> {
    let points = panel.series.iter().flat_map(|s| s.points.iter());
    let (mut t0, mut t1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for (t, y) in points.filter(|(_, y)| y.is_finite()) {
        (t0, t1, y0, y1) = (t0.min(*t), t1.max(*t), y0.min(*y), y1.max(*y));
    }
    if !t0.is_finite() {
        (t0, t1, y0, y1) = (0.0, 1.0, -1.0, 1.0);
    }
    // A flat curve gets a band around it, so its axis still has ticks.
    // Ranges under 1e-12 (in SI units) are rounding noise: drawn as flat.
    let pad = if y1 - y0 > 1e-12 * y0.abs().max(y1.abs()).max(1.0) {
        (y1 - y0) * 0.08
    } else {
        (0.1 * y0.abs()).max(1e-3)
    };
    let mut chart = ChartBuilder::on(area)
        .margin(6)
        .x_label_area_size(if last { 34 } else { 16 })
        .y_label_area_size(84)
        .build_cartesian_2d(t0..t1.max(t0 + 1e-9), (y0 - pad)..(y1 + pad))
        .map_err(|e| e.to_string())?;
    let span = (y1 - y0) + 2.0 * pad;
    let tick = move |v: &f64| tick_label(*v, span);
    let mut mesh = chart.configure_mesh();
    mesh.y_desc(panel.y_label.as_str())
        .y_labels(5)
        .x_labels(10)
        .y_label_formatter(&tick)
        .label_style(("sans-serif", 13));
    if last {
        mesh.x_desc("t (s)");
    }
    mesh.draw().map_err(|e| e.to_string())?;
    for s in &panel.series {
        let color = s.color;
        let drawn = if s.dashed {
            chart.draw_series(DashedLineSeries::new(
                s.points.iter().copied(),
                8,
                5,
                color.stroke_width(2),
            ))
        } else {
            chart.draw_series(LineSeries::new(
                s.points.iter().copied(),
                color.stroke_width(2),
            ))
        };
        drawn
            .map_err(|e| e.to_string())?
            .label(s.label.as_str())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
            });
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK.mix(0.3))
        .label_font(("sans-serif", 13))
        .draw()
        .map_err(|e| e.to_string())
}

/// A tick value with as many digits as the axis span needs, never `-0.0`.
fn tick_label(value: f64, span: f64) -> String {
    let magnitude = value.abs().max(span);
    if magnitude != 0.0 && !(1e-3..1e4).contains(&magnitude) || span < 1e-3 * value.abs() {
        return format!("{value:.1e}");
    }
    let decimals = (1.0 - span.log10().floor()).clamp(0.0, 8.0) as usize;
    let text = format!("{value:.decimals$}");
    if text
        .trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        "0".to_string()
    } else {
        text
    }
}

fn encode(rgb: &[u8]) -> Result<Vec<u8>, String> {
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, WIDTH, HEIGHT);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    // Mostly white with thin lines: the strong setting shrinks a figure about tenfold.
    encoder.set_compression(png::Compression::Best);
    encoder.set_filter(png::FilterType::Paeth);
    let mut writer = encoder.write_header().map_err(|e| e.to_string())?;
    writer.write_image_data(rgb).map_err(|e| e.to_string())?;
    writer.finish().map_err(|e| e.to_string())?;
    Ok(bytes)
}
