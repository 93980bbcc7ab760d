description: >-
  The PHANTOM along a second excitation trajectory
  (phantom_omni_excitation_2.csv, `projdyn excite phantom_omni --seed 2`),
  two periods, other noise: where the identified parameters' torque
  prediction is checked.
robot: phantom_omni
controller: {law: joint_motion, kp: 400, kd: 40}
reference:
  trajectory: {file: phantom_omni_excitation_2.csv, periodic: true}
duration: 20
output_dt: 0.005
noise: {encoder: 1e-5, filter_wn: 150, torque: 2e-4, seed: 2}
