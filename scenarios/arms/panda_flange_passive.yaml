description: >-
  Panda with joint 7 (the flange turn) passive and a position task: the task needs nothing of the flange, but the hand's centre of mass lies off its axis, so the flange swings as an undamped pendulum (about +-0.4 rad at up to 1.4 rad/s, inside its 2.61 rad/s) that no torque of the actuated joints damps without disturbing the tool: the tool holds its target within 3 um while the hand swings. Converges within the limits, to that band.
robot: panda
passive: [7]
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
expect: {steady_error: 1e-5}
