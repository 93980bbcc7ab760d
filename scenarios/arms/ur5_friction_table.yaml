description: >-
  The same UR5 with joint friction on a table: the tool slides to a point
  on the plane it starts on and presses 10 N, its orientation held. With
  the friction compensation at rest the force estimate and the law take the
  same friction, and the plant's force is the desired one to the last
  digits; without it the motion sticks 2.4e-3 m short and the force is off
  by 0.15 N (1.5 %).
robot: ../../examples/user-crate/robots/ur5.yaml
constraint:
  plane: {normal: [0, 0, 1], offset: start, unilateral: true}
controller:
  law: task_hybrid
  task: [x, y, rx, ry, rz]
  kp: 25
  kd: 10
  force_gain: 0.5
  friction_compensation: true
initial: {q: [0, -1.2, 1.5, -1.9, -1.57, 0]}
reference:
  task: [-0.6, -0.2]
force:
  lambda: [-10]   # N along the normal; negative: the tool pushes on the table
duration: 6
settle: 5
expect: {steady_error: 1e-6, steady_orientation_error: 1e-6, steady_force_error: 1e-6}
