robot: panda
controller:
  law: joint_motion
  kp: 1
  kd: 1
  integral: {ki: 1, limit: 1}
initial: {q: [0, -0.3, 0, -2, 0, 1.8, 0.8]}
reference: {joints: [0, -0.3, 0, -2, 0, 1.8, 0.8]}
duration: 1
