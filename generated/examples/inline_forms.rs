//! Takes the address of every bundled robot's `#[inline]` functions (the
//! batch and `f32` forms), which the library compiles only where they are
//! called, so that this binary holds one copy of each: where
//! `tests/benches/code_size.py` measures them.
//!
//! ```sh
//! cargo build --release -p projdyn-robots --example inline_forms
//! ```

use std::hint::black_box;

fn main() {
    let mut taken = 0;
    macro_rules! take {
        ($module:ident, $type:ident, $file:literal) => {{
            use projdyn_robots::$module as robot;
            black_box(robot::inverse_dynamics_batch as fn(_, _, _, _) -> _);
            black_box(robot::forward_dynamics_batch as fn(_, _, _, _) -> _);
            black_box(robot::dynamics_batch as fn(_, _, _) -> _);
            black_box(robot::inverse_dynamics_f32 as fn(_, _, _) -> _);
            black_box(robot::forward_dynamics_f32 as fn(_, _, _) -> _);
            taken += 5;
        }};
    }
    projdyn_robots::for_each_robot!(take);
    println!(
        "{taken} functions of {} robots",
        projdyn_robots::ROBOTS.len()
    );
}
