robot: phantom_omni
controller: {law: task_motion, kp: 10, kd: 5, task: [x, z]}
initial: {q: [0, -0.5, 0.5]}
reference:
  trajectory: trajectories/task_xy.csv
duration: 1
