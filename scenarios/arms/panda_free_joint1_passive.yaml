description: >-
  Panda in free space with joint 1 (the base turn) passive, no motor: the
  tool to a target 0.13 m away, out of the arm's plane. The null space of
  the three-axis task carries the torque the base cannot take (docs/control.md 5.2),
  and the posture acts only where it needs no passive torque.
robot: panda
passive: [1]
controller:
  law: task_motion
  task: [x, y, z]
  kp: 25
  kd: 10
  posture: {q: start, kp: 16, kd: 8}
initial: {q: [0, -0.3, 0, -2, 0, 1.8, 0.8]}
reference:
  task: [0.4, 0.1, 0.55]
duration: 5
settle: 4
expect: {steady_error: 1e-6}
