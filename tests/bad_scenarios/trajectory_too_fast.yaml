robot: phantom_omni
controller: {law: joint_motion, kp: 10, kd: 5}
reference:
  trajectory: trajectories/too_fast.csv
duration: 1
