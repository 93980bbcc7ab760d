description: >-
  Panda in free space with joint 1 (the base turn) passive and the tool moved within the arm's plane (it starts at (0.403, 0, 0.574) m): nothing needs the base to turn; converges.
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
  task: [0.45, 0, 0.5]
duration: 5
settle: 4
expect: {steady_error: 1e-6}
