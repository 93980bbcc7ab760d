description: >-
  UR5 with joint 4 (wrist_1) passive. The wrist carries 1.6 kg of links under gravity with 0.03 kg m^2 of inertia about the joint; only the off-diagonal inertia of the shoulder and elbow can hold it, so the law sends it to its 3.2 rad/s limit in about 20 ms, at Kp 4, 9 and 25 alike: refused before the start.
robot: robots/ur5.yaml
passive: [4]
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
