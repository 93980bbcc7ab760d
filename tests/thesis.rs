//! The generated PHANTOM Omni against the thesis's printed closed forms
//! (equations 3.21-3.30) and the corrected ones (docs/phantom.md, "Dynamics, corrected"), on the
//! parameters of `robots/phantom_omni.yaml`. Each misprint is named by its
//! equation; each correctly printed equation is confirmed.

use nalgebra::{Matrix3, Vector3};
use projdyn_robots::phantom_omni;
use projdyn_tests::{load_dh, Rng};

/// The parameters the closed forms are written in.
struct Parameters {
    l1: f64,
    l2: f64,
    m2: f64,
    m3: f64,
    izz1: f64,
    ixx2: f64,
    iyy2: f64,
    izz2: f64,
    ixx3: f64,
    iyy3: f64,
    izz3: f64,
    g: f64,
}

fn parameters() -> Parameters {
    let robot = load_dh("robots/phantom_omni.yaml");
    let link = |i: usize| robot.joints[i].link;
    let tool = robot.tool.map(|t| t.a).unwrap_or_default();
    Parameters {
        l1: robot.joints[2].dh.a,
        l2: tool,
        m2: link(1).mass,
        m3: link(2).mass,
        izz1: link(0).inertia[2][2],
        ixx2: link(1).inertia[0][0],
        iyy2: link(1).inertia[1][1],
        izz2: link(1).inertia[2][2],
        ixx3: link(2).inertia[0][0],
        iyy3: link(2).inertia[1][1],
        izz3: link(2).inertia[2][2],
        g: -robot.gravity[2],
    }
}

/// A sampled state with the trigonometric shorthands of the thesis.
struct State {
    q: Vector3<f64>,
    qd: Vector3<f64>,
}

impl State {
    fn s(&self, angle: f64) -> f64 {
        angle.sin()
    }
    fn c(&self, angle: f64) -> f64 {
        angle.cos()
    }
}

fn states() -> Vec<State> {
    let mut rng = Rng::new(3_21);
    (0..200)
        .map(|_| State {
            q: Vector3::from_fn(|_, _| rng.uniform(-3.0, 3.0)),
            qd: Vector3::from_fn(|_, _| rng.uniform(-2.0, 2.0)),
        })
        .collect()
}

/// Spec section 7.2: the corrected M, b, g.
fn corrected(p: &Parameters, x: &State) -> (Matrix3<f64>, Vector3<f64>, Vector3<f64>) {
    let (q2, q3) = (x.q[1], x.q[2]);
    let q23 = q2 + q3;
    let (c2, s3, c3, s23, c23) = (x.c(q2), x.s(q3), x.c(q3), x.s(q23), x.c(q23));
    let s2 = x.s(q2);
    let m11 = p.izz1
        + p.ixx2 * s2 * s2
        + p.iyy2 * c2 * c2
        + p.ixx3 * s23 * s23
        + p.iyy3 * c23 * c23
        + p.m2 * (p.l1 * c2 / 2.0).powi(2)
        + p.m3 * (p.l1 * c2 + p.l2 * c23 / 2.0).powi(2);
    let m22 = p.izz2
        + p.izz3
        + p.m2 * p.l1 * p.l1 / 4.0
        + p.m3 * (p.l1 * p.l1 + p.l2 * p.l2 / 4.0 + p.l1 * p.l2 * c3);
    let m23 = p.izz3 + p.m3 * (p.l2 * p.l2 / 4.0 + p.l1 * p.l2 * c3 / 2.0);
    let m33 = p.izz3 + p.m3 * p.l2 * p.l2 / 4.0;
    let m = Matrix3::new(m11, 0.0, 0.0, 0.0, m22, m23, 0.0, m23, m33);
    let d2 = (2.0 * q2).sin() * (p.ixx2 - p.iyy2 - p.m2 * p.l1 * p.l1 / 4.0)
        + (2.0 * q23).sin() * (p.ixx3 - p.iyy3)
        - p.m3
            * (p.l1 * p.l1 * (2.0 * q2).sin()
                + p.l1 * p.l2 * (2.0 * q2 + q3).sin()
                + p.l2 * p.l2 / 4.0 * (2.0 * q23).sin());
    let d3 =
        (2.0 * q23).sin() * (p.ixx3 - p.iyy3) - p.m3 * p.l2 * s23 * (p.l1 * c2 + p.l2 * c23 / 2.0);
    let [qd1, qd2, qd3] = [x.qd[0], x.qd[1], x.qd[2]];
    let b = Vector3::new(
        d2 * qd1 * qd2 + d3 * qd1 * qd3,
        -d2 * qd1 * qd1 / 2.0 - p.m3 * p.l1 * p.l2 * s3 * (qd2 * qd3 + qd3 * qd3 / 2.0),
        -d3 * qd1 * qd1 / 2.0 + p.m3 * p.l1 * p.l2 * s3 * qd2 * qd2 / 2.0,
    );
    let g = Vector3::new(
        0.0,
        -p.g * ((p.m2 / 2.0 + p.m3) * p.l1 * c2 + p.m3 * p.l2 * c23 / 2.0),
        -p.g * p.m3 * p.l2 * c23 / 2.0,
    );
    (m, b, g)
}

fn generated(x: &State) -> (Matrix3<f64>, Vector3<f64>, Vector3<f64>) {
    (
        phantom_omni::mass_matrix(&x.q),
        phantom_omni::coriolis(&x.q, &x.qd),
        phantom_omni::gravity(&x.q),
    )
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * (1.0 + b.abs())
}

/// Asserts `printed` agrees with the generated value on every state.
fn assert_printed_correct(
    equation: &str,
    printed: impl Fn(&Parameters, &State) -> f64,
    actual: impl Fn(&State) -> f64,
) {
    let p = parameters();
    for (k, x) in states().iter().enumerate() {
        let (want, got) = (actual(x), printed(&p, x));
        assert!(
            close(got, want),
            "{equation}: state {k}: printed {got}, generated {want}"
        );
    }
}

/// Asserts `printed` disagrees with the generated value somewhere (a misprint), and returns
/// the largest disagreement.
fn assert_misprinted(
    equation: &str,
    printed: impl Fn(&Parameters, &State) -> f64,
    actual: impl Fn(&State) -> f64,
) -> f64 {
    let p = parameters();
    let worst = states()
        .iter()
        .map(|x| (printed(&p, x) - actual(x)).abs())
        .fold(0.0, f64::max);
    assert!(
        worst > 1e-6,
        "{equation}: the printed form agrees with the model; it is not a misprint"
    );
    worst
}

#[test]
fn spec_section_7_2_corrected_model_matches_the_generated_phantom() {
    let p = parameters();
    for (k, x) in states().iter().enumerate() {
        let (m, b, g) = generated(x);
        let (m_ref, b_ref, g_ref) = corrected(&p, x);
        for (name, got, want) in [
            ("M", m.as_slice(), m_ref.as_slice()),
            ("b", b.as_slice(), b_ref.as_slice()),
            ("g", g.as_slice(), g_ref.as_slice()),
        ] {
            for (i, (a, e)) in got.iter().zip(want).enumerate() {
                assert!(
                    close(*a, *e),
                    "{name}[{i}] at state {k}: generated {a}, docs/phantom.md {e}"
                );
            }
        }
    }
}

#[test]
fn thesis_eq3_21_m11_is_correct_as_printed() {
    assert_printed_correct(
        "3.21 m11",
        |p, x| {
            let (q2, q3) = (x.q[1], x.q[2]);
            let q23 = q2 + q3;
            (8.0 * x.s(q2).powi(2) * p.ixx2
                + 8.0 * x.s(q23).powi(2) * p.ixx3
                + 4.0 * p.iyy2
                + 4.0 * (2.0 * q2).cos() * p.iyy2
                + 4.0 * p.iyy3
                + 4.0 * (2.0 * q23).cos() * p.iyy3
                + 8.0 * p.izz1
                + p.l1 * p.l1 * p.m2
                + (2.0 * q2).cos() * p.l1 * p.l1 * p.m2
                + 4.0 * p.l1 * p.l1 * p.m3
                + 4.0 * (2.0 * q2).cos() * p.l1 * p.l1 * p.m3
                + 4.0 * x.c(q3) * p.l1 * p.l2 * p.m3
                + 4.0 * (2.0 * q2 + q3).cos() * p.l1 * p.l2 * p.m3
                + p.l2 * p.l2 * p.m3
                + (2.0 * q23).cos() * p.l2 * p.l2 * p.m3)
                / 8.0
        },
        |x| generated(x).0[(0, 0)],
    );
}

#[test]
fn thesis_eq3_22_m22_is_correct_as_printed() {
    assert_printed_correct(
        "3.22 m22",
        |p, x| {
            (4.0 * p.izz2
                + 4.0 * p.izz3
                + p.l1 * p.l1 * p.m2
                + 4.0 * p.l1 * p.l1 * p.m3
                + 4.0 * x.c(x.q[2]) * p.l1 * p.l2 * p.m3
                + p.l2 * p.l2 * p.m3)
                / 4.0
        },
        |x| generated(x).0[(1, 1)],
    );
}

fn m23_bracket(p: &Parameters, x: &State) -> f64 {
    4.0 * p.izz3 + p.l2 * (2.0 * x.c(x.q[2]) * p.l1 + p.l2) * p.m3
}

#[test]
fn thesis_eq3_23_m23_factor_one_eighth_is_a_misprint_for_one_quarter() {
    assert_misprinted(
        "3.23 m23",
        |p, x| m23_bracket(p, x) / 8.0,
        |x| generated(x).0[(1, 2)],
    );
    assert_printed_correct(
        "3.23 m23 with 1/4",
        |p, x| m23_bracket(p, x) / 4.0,
        |x| generated(x).0[(1, 2)],
    );
}

#[test]
fn thesis_eq3_24_m32_and_eq3_25_m33_are_correct_as_printed() {
    assert_printed_correct(
        "3.24 m32",
        |p, x| m23_bracket(p, x) / 4.0,
        |x| generated(x).0[(2, 1)],
    );
    assert_printed_correct(
        "3.25 m33",
        |p, _| (4.0 * p.izz3 + p.l2 * p.l2 * p.m3) / 4.0,
        |x| generated(x).0[(2, 2)],
    );
}

#[test]
fn thesis_eq3_26_b1_is_correct_once_sin_2q23_l1_l2_reads_sin_2q2_plus_q3() {
    assert_printed_correct(
        "3.26 b1",
        |p, x| {
            let (q2, q3) = (x.q[1], x.q[2]);
            let q23 = q2 + q3;
            let [qd1, qd2, qd3] = [x.qd[0], x.qd[1], x.qd[2]];
            let s = |a: f64| a.sin();
            (2.0 * qd1
                * (qd2
                    * (4.0 * s(2.0 * q2) * p.ixx2 + 4.0 * s(2.0 * q23) * p.ixx3
                        - 4.0 * s(2.0 * q2) * p.iyy2
                        - 4.0 * s(2.0 * q23) * p.iyy3
                        - s(2.0 * q2) * p.l1 * p.l1 * p.m2
                        - 4.0 * s(2.0 * q2) * p.l1 * p.l1 * p.m3
                        - 4.0 * s(2.0 * q2 + q3) * p.l1 * p.l2 * p.m3
                        - s(2.0 * q23) * p.l2 * p.l2 * p.m3)
                    + 2.0
                        * s(q23)
                        * qd3
                        * (4.0 * x.c(q23) * p.ixx3
                            - 4.0 * x.c(q23) * p.iyy3
                            - p.l2 * (2.0 * x.c(q2) * p.l1 + x.c(q23) * p.l2) * p.m3)))
                / 8.0
        },
        |x| generated(x).1[0],
    );
}

fn b2_velocity_squared_part(p: &Parameters, x: &State) -> f64 {
    let (q2, q3) = (x.q[1], x.q[2]);
    let q23 = q2 + q3;
    let s = |a: f64| a.sin();
    x.qd[0].powi(2)
        * (-4.0 * s(2.0 * q2) * p.ixx2 - 4.0 * s(2.0 * q23) * p.ixx3
            + 4.0 * s(2.0 * q2) * p.iyy2
            + 4.0 * s(2.0 * q23) * p.iyy3
            + s(2.0 * q2) * p.l1 * p.l1 * p.m2
            + 4.0 * s(2.0 * q2) * p.l1 * p.l1 * p.m3
            + 4.0 * s(2.0 * q2 + q3) * p.l1 * p.l2 * p.m3
            + s(2.0 * q23) * p.l2 * p.l2 * p.m3)
}

#[test]
fn thesis_eq3_27_b2_coupling_term_is_misprinted() {
    let coupling = |p: &Parameters, x: &State| {
        p.l1 * p.l2 * p.m3 * x.s(x.q[2]) * (2.0 * x.qd[1] * x.qd[2] + x.qd[2].powi(2))
    };
    let printed =
        |p: &Parameters, x: &State| (b2_velocity_squared_part(p, x) + coupling(p, x)) / 8.0;
    assert_misprinted("3.27 b2", printed, |x| generated(x).1[1]);
    // Spec table row 8: the last term is -1/2 l1 l2 m3 s3 (2 qd2 qd3 + qd3^2).
    let corrected =
        |p: &Parameters, x: &State| b2_velocity_squared_part(p, x) / 8.0 - coupling(p, x) / 2.0;
    assert_printed_correct("3.27 b2 corrected", corrected, |x| generated(x).1[1]);
}

#[test]
fn thesis_eq3_28_b3_is_correct_as_printed() {
    assert_printed_correct(
        "3.28 b3",
        |p, x| {
            let (q2, q3) = (x.q[1], x.q[2]);
            let q23 = q2 + q3;
            (2.0 * x.s(q3) * x.qd[1].powi(2) * p.l1 * p.l2 * p.m3
                - x.s(q23)
                    * x.qd[0].powi(2)
                    * (4.0 * x.c(q23) * p.ixx3
                        - 4.0 * x.c(q23) * p.iyy3
                        - p.l2 * (2.0 * x.c(q2) * p.l1 + x.c(q23) * p.l2) * p.m3))
                / 4.0
        },
        |x| generated(x).1[2],
    );
}

fn g2_bracket(p: &Parameters, x: &State) -> f64 {
    let (q2, q3) = (x.q[1], x.q[2]);
    p.g * (q2 + q3).cos() * p.l2 * p.m3 + p.l1 * p.g * q2.cos() * (p.m2 + 2.0 * p.m3)
}

#[test]
fn thesis_eq3_29_g2_prefactor_one_quarter_is_a_misprint_for_one_half() {
    assert_misprinted(
        "3.29 g2",
        |p, x| -g2_bracket(p, x) / 4.0,
        |x| generated(x).2[1],
    );
    assert_printed_correct(
        "3.29 g2 with -1/2",
        |p, x| -g2_bracket(p, x) / 2.0,
        |x| generated(x).2[1],
    );
}

#[test]
fn thesis_eq3_30_g3_is_correct_as_printed() {
    assert_printed_correct(
        "3.30 g3",
        |p, x| -(p.g * (x.q[1] + x.q[2]).cos() * p.l2 * p.m3) / 2.0,
        |x| generated(x).2[2],
    );
}

#[test]
fn thesis_m12_m13_and_g1_vanish() {
    for x in states() {
        let (m, _, g) = generated(&x);
        assert_eq!((m[(0, 1)], m[(0, 2)], g[0]), (0.0, 0.0, 0.0));
    }
}

#[test]
fn spec_section_7_1_forward_kinematics_check_point() {
    let q = Vector3::new(
        0.0,
        std::f64::consts::FRAC_PI_3,
        -2.0 * std::f64::consts::FRAC_PI_3,
    );
    let tool = phantom_omni::forward_kinematics(&q);
    let position = Vector3::new(tool[(0, 3)], tool[(1, 3)], tool[(2, 3)]);
    assert!(
        (position - Vector3::new(0.132, 0.0, 0.0)).norm() < 1e-15,
        "{position}"
    );
}
