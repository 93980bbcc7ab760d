robot: phantom_omni
controller: {law: joint_motion, kp: 10, kd: 5}
reference:
  trajectory: {file: trajectories/no_such_file.csv, periodic: true}
duration: 1
