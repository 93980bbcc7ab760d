robot: phantom_omni
controller: {law: joint_motion, kp: 10, kd: 5}
initial: {q: [0, -0.5, 0.5]}
reference:
  joints: [0, -0.5, 0.5]
  trajectory: trajectories/missing_q2.csv
duration: 1
