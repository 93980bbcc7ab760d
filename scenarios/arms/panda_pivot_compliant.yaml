description: >-
  Panda turning its tool about a point it is held at, the tool's axis to
  straight down: a remote centre of motion, as at a trocar. The controller
  projects onto the ideal point; the plant's hold gives (10 kN/m, damped
  with 200 N s/m), so the tool sinks by the load it carries over k, 4.5 mm
  under 45 N, and turns about where it sank to.
robot: panda
constraint:
  point: start
controller:
  law: task_motion
  task: [rx, ry, rz]
  kp: 16
  kd: 8
  posture: {q: start, kp: 16, kd: 8}
initial: {q: [0, -0.3, 0, -2, 0, 1.8, 0.8]}
reference:
  task: []
  orientation: {rpy: [pi, 0, 0]}   # the tool's axis straight down (URDF roll-pitch-yaw)
plant:
  contact: {stiffness: 10000, damping: 200}
duration: 5
settle: 4
expect: {steady_orientation_error: 1e-5}
