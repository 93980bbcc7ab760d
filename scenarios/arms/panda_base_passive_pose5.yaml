description: >-
  Panda with joint 1 passive under a five-axis task (position and the tool axis's direction) toward a target out of the arm's plane: six actuated joints, five task axes and the base's zero torque leave one degree of freedom, and holding the tool's orientation while the base is carried round takes joint 7 to its 2.61 rad/s limit in a few ms: refused before the start (with the limits off, the thesis's minimum-norm compensation peaks at 71 times the limit, the inertia-weighted one at 31).
robot: panda
passive: [1]
controller:
  law: task_motion
  task: [x, y, z, rx, ry]
  kp: 25
  kd: 10
  posture: {q: start, kp: 16, kd: 8}
initial: {q: [0, -0.3, 0, -2, 0, 1.8, 0.8]}
reference:
  task: [0.4, 0.1, 0.55]
  orientation: start
duration: 5
settle: 4
expect: {refused: true}
