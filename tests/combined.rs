//! The combined `dynamics` and `kinematics` functions return exactly what
//! the separate functions do (they render the same graph nodes), on every robot.
//! On targets with FMA a product one function also uses elsewhere is not
//! fused there, so the two agree to rounding instead (see `projdyn::fma`).

use nalgebra::{SMatrix, SVector};
use projdyn::RobotModel;
use projdyn_tests::{load, Rng};

/// Bit for bit without FMA; within 1e-13 relative to the larger entry with it.
fn agree<const R: usize, const C: usize>(a: &SMatrix<f64, R, C>, b: &SMatrix<f64, R, C>) -> bool {
    if projdyn::fma::FUSED {
        (a - b).amax() <= 1e-13 * a.amax().max(b.amax()).max(1.0)
    } else {
        a == b
    }
}

fn check<R: RobotModel<N>, const N: usize>(model: R, file: &str) {
    let robot = load(file);
    let mut rng = Rng::new(0xc0b1);
    for state in 0..200 {
        let q: SVector<f64, N> = rng.joint_vector(&robot, 1.0);
        let qd: SVector<f64, N> = rng.joint_vector(&robot, 0.7);
        let d = model.dynamics(&q, &qd);
        assert!(
            agree(&d.mass_matrix, &model.mass_matrix(&q)),
            "{}: state {state}: M",
            R::NAME
        );
        assert!(
            agree(&d.coriolis, &model.coriolis(&q, &qd)),
            "{}: state {state}: b",
            R::NAME
        );
        assert!(
            agree(&d.gravity, &model.gravity(&q)),
            "{}: state {state}: g",
            R::NAME
        );
        let k = model.kinematics(&q, &qd);
        assert!(
            agree(&k.pose, &model.forward_kinematics(&q)),
            "{}: state {state}: pose",
            R::NAME
        );
        assert!(
            agree(&k.jacobian, &model.jacobian(&q)),
            "{}: state {state}: J",
            R::NAME
        );
        assert!(
            agree(&k.jacobian_dot_qd, &model.jacobian_dot_qd(&q, &qd)),
            "{}: state {state}: Jd qd",
            R::NAME
        );
    }
}

macro_rules! combined_tests {
    ($module:ident, $type:ident, $file:literal) => {
        #[test]
        fn $module() {
            check(projdyn_robots::$module::$type, $file);
        }
    };
}

projdyn_robots::for_each_robot!(combined_tests);
