robot: phantom_omni
controller: {law: joint_motion, kp: 10, kd: 5}
reference:
  trajectory: trajectories/not_a_number.csv
duration: 1
