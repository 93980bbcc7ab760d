//! The simulator's compliant contact: a Panda pressing its tool on a table
//! that is a spring, a damper and Coulomb friction (projdyn::sim::PlaneContact),
//! not an ideal constraint. At rest on it the arm gains no energy; a
//! tangential push below mu Fn holds the tool at its anchor, one above it
//! slides the tool with the friction force at mu Fn.

use nalgebra::{SVector, Vector3};
use projdyn::constraint::{ToolPlane, Unconstrained};
use projdyn::sim::{PlaneContact, SimConfig, Simulator};
use projdyn::RobotModel;
use projdyn_robots::panda::Panda;

const Q0: [f64; 7] = [0.0, 0.3, 0.0, -2.0, 0.0, 2.3, 0.8];
/// A stiff table: 20 kN/m, about critically damped for the Panda's tool
/// (its effective mass along z is of the order of 2 kg), mu 0.5.
const STIFFNESS: f64 = 2e4;
const DAMPING: f64 = 400.0;
const MU: f64 = 0.5;
/// The tool pushes down with 10 N.
const PRESS: f64 = 10.0;

/// The Panda at rest with its tool just touching the table (z at the start).
fn on_the_table() -> Simulator<Panda, Unconstrained, 7, 0> {
    let q0 = SVector::from(Q0);
    let height = Panda.forward_kinematics(&q0)[(2, 3)];
    let table = PlaneContact::new(ToolPlane::z(height), STIFFNESS, DAMPING, MU).unwrap();
    let config = SimConfig {
        contact: Some(table.into()),
        ..SimConfig::default()
    };
    Simulator::new(Panda, Unconstrained, q0, config).unwrap()
}

/// Gravity compensated exactly and the tool pushed with the constant force
/// `push` (N, base frame): both conservative, so the arm's energy is
/// T + the contact's springs - push . p.
fn pushing(sim: &Simulator<Panda, Unconstrained, 7, 0>, push: &Vector3<f64>) -> SVector<f64, 7> {
    let q = sim.q();
    let jv = Panda.jacobian(q).fixed_rows::<3>(0).into_owned();
    Panda.gravity(q) + jv.transpose() * push
}

fn energy(sim: &Simulator<Panda, Unconstrained, 7, 0>, push: &Vector3<f64>) -> f64 {
    let kinetic = 0.5 * sim.qd().dot(&(Panda.mass_matrix(sim.q()) * sim.qd()));
    kinetic + sim.contact_energy() - push.dot(&sim.tool_position())
}

#[test]
fn an_arm_at_rest_on_the_table_gains_no_energy() {
    let mut sim = on_the_table();
    let push = Vector3::new(0.0, 0.0, -PRESS);
    let mut previous = energy(&sim, &push);
    let start = previous;
    let mut worst_gain: f64 = 0.0;
    for _ in 0..2000 {
        let tau = pushing(&sim, &push);
        sim.step(&tau).unwrap();
        let now = energy(&sim, &push);
        worst_gain = worst_gain.max(now - previous);
        previous = now;
    }
    // Measured: round-off, 2e-15 J. (The torque held over a step while the
    // arm moves works O(dt^2) apart from -push . dp; the damper takes more.)
    assert!(
        worst_gain < 1e-9,
        "energy rose by {worst_gain:e} J in a step"
    );
    assert!(previous < start, "{previous} J after 2 s from {start} J");
    // It settles pressing with the push: Fn = 10 N, the tool 0.5 mm in, still.
    let contact = sim.contact().unwrap();
    assert!(
        (contact.normal - PRESS).abs() < 1e-3,
        "Fn {}",
        contact.normal
    );
    assert!(
        (contact.depth - PRESS / STIFFNESS).abs() < 1e-7,
        "depth {}",
        contact.depth
    );
    assert!(
        contact.sticking && sim.qd().norm() < 1e-4,
        "qd {}",
        sim.qd().norm()
    );
}

/// The tool's travel along x over `seconds` with the press and a push of
/// `share` mu Fn along x; whether it stuck at every step after the first
/// 0.1 s, and the friction force over mu Fn at the end.
fn pushed_along_x(share: f64, seconds: f64) -> (f64, bool, f64) {
    let mut sim = on_the_table();
    let press = Vector3::new(0.0, 0.0, -PRESS);
    // Settle on the table first, so the push starts from rest at 10 N.
    for _ in 0..1000 {
        let tau = pushing(&sim, &press);
        sim.step(&tau).unwrap();
    }
    let push = press + Vector3::x() * (share * MU * PRESS);
    let x0 = sim.tool_position().x;
    let mut stuck = true;
    let mut ratio = 0.0;
    while sim.time() < 1.0 + seconds {
        let tau = pushing(&sim, &push);
        let report = sim.step(&tau).unwrap();
        let contact = report.contact.unwrap();
        if sim.time() > 1.1 {
            stuck &= contact.sticking;
        }
        let tangential = Vector3::new(contact.force.x, contact.force.y, 0.0).norm();
        ratio = tangential / (MU * contact.normal);
    }
    (sim.tool_position().x - x0, stuck, ratio)
}

#[test]
fn a_push_below_mu_fn_holds_the_tool_where_it_stands() {
    let (travel, stuck, ratio) = pushed_along_x(0.5, 1.0);
    // The friction spring stretches by the push over its stiffness (0.125 mm), no more.
    let stretch = 0.5 * MU * PRESS / STIFFNESS;
    assert!(
        (travel - stretch).abs() < 1e-3 * stretch,
        "moved {travel:e} m, spring {stretch:e}"
    );
    assert!(stuck);
    assert!((ratio - 0.5).abs() < 0.01, "friction {ratio} mu Fn");
}

#[test]
fn a_push_above_mu_fn_slides_the_tool_against_mu_fn() {
    let (travel, stuck, ratio) = pushed_along_x(1.5, 0.2);
    // 2.5 N more than friction on the tool's couple of kg: centimetres in 0.2 s.
    assert!(travel > 5e-3, "moved {travel:e} m");
    assert!(!stuck);
    assert!(
        (ratio - 1.0).abs() < 1e-9,
        "friction {ratio} mu Fn while sliding"
    );
}
