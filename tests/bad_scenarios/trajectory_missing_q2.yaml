robot: phantom_omni
controller: {law: joint_motion, kp: 10, kd: 5}
reference:
  trajectory: trajectories/missing_q2.csv
duration: 1
