robot: panda
controller:
  law: task_motion
  task: [x, y, z]
  kp: 25
  kd: 10
  friction_compensation: {rest_band: -0.01}
initial: {q: [0, -0.3, 0, -2, 0, 1.8, 0.8]}
reference: {task: [0.45, 0.15, 0.48]}
duration: 1
