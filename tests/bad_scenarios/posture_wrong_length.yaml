robot: panda
controller:
  law: task_motion
  task: [x, y, z]
  kp: 1
  kd: 1
  posture: {q: [0, 0, 0], kp: 10, kd: 5}
initial: {q: [0, -0.3, 0, -2, 0, 1.8, 0.8]}
reference: {task: [0.3, 0, 0.5]}
duration: 1
