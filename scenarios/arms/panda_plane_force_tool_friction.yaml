description: >-
  panda_plane_force on a compliant table with Coulomb friction at the tool,
  mu 0.2: the plant of the MuJoCo comparison (README, Python), its contact
  stiffness and damping those of MuJoCo's default soft contact (solref
  0.02 s, critical damping) for the tool's 2.7 kg along z. The projected
  law has no term for the friction force: the circle lags by 2 cm and the
  wrist tilts 0.15 rad, as in MuJoCo (2.3e-2 m, 0.16 rad). The bounds
  state that loss; the frictionless table leaves it at the ideal plane's.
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
plant:
  contact: {stiffness: 7500, damping: 280, friction: 0.2}
duration: 8
settle: 6
expect: {steady_error: 3e-2, steady_orientation_error: 0.2, steady_force_error: 1}
