description: >-
  UR5 whose controller's model has every link 10 % heavier than the plant:
  the gravity it compensates is wrong, and the PD law alone settles 3.9e-2
  m off the target. Integral action on the task error (Ki 25 with Kp 25 and
  Kd 10: the closed loop's slowest poles at -1.55 +- 1.0i; an axis
  integrates only within 5 cm of its target, and the term commands at most
  20 m/s^2 or rad/s^2) takes the error away (docs/control.md 5.6).
robot: robots/ur5.yaml
model: {scale: {mass: 1.1}}
controller:
  law: task_motion
  task: [x, y, z, rx, ry, rz]
  kp: 25
  kd: 10
  integral: {ki: 25, limit: 20, zone: 0.05}
initial: {q: [0, -1.2, 1.5, -1.9, -1.57, 0]}
reference:
  task: [-0.6, -0.2, 0.33]
duration: 10
settle: 9
expect: {steady_error: 1e-6, steady_orientation_error: 1e-6}
