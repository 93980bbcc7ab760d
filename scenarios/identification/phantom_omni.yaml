description: >-
  The PHANTOM along an excitation trajectory (phantom_omni_excitation.csv,
  written by `projdyn excite phantom_omni`), twelve periods of 10 s, with
  encoder and torque noise: the series `projdyn identify phantom_omni` fits.
robot: phantom_omni
controller: {law: joint_motion, kp: 400, kd: 40}
reference:
  trajectory: {file: phantom_omni_excitation.csv, periodic: true}
duration: 120
output_dt: 0.005
noise: {encoder: 1e-5, filter_wn: 150, torque: 2e-4, seed: 1}
