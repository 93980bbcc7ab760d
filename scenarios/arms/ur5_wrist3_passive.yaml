description: >-
  UR5 with joint 6 (wrist_3, the flange turn) passive and a position task: the flange's axis runs through the tool point, so the task needs nothing of it and the coupling leaves it at rest: converges.
robot: robots/ur5.yaml
passive: [6]
controller:
  law: task_motion
  task: [x, y, z]
  kp: 25
  kd: 10
  posture: {q: start, kp: 16, kd: 8}
initial: {q: [0, -1.2, 1.5, -1.9, -1.57, 0]}
reference:
  task: [-0.6, -0.2, 0.33]
duration: 6
settle: 5
expect: {steady_error: 1e-6}
