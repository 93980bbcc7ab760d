description: >-
  The Panda along a second excitation trajectory (panda_excitation_2.csv,
  `projdyn excite panda --seed 2`), two periods, other noise: where the
  identified parameters' torque prediction is checked.
robot: panda
controller: {law: joint_motion, kp: 400, kd: 40}
reference:
  trajectory: {file: panda_excitation_2.csv, periodic: true}
duration: 20
output_dt: 0.005
noise: {encoder: 1e-5, filter_wn: 150, torque: 0.05, seed: 2}
