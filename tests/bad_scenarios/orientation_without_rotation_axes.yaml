robot: panda
controller: {law: task_motion, task: [x, y, z], kp: 1, kd: 1}
initial: {q: [0, -0.3, 0, -2, 0, 1.8, 0.8]}
reference:
  task: [0.3, 0, 0.5]
  orientation: {rpy: [pi, 0, 0]}
duration: 1
