//! The loaded (compiled in memory) robot against the generated module, as
//! users call them: each function over a table of 1,024 distinct random
//! states, called through a function pointer, the two alternating batch
//! by batch in one run (the fastest of 100 batches each); then a load's
//! wall time and peak memory, each in a child process of its own.
//!
//! `cargo bench -p projdyn-jit --bench loaded --features chain-12` prints
//! the tables of BENCHMARKS.md (without the feature, all but the 12-joint
//! chain's speed table, whose generated module takes a minute to build),
//! and the batch forms, loaded and generated, against their functions.

// A failed set-up is a failed benchmark.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use nalgebra::SVector;
use projdyn::parameters::LinearInParameters;
use projdyn::payload::CarriesPayload;
use projdyn_jit::{Function, LoadOptions, Robot, Typed};
use projdyn_tests::{workspace, Rng};
use std::hint::black_box;
use std::process::Command;
use std::time::Instant;

/// The 12-joint chain's generated module (`--features chain-12`, jit/build.rs).
#[cfg(feature = "chain-12")]
#[allow(clippy::all, clippy::pedantic, unused)]
mod chain_12 {
    include!(concat!(env!("OUT_DIR"), "/chain_12.rs"));
}

/// The Panda and the PUMA 560 with their derivatives in columns
/// (`--features columns`, jit/build.rs).
#[cfg(feature = "columns")]
#[allow(clippy::all, clippy::pedantic, unused, missing_docs)]
mod columns {
    pub mod panda {
        include!(concat!(env!("OUT_DIR"), "/panda_columns.rs"));
    }
    pub mod puma560 {
        include!(concat!(env!("OUT_DIR"), "/puma560_columns.rs"));
    }
}

const STATES: usize = 1024;
const BATCHES: usize = 100;

/// One state of the table.
struct State<const N: usize> {
    q: SVector<f64, N>,
    qd: SVector<f64, N>,
    qdd: SVector<f64, N>,
    tau: SVector<f64, N>,
}

/// A function of a model at a state, reduced to one number so nothing is optimised away.
type Call<M, const N: usize> = fn(&M, &State<N>) -> f64;

fn calls<M, const N: usize, const P: usize, const B: usize>() -> Vec<(Function, Call<M, N>)>
where
    M: LinearInParameters<N, P, B> + CarriesPayload<N>,
{
    vec![
        (Function::ForwardKinematics, |m, s| {
            m.forward_kinematics(&s.q)[(0, 3)]
        }),
        (Function::Jacobian, |m, s| m.jacobian(&s.q)[(0, 0)]),
        (Function::MassMatrix, |m, s| m.mass_matrix(&s.q)[(0, 0)]),
        (Function::Gravity, |m, s| m.gravity(&s.q)[0]),
        (Function::Friction, |m, s| m.friction(&s.qd)[0]),
        (Function::Dynamics, |m, s| {
            m.dynamics(&s.q, &s.qd).coriolis[0]
        }),
        (Function::Kinematics, |m, s| {
            m.kinematics(&s.q, &s.qd).jacobian_dot_qd[0]
        }),
        (Function::InverseDynamics, |m, s| {
            m.inverse_dynamics(&s.q, &s.qd, &s.qdd)[0]
        }),
        (Function::ForwardDynamics, |m, s| {
            m.forward_dynamics(&s.q, &s.qd, &s.tau)[0]
        }),
        (Function::MassMatrixInverse, |m, s| {
            m.mass_matrix_inverse(&s.q)[(0, 0)]
        }),
        (Function::JacobianDerivative, |m, s| {
            m.jacobian_derivative(&s.q, &s.qd)[(0, 0)]
        }),
        (Function::InverseDynamicsDerivatives, |m, s| {
            m.inverse_dynamics_derivatives(&s.q, &s.qd, &s.qdd).0[(0, 0)]
        }),
        (Function::ForwardDynamicsDerivatives, |m, s| {
            m.forward_dynamics_derivatives(&s.q, &s.qd, &s.tau).0[(0, 0)]
        }),
        (Function::Regressor, |m, s| {
            m.regressor(&s.q, &s.qd, &s.qdd)[(0, 0)]
        }),
        (Function::BaseRegressor, |m, s| {
            m.base_regressor(&s.q, &s.qd, &s.qdd)[(0, 0)]
        }),
        (Function::PayloadRegressor, |m, s| {
            m.payload_regressor(&s.q, &s.qd, &s.qdd)[(0, 0)]
        }),
    ]
}

/// The fastest batch's time per call (ns) of `call` over every state.
fn batch<M, const N: usize>(model: &M, states: &[State<N>], call: Call<M, N>) -> f64 {
    let call = black_box(call);
    let start = Instant::now();
    let mut sum = 0.0;
    for state in states {
        sum += call(black_box(model), black_box(state));
    }
    black_box(sum);
    start.elapsed().as_nanos() as f64 / states.len() as f64
}

/// The fastest of [`BATCHES`] batches of each of two calls, alternating
/// batch by batch so that both see the same machine.
fn fastest_alternating<A, B, const N: usize>(
    (a, call_a): (&A, Call<A, N>),
    (b, call_b): (&B, Call<B, N>),
    states: &[State<N>],
) -> (f64, f64) {
    let (mut best_a, mut best_b) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..BATCHES {
        best_a = best_a.min(batch(a, states, call_a));
        best_b = best_b.min(batch(b, states, call_b));
    }
    (best_a, best_b)
}

fn compare<M, const N: usize, const P: usize, const B: usize>(generated: M, file: &str)
where
    M: LinearInParameters<N, P, B> + CarriesPayload<N>,
{
    let robot = load(file);
    let states = random_states(&generated, &robot);
    let loaded: Typed<N, P, B> = robot.into_typed_parameters().unwrap();
    println!(
        "\n{}: {STATES} states through a function pointer, fastest of {BATCHES} batches\n",
        generated.name()
    );
    println!("| function | generated | loaded | loaded / generated |");
    println!("|---|---|---|---|");
    let generated_calls = calls::<M, N, P, B>();
    let loaded_calls = calls::<Typed<N, P, B>, N, P, B>();
    for ((function, g), (_, l)) in generated_calls.into_iter().zip(loaded_calls) {
        let (best_g, best_l) = fastest_alternating((&generated, g), (&loaded, l), &states);
        println!(
            "| {} | {best_g:.1} ns | {best_l:.1} ns | {:.2} |",
            function.name(),
            best_l / best_g
        );
    }
}

/// The derivatives and full regressors of the bundled module (on lanes)
/// against the same robot's in columns, alternating batch by batch.
#[cfg(feature = "columns")]
fn lanes_against_columns<M, C, const N: usize, const P: usize, const B: usize>(
    lanes: M,
    columns: C,
    file: &str,
) where
    M: LinearInParameters<N, P, B> + CarriesPayload<N>,
    C: LinearInParameters<N, P, B> + CarriesPayload<N>,
{
    let states = random_states(&lanes, &load(file));
    println!(
        "\n{}: the derivatives and regressors on lanes and in columns, {STATES} states, fastest of {BATCHES} batches\n",
        lanes.name()
    );
    println!("| function | lanes | columns | columns / lanes |");
    println!("|---|---|---|---|");
    let on_lanes = |f: &Function| {
        matches!(
            f,
            Function::InverseDynamicsDerivatives
                | Function::ForwardDynamicsDerivatives
                | Function::Regressor
                | Function::BaseRegressor
                | Function::PayloadRegressor
        )
    };
    let lane_calls = calls::<M, N, P, B>()
        .into_iter()
        .filter(|(f, _)| on_lanes(f));
    let column_calls = calls::<C, N, P, B>()
        .into_iter()
        .filter(|(f, _)| on_lanes(f));
    for ((function, l), (_, c)) in lane_calls.zip(column_calls) {
        let (best_l, best_c) = fastest_alternating((&lanes, l), (&columns, c), &states);
        println!(
            "| {} | {best_l:.1} ns | {best_c:.1} ns | {:.2} |",
            function.name(),
            best_c / best_l
        );
    }
}

/// A generated function of one state, one entry of its result kept.
type OneState<M, const N: usize> = fn(&M, &State<N>) -> f64;

/// The results of a generated batch form: a vector or a `Dynamics` a state.
struct Outputs<const N: usize> {
    vectors: Vec<[f64; N]>,
    dynamics: Vec<projdyn::model::Dynamics<N>>,
}

/// A generated batch form on the table's slices (q, qd, and qdd or tau).
type Form<M, const N: usize> =
    fn(&M, [&[[f64; N]]; 3], &mut Outputs<N>) -> Result<(), projdyn::Error>;

/// A batched function: its last argument's states (qdd or tau), the
/// generated function of one state and the generated batch form.
type Batched<'a, M, const N: usize> = (Function, &'a Vec<[f64; N]>, OneState<M, N>, Form<M, N>);

/// A batch form's call: every state's arguments flat (state after state), the results out.
type BatchCall<R> = fn(&R, Function, &[&[f64]], &mut [f64]);

/// The batch forms, loaded and generated, against their functions one
/// state a call through a function pointer: per state, the four
/// alternating pass by pass, the fastest of [`BATCHES`] passes each.
fn batches<M, const N: usize>(generated: M, file: &str)
where
    M: projdyn::batch::Batched<N> + projdyn::RobotModel<N>,
{
    let loaded = load(file);
    let states = random_states(&generated, &loaded);
    let flat = |f: fn(&State<N>) -> &SVector<f64, N>| -> Vec<[f64; N]> {
        states.iter().map(|s| (*f(s)).into()).collect()
    };
    let (q, qd, qdd, tau) = (
        flat(|s| &s.q),
        flat(|s| &s.qd),
        flat(|s| &s.qdd),
        flat(|s| &s.tau),
    );
    println!(
        "\n{}: batch forms, {STATES} states, per state, fastest of {BATCHES} passes\n",
        generated.name()
    );
    println!("| function | loaded, one a call | loaded batch | x | generated, one a call | generated batch | x |");
    println!("|---|---|---|---|---|---|---|");
    let loaded_one: BatchCall<Robot> = |r, f, a, out| {
        let (n, len) = (N, out.len() / STATES);
        for s in 0..STATES {
            let mut state: [&[f64]; 3] = [&[]; 3];
            for (slot, a) in state.iter_mut().zip(a) {
                *slot = &a[s * n..(s + 1) * n];
            }
            r.evaluate(f, &state[..a.len()], &mut out[s * len..(s + 1) * len])
                .unwrap();
        }
    };
    let loaded_batch: BatchCall<Robot> = |r, f, a, out| r.evaluate_batch(f, a, out).unwrap();
    let functions: [Batched<'_, M, N>; 3] = [
        (
            Function::InverseDynamics,
            &qdd,
            |m, s| m.inverse_dynamics(&s.q, &s.qd, &s.qdd)[0],
            |m, [q, qd, qdd], out| m.inverse_dynamics_batch(q, qd, qdd, &mut out.vectors),
        ),
        (
            Function::ForwardDynamics,
            &tau,
            |m, s| m.forward_dynamics(&s.q, &s.qd, &s.tau)[0],
            |m, [q, qd, tau], out| m.forward_dynamics_batch(q, qd, tau, &mut out.vectors),
        ),
        (
            Function::Dynamics,
            &qdd,
            |m, s| m.dynamics(&s.q, &s.qd).mass_matrix[0],
            |m, [q, qd, _], out| m.dynamics_batch(q, qd, &mut out.dynamics),
        ),
    ];
    let mut outputs = Outputs {
        vectors: vec![[0.0; N]; STATES],
        dynamics: vec![projdyn::model::Dynamics::zeros(); STATES],
    };
    for (function, last, one, form) in functions {
        let all: [&[f64]; 3] = [q.as_flattened(), qd.as_flattened(), last.as_flattened()];
        let arguments = &all[..function.arguments().len()];
        let mut out = vec![0.0; STATES * loaded.output_len(function)];
        let mut best = [f64::INFINITY; 4];
        let per_state = |start: Instant| start.elapsed().as_nanos() as f64 / STATES as f64;
        for _ in 0..BATCHES {
            for (k, call) in [loaded_one, loaded_batch].into_iter().enumerate() {
                let start = Instant::now();
                black_box(call)(&loaded, function, arguments, &mut out);
                best[k] = best[k].min(per_state(start));
            }
            let start = Instant::now();
            let mut sum = 0.0;
            for s in &states {
                sum += black_box(one)(&generated, s);
            }
            black_box(sum);
            best[2] = best[2].min(per_state(start));
            let start = Instant::now();
            black_box(form)(&generated, [&q, &qd, last], &mut outputs).unwrap();
            black_box(&outputs.vectors);
            black_box(&outputs.dynamics);
            best[3] = best[3].min(per_state(start));
        }
        println!(
            "| {} | {:.1} ns | {:.1} ns | {:.2} | {:.1} ns | {:.1} ns | {:.2} |",
            function.name(),
            best[0],
            best[1],
            best[0] / best[1],
            best[2],
            best[3],
            best[2] / best[3]
        );
    }
}

/// `file` loaded with every function and the batch forms.
fn load(file: &str) -> Robot {
    let options = LoadOptions {
        batches: true,
        ..LoadOptions::default()
    };
    Robot::load(&workspace().join(file), file, &options).unwrap()
}

/// The table of states of `robot`, the same for every model of it
/// (`model` gives tau).
fn random_states<M: projdyn::RobotModel<N>, const N: usize>(
    model: &M,
    robot: &Robot,
) -> Vec<State<N>> {
    let chain = robot.chain();
    let mut rng = Rng::new(0xbe_7c);
    (0..STATES)
        .map(|_| {
            let q = rng.joint_vector(chain, 1.0);
            let qd = rng.joint_vector(chain, 0.7);
            let qdd = rng.joint_vector(chain, 1.5);
            let tau = model.inverse_dynamics(&q, &qd, &qdd);
            State { q, qd, qdd, tau }
        })
        .collect()
}

/// In a child: load `file` with `functions` (all if empty), print the wall
/// time of the load and of the first call, and the process's peak memory.
fn child(file: &str, functions: &str) {
    let functions: Vec<Function> = functions
        .split(',')
        .filter(|f| !f.is_empty())
        .map(|f| Function::from_name(f).unwrap())
        .collect();
    let options = LoadOptions {
        functions,
        ..LoadOptions::default()
    };
    let start = Instant::now();
    let robot = Robot::load(&workspace().join(file), file, &options).unwrap();
    let n = robot.dof();
    let mut out = vec![0.0; robot.output_len(Function::ForwardKinematics)];
    robot
        .evaluate(Function::ForwardKinematics, &[&vec![0.1; n]], &mut out)
        .unwrap();
    let wall = start.elapsed().as_secs_f64() * 1e3;
    let compile = robot.compilation().time.as_secs_f64() * 1e3;
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    let peak = status
        .lines()
        .find(|l| l.starts_with("VmHWM:"))
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|kb| kb.parse::<f64>().ok())
        .unwrap_or(0.0)
        / 1024.0;
    let bytes: usize = robot
        .compilation()
        .functions
        .iter()
        .map(|(_, _, size)| size)
        .sum();
    println!(
        "{wall:.0} ms|{compile:.0} ms|{peak:.0} MB|{:.0} KiB",
        bytes as f64 / 1024.0
    );
}

fn load_times() {
    let me = std::env::current_exe().unwrap();
    let first = "forward_kinematics,jacobian,jacobian_dot_qd,kinematics,dynamics,inverse_dynamics,forward_dynamics,mass_matrix_inverse";
    println!("\n| robot | functions | load to first result | of it Cranelift | peak memory | machine code |");
    println!("|---|---|---|---|---|---|");
    for file in [
        "robots/panda.yaml",
        "robots/puma560.yaml",
        "jit/benches/chain_12.yaml",
    ] {
        for (label, functions) in [
            ("kinematics, dynamics, forward dynamics, M^-1", first),
            ("all", ""),
        ] {
            let out = Command::new(&me)
                .args(["--child", file, functions])
                .output()
                .unwrap();
            let line = String::from_utf8_lossy(&out.stdout);
            let cells: Vec<&str> = line.trim().split('|').collect();
            println!("| {file} | {label} | {} |", cells.join(" | "));
        }
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if let Some(i) = args.iter().position(|a| a == "--child") {
        return child(&args[i + 1], args.get(i + 2).map_or("", String::as_str));
    }
    #[cfg(feature = "columns")]
    {
        let panda = (projdyn_robots::panda::Panda, columns::panda::Panda);
        lanes_against_columns(panda.0, panda.1, "robots/panda.yaml");
        let puma = (projdyn_robots::puma560::Puma560, columns::puma560::Puma560);
        lanes_against_columns(puma.0, puma.1, "robots/puma560.yaml");
    }
    compare(projdyn_robots::panda::Panda, "robots/panda.yaml");
    compare(projdyn_robots::puma560::Puma560, "robots/puma560.yaml");
    batches(projdyn_robots::panda::Panda, "robots/panda.yaml");
    batches(projdyn_robots::puma560::Puma560, "robots/puma560.yaml");
    #[cfg(feature = "chain-12")]
    compare(chain_12::Chain12, "jit/benches/chain_12.yaml");
    load_times();
}
