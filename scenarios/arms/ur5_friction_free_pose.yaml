description: >-
  UR5 with joint friction (the user-crate example's arm: Coulomb 1 N m on
  the first three joints, 0.3 N m on the wrist) in free space: the tool's
  whole pose to a point 0.2 m away. The model's friction compensation at
  rest gives each joint the measurement shows still its Coulomb torque in
  the direction the law drives it (docs/control.md 5.6): without it the
  joints stick and the run stops 9.6e-3 m and 0.14 rad short.
robot: ../../examples/user-crate/robots/ur5.yaml
controller:
  law: task_motion
  task: [x, y, z, rx, ry, rz]
  kp: 25
  kd: 10
  friction_compensation: true
initial: {q: [0, -1.2, 1.5, -1.9, -1.57, 0]}
reference:
  task: [-0.6, -0.2, 0.33]
duration: 6
settle: 5
expect: {steady_error: 1e-6, steady_orientation_error: 1e-6}
