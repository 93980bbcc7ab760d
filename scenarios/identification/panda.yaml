description: >-
  The Panda along an excitation trajectory (panda_excitation.csv, written by
  `projdyn excite panda`), twelve periods of 10 s, with encoder and torque
  noise: the series `projdyn identify panda` fits.
robot: panda
controller: {law: joint_motion, kp: 400, kd: 40}
reference:
  trajectory: {file: panda_excitation.csv, periodic: true}
duration: 120
output_dt: 0.005
noise: {encoder: 1e-5, filter_wn: 150, torque: 0.05, seed: 1}
