robot: phantom_omni
controller: {law: task_motion, kp: 10, kd: 5, task: [x]}
initial: {q: [0, -0.5, 0.5]}
reference:
  task: [0.1]
  trajectory: trajectories/missing_q2.csv
duration: 1
