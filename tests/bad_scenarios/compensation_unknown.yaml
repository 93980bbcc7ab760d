robot: phantom_omni
passive: [3]
controller: {law: task_motion, task: [x, y], kp: 55, kd: 10, compensation: least_squares}
initial: {q: [0, pi/3, -pi/6]}
reference:
  task: [0.15, 0.05]
duration: 1
