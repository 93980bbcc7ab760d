description: >-
  Panda on a table: the tool slides a circle of 5 cm radius on the plane it
  starts on while pressing down with 5 N, its axis turned normal to the
  table (rotation about the vertical left free); a posture keeps the spare
  joint near the start. The steady error is the 1 kHz sampling's: the
  torque is held over each millisecond while the circle goes on (halve dt
  and it falls about five times).
robot: panda
constraint:
  plane: {normal: [0, 0, 1], offset: start, unilateral: true}   # a real table: it pushes, never pulls
controller:
  law: task_hybrid
  task: [x, y, rx, ry]
  kp: 25
  kd: 10
  force_gain: 0.5
  posture: {q: start, kp: 16, kd: 8}
initial: {q: [0, -0.3, 0, -2, 0, 1.8, 0.8]}
reference:
  task:
    - {amplitude: 0.05, omega: 1, offset: 0.4251, phase: pi/2}   # x0 - 0.05 + 0.05 sin(t + pi/2): starts at x0
    - {amplitude: 0.05, omega: 1}
  orientation: {rpy: [pi, 0, 0]}
force:
  lambda: [-5]   # N along the normal; negative: the tool pushes on the table
duration: 8
settle: 6
expect: {steady_error: 1e-4, steady_orientation_error: 1e-3, steady_force_error: 1e-3}
