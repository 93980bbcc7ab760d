//! `planar_2r` against the textbook closed form (Spong, Hutchinson and
//! Vidyasagar, Robot Modeling and Control, section 7.4).

use nalgebra::{Matrix2, Vector2};
use projdyn_robots::planar_2r;
use projdyn_tests::{load_dh, Rng};

#[test]
fn planar_2r_matches_the_textbook_closed_form() {
    let robot = load_dh("robots/planar_2r.yaml");
    let (l1, l2) = (robot.joints[0].dh.a, robot.joints[1].dh.a);
    let (m1, m2) = (robot.joints[0].link.mass, robot.joints[1].link.mass);
    let (i1, i2) = (
        robot.joints[0].link.inertia[2][2],
        robot.joints[1].link.inertia[2][2],
    );
    // Standard DH: each centre of mass is given in the distal frame, on the
    // link's x axis, so its distance from the proximal joint is a + com_x.
    let (lc1, lc2) = (
        l1 + robot.joints[0].link.com[0],
        l2 + robot.joints[1].link.com[0],
    );
    assert!(robot
        .joints
        .iter()
        .all(|j| j.link.com[1] == 0.0 && j.link.com[2] == 0.0));
    let g = -robot.gravity[1];
    let mut rng = Rng::new(74);
    for state in 0..1000 {
        let q = Vector2::new(rng.uniform(-3.2, 3.2), rng.uniform(-3.2, 3.2));
        let qd = Vector2::new(rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0));
        let (c1, c2, s2, c12) = (q[0].cos(), q[1].cos(), q[1].sin(), (q[0] + q[1]).cos());
        let d11 = m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2.0 * l1 * lc2 * c2) + i1 + i2;
        let d12 = m2 * (lc2 * lc2 + l1 * lc2 * c2) + i2;
        let d22 = m2 * lc2 * lc2 + i2;
        let h = -m2 * l1 * lc2 * s2;
        let m = Matrix2::new(d11, d12, d12, d22);
        let b = Vector2::new(
            h * (2.0 * qd[0] * qd[1] + qd[1] * qd[1]),
            -h * qd[0] * qd[0],
        );
        let gravity = Vector2::new(
            (m1 * lc1 + m2 * l1) * g * c1 + m2 * lc2 * g * c12,
            m2 * lc2 * g * c12,
        );
        let pairs = [
            (
                "M",
                planar_2r::mass_matrix(&q).as_slice().to_vec(),
                m.as_slice().to_vec(),
            ),
            (
                "b",
                planar_2r::coriolis(&q, &qd).as_slice().to_vec(),
                b.as_slice().to_vec(),
            ),
            (
                "g",
                planar_2r::gravity(&q).as_slice().to_vec(),
                gravity.as_slice().to_vec(),
            ),
        ];
        for (name, got, want) in pairs {
            for (a, e) in got.iter().zip(&want) {
                assert!(
                    (a - e).abs() < 1e-12 * (1.0 + e.abs()),
                    "{name} at state {state}: {got:?} vs textbook {want:?}"
                );
            }
        }
    }
}
