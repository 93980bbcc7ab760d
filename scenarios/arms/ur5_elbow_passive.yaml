description: >-
  UR5 with joint 3 (the elbow) passive: the forearm and wrist fall about the elbow, and holding the tool on its task spins wrist_1 to its limit in under 20 ms: refused before the start.
robot: robots/ur5.yaml
passive: [3]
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
expect: {refused: true}
