description: >-
  The Panda along its excitation trajectory (panda_excitation.csv), as
  panda.yaml, in a plant with joint friction its robot file does not have:
  viscous 0.2 N m s/rad and Coulomb 0.5 N m on joints 1-4, 0.05 and 0.1 on
  joints 5-7, sticking at rest (Karnopp). `projdyn identify panda` fits the
  friction beside the inertias, leaving out each joint's samples within
  1 / cutoff of its velocity reversals (docs/identification.md).
robot: panda
controller: {law: joint_motion, kp: 400, kd: 40}
reference:
  trajectory: {file: panda_excitation.csv, periodic: true}
duration: 120
output_dt: 0.005
noise: {encoder: 1e-5, filter_wn: 150, torque: 0.05, seed: 1}
plant:
  friction:
    - {viscous: 0.2, coulomb: 0.5, offset: 0}
    - {viscous: 0.2, coulomb: 0.5, offset: 0}
    - {viscous: 0.2, coulomb: 0.5, offset: 0}
    - {viscous: 0.2, coulomb: 0.5, offset: 0}
    - {viscous: 0.05, coulomb: 0.1, offset: 0}
    - {viscous: 0.05, coulomb: 0.1, offset: 0}
    - {viscous: 0.05, coulomb: 0.1, offset: 0}
