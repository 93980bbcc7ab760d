description: >-
  Panda with joint 4 (the elbow) passive: the forearm falls about it, and the law spins the wrist to its limit within milliseconds: refused before the start.
robot: panda
passive: [4]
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
expect: {refused: true}
