//! Generated closed-form dynamics against the numeric reference, per robot,
//! and the generator's own wall time. Run: `cargo bench -p projdyn-tests`.

// criterion_group! defines undocumented functions.
#![allow(missing_docs)]

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use nalgebra::SVector;
use projdyn::parameters::LinearInParameters;
use projdyn_codegen::reference;
use projdyn_codegen::{generate_file, Options};
use projdyn_tests::{dynamic, load, workspace, Rng};
use std::time::Duration;

fn bench_robot<const N: usize, const P: usize, const B: usize, R>(
    c: &mut Criterion,
    model: R,
    file: &str,
) where
    R: LinearInParameters<N, P, B>,
{
    let robot = load(file);
    let mut rng = Rng::new(7);
    let q: SVector<f64, N> = rng.joint_vector(&robot, 1.0);
    let qd: SVector<f64, N> = rng.joint_vector(&robot, 0.7);
    let qdd: SVector<f64, N> = rng.joint_vector(&robot, 1.5);
    let (dq, dqd, dqdd) = (dynamic(&q), dynamic(&qd), dynamic(&qdd));
    let name = model.name();
    let mut group = c.benchmark_group(name);
    group.bench_function("generated/mass_matrix", |b| {
        b.iter(|| model.mass_matrix(black_box(&q)))
    });
    group.bench_function("reference/mass_matrix", |b| {
        b.iter(|| reference::mass_matrix(&robot, black_box(&dq)))
    });
    group.bench_function("generated/coriolis", |b| {
        b.iter(|| model.coriolis(black_box(&q), black_box(&qd)))
    });
    group.bench_function("reference/coriolis", |b| {
        b.iter(|| reference::coriolis(&robot, black_box(&dq), black_box(&dqd)))
    });
    group.bench_function("generated/gravity", |b| {
        b.iter(|| model.gravity(black_box(&q)))
    });
    group.bench_function("reference/gravity", |b| {
        b.iter(|| reference::gravity(&robot, black_box(&dq)))
    });
    group.bench_function("generated/m_b_g", |b| {
        b.iter(|| {
            (
                model.mass_matrix(black_box(&q)),
                model.coriolis(black_box(&q), black_box(&qd)),
                model.gravity(black_box(&q)),
            )
        })
    });
    group.bench_function("reference/m_b_g", |b| {
        b.iter(|| {
            (
                reference::mass_matrix(&robot, black_box(&dq)),
                reference::coriolis(&robot, black_box(&dq), black_box(&dqd)),
                reference::gravity(&robot, black_box(&dq)),
            )
        })
    });
    group.bench_function("generated/inverse_dynamics", |b| {
        b.iter(|| model.inverse_dynamics(black_box(&q), black_box(&qd), black_box(&qdd)))
    });
    group.bench_function("reference/inverse_dynamics", |b| {
        b.iter(|| {
            reference::inverse_dynamics(&robot, black_box(&dq), black_box(&dqd), black_box(&dqdd))
        })
    });
    // The plain path (`projdyn::fma::force_plain`): what a CPU without AVX2
    // and FMA runs.
    group.bench_function("plain/inverse_dynamics", |b| {
        projdyn::fma::force_plain(true);
        b.iter(|| model.inverse_dynamics(black_box(&q), black_box(&qd), black_box(&qdd)));
        projdyn::fma::force_plain(false);
    });
    group.bench_function("plain/dynamics", |b| {
        projdyn::fma::force_plain(true);
        b.iter(|| model.dynamics(black_box(&q), black_box(&qd)));
        projdyn::fma::force_plain(false);
    });
    group.bench_function("generated/dynamics", |b| {
        b.iter(|| model.dynamics(black_box(&q), black_box(&qd)))
    });
    group.bench_function("generated/fk_j_jdqd", |b| {
        b.iter(|| {
            (
                model.forward_kinematics(black_box(&q)),
                model.jacobian(black_box(&q)),
                model.jacobian_dot_qd(black_box(&q), black_box(&qd)),
            )
        })
    });
    group.bench_function("generated/kinematics", |b| {
        b.iter(|| model.kinematics(black_box(&q), black_box(&qd)))
    });
    // The sine and cosine of every joint: by libm, and by the batched
    // `projdyn::trig::sin_cos` on the path the generated code takes.
    group.bench_function("libm/sin_cos", |b| {
        b.iter(|| black_box(&q).map(|x| x.sin() * x.cos()))
    });
    group.bench_function("generated/sin_cos", |b| {
        b.iter(|| sin_cos(black_box(q).into()))
    });
    // Forward dynamics and M^-1: the generated closed forms (a symbolic
    // LDL^T of M) against the plain route, the generated M, b, g and
    // friction followed by nalgebra's dense Cholesky.
    let tau = model.inverse_dynamics(&q, &qd, &qdd);
    group.bench_function("generated/forward_dynamics", |b| {
        b.iter(|| model.forward_dynamics(black_box(&q), black_box(&qd), black_box(&tau)))
    });
    group.bench_function("cholesky/forward_dynamics", |b| {
        b.iter(|| {
            let d = model.dynamics(black_box(&q), black_box(&qd));
            d.mass_matrix
                .cholesky()
                .map(|c| c.solve(&(black_box(tau) - d.nonlinear_effects())))
        })
    });
    group.bench_function("generated/inverse_dynamics_derivatives", |b| {
        b.iter(|| {
            model.inverse_dynamics_derivatives(black_box(&q), black_box(&qd), black_box(&qdd))
        })
    });
    group.bench_function("generated/forward_dynamics_derivatives", |b| {
        b.iter(|| {
            model.forward_dynamics_derivatives(black_box(&q), black_box(&qd), black_box(&tau))
        })
    });
    // The same from the generated parts, as `RobotModel`'s default composes them.
    group.bench_function("composed/forward_dynamics_derivatives", |b| {
        b.iter(|| {
            let (q, qd) = (black_box(&q), black_box(&qd));
            let qdd = model.forward_dynamics(q, qd, black_box(&tau));
            let (dq, dqd) = model.inverse_dynamics_derivatives(q, qd, &qdd);
            let m_inverse = model.mass_matrix_inverse(q);
            (-(m_inverse * dq), -(m_inverse * dqd), m_inverse)
        })
    });
    group.bench_function("generated/jacobian_derivative", |b| {
        b.iter(|| model.jacobian_derivative(black_box(&q), black_box(&qd)))
    });
    group.bench_function("generated/mass_matrix_inverse", |b| {
        b.iter(|| model.mass_matrix_inverse(black_box(&q)))
    });
    group.bench_function("cholesky/mass_matrix_inverse", |b| {
        b.iter(|| {
            model
                .mass_matrix(black_box(&q))
                .cholesky()
                .map(|c| c.inverse())
        })
    });
    // The regressors of identification (tau = Y theta = Y_b theta_b).
    group.bench_function("generated/regressor", |b| {
        b.iter(|| model.regressor(black_box(&q), black_box(&qd), black_box(&qdd)))
    });
    group.bench_function("generated/base_regressor", |b| {
        b.iter(|| model.base_regressor(black_box(&q), black_box(&qd), black_box(&qdd)))
    });
    group.bench_function("generated/jacobian", |b| {
        b.iter(|| model.jacobian(black_box(&q)))
    });
    group.bench_function("reference/jacobian", |b| {
        b.iter(|| reference::jacobian(&robot, black_box(&dq)))
    });
    group.finish();

    let mut generation = c.benchmark_group("generate");
    generation.sample_size(10);
    let path = workspace().join(file);
    generation.bench_function(name, |b| {
        b.iter(|| generate_file(&path, file, &Options::default()).map(|g| g.source.len()))
    });
    generation.finish();
}

/// `projdyn::trig::sin_cos` as a generated function calls it: fused, compiled
/// for AVX2 and FMA, when `projdyn::fma::fused` says so.
#[allow(unsafe_code)]
fn sin_cos<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
    #[cfg(all(target_arch = "x86_64", not(target_feature = "fma")))]
    if projdyn::fma::fused() {
        #[target_feature(enable = "avx2,fma")]
        fn fused<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
            projdyn::trig::sin_cos::<true, N>(x)
        }
        return unsafe { fused(x) };
    }
    projdyn::trig::sin_cos::<{ projdyn::fma::FUSED }, N>(x)
}

/// Every generated robot, so that adding a YAML file adds its benchmarks.
fn all_robots(c: &mut Criterion) {
    macro_rules! bench_each {
        ($robot:ident, $ty:ident, $file:literal) => {{
            use projdyn_robots::$robot as generated;
            bench_robot::<
                { generated::DOF },
                { generated::STANDARD_PARAMETER_COUNT },
                { generated::BASE_PARAMETER_COUNT },
                _,
            >(c, generated::$ty, $file);
        }};
    }
    projdyn_robots::for_each_robot!(bench_each);
}

fn config() -> Criterion {
    Criterion::default()
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1))
        .without_plots()
}

criterion_group!(name = benches; config = config(); targets = all_robots);
criterion_main!(benches);
