//! A trajectory file as a joint reference: the quintic Hermite between
//! samples reproduces a smooth motion to high order, matches the file at
//! its samples, is continuous to the acceleration across them, and wraps
//! (periodic) or holds (not) after the last sample.

// Helpers outside `#[test]` functions unwrap too: a failed set-up is a failed test.
#![allow(clippy::unwrap_used)]

use projdyn_scenario::trajectory::Trajectory;
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// q_j(t) = sin(w_j t + j) and its derivatives, for joints 0 and 1.
fn motion(t: f64) -> [[f64; 2]; 3] {
    let w = [3.0, 5.0];
    let mut out = [[0.0; 2]; 3];
    for j in 0..2 {
        let (s, c) = (w[j] * t + j as f64).sin_cos();
        out[0][j] = s;
        out[1][j] = w[j] * c;
        out[2][j] = -w[j] * w[j] * s;
    }
    out
}

/// The motion sampled every `h` over [0, span], with qd and qdd or without.
fn file(name: &str, h: f64, span: f64, derivatives: bool) -> PathBuf {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/trajectory-scratch");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    let mut csv = String::from(if derivatives {
        "t,q1,q2,qd1,qd2,qdd1,qdd2\n"
    } else {
        "t,q1,q2\n"
    });
    let samples = (span / h).round() as usize;
    for k in 0..=samples {
        let t = k as f64 * h;
        let [q, qd, qdd] = motion(t);
        let _ = write!(csv, "{t},{},{}", q[0], q[1]);
        if derivatives {
            let _ = write!(csv, ",{},{},{},{}", qd[0], qd[1], qdd[0], qdd[1]);
        }
        csv.push('\n');
    }
    std::fs::write(&path, csv).unwrap();
    path
}

fn load(path: &Path, periodic: bool) -> Trajectory {
    Trajectory::load(path, &path.display().to_string(), 2, periodic).unwrap()
}

#[test]
fn between_samples_the_interpolation_follows_the_motion_to_high_order() {
    let trajectory = load(&file("exact.csv", 0.01, 4.0, true), false);
    let mut worst = [0.0_f64; 3];
    for i in 0..4000 {
        // Off the samples: 0.37 of the way through each interval.
        let t = (i as f64 + 0.37) * 1e-3;
        let got = trajectory.at(t);
        let want = motion(t);
        for d in 0..3 {
            for j in 0..2 {
                worst[d] = worst[d].max((got[d][j] - want[d][j]).abs());
            }
        }
    }
    // Quintic Hermite: errors of h^6, h^5 and h^4 times the derivatives (w = 5).
    assert!(worst[0] < 1e-9, "q {worst:?}");
    assert!(worst[1] < 1e-7, "qd {worst:?}");
    assert!(worst[2] < 1e-4, "qdd {worst:?}");
}

#[test]
fn at_its_samples_it_is_the_file_and_continuous_to_the_acceleration() {
    let trajectory = load(&file("samples.csv", 0.01, 1.0, true), false);
    for k in 1..100 {
        let t = trajectory.times()[k];
        let at = trajectory.at(t);
        let (before, after) = (trajectory.at(t - 1e-12), trajectory.at(t + 1e-12));
        let sample = trajectory.sample(k).unwrap();
        for j in 0..2 {
            for d in 0..3 {
                assert_eq!(at[d][j], sample[d][j]);
                assert!(
                    (before[d][j] - after[d][j]).abs() < 1e-8,
                    "sample {k}, derivative {d}"
                );
            }
        }
    }
}

#[test]
fn without_velocities_and_accelerations_they_are_estimated_from_q() {
    let trajectory = load(&file("positions.csv", 0.001, 2.0, false), false);
    for k in (10..1990).step_by(7) {
        let t = trajectory.times()[k];
        let [_, qd, qdd] = motion(t);
        let [_, estimated_qd, estimated_qdd] = trajectory.sample(k).unwrap();
        for j in 0..2 {
            assert!((estimated_qd[j] - qd[j]).abs() < 1e-4, "qd at {t}");
            assert!((estimated_qdd[j] - qdd[j]).abs() < 1e-3, "qdd at {t}");
        }
    }
}

#[test]
fn after_the_last_sample_a_periodic_trajectory_starts_over_and_another_holds_still() {
    let span = 2.0 * std::f64::consts::PI;
    // sin(3 t) and sin(5 t + 1) both have period 2 pi.
    let path = file("period.csv", span / 1000.0, span, true);
    let periodic = load(&path, true);
    let held = load(&path, false);
    for t in [0.3, 1.7, 4.4] {
        let (first, later) = (periodic.at(t), periodic.at(t + 2.0 * span));
        for d in 0..3 {
            for j in 0..2 {
                assert!(
                    (first[d][j] - later[d][j]).abs() < 1e-9,
                    "t {t}, derivative {d}"
                );
            }
        }
        let [q, qd, qdd] = held.at(span + t);
        for j in 0..2 {
            let last = held.sample(held.times().len() - 1).unwrap();
            assert_eq!(q[j], last[0][j]);
            assert_eq!((qd[j], qdd[j]), (0.0, 0.0));
        }
    }
}
