description: >-
  UR5 with joint 1 passive and a target 0.09 m out of the arm's plane. Gravity puts no torque on the base joint, so the arm's momentum about it stays zero and the base turns only as the other joints move; with it held, the other joints come no nearer than 9 mm. The law would have to swim the arm around (with the limits off it does, at up to 1.6 times the wrist's speed limit): refused before the start.
robot: robots/ur5.yaml
passive: [1]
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
