description: >-
  Thesis 6.3, experiment 4 (Fig. 6.8) with the force-priority law
  (docs/control.md 4.6, derived, not in the thesis): the constraint force first, joint 1's
  PD toward the start in what is left. Nothing controls the arm's fall
  with joint 2 passive: the plant's friction holds it, as the hardware's did.
angles: DH angles, hardware q3 = DH q3 + pi
robot: phantom_omni
constraint:
  plane: {normal: [0, 0, 1], offset: 0, unilateral: true}   # the table: it pushes, never pulls
passive: [2]
controller: {law: force_priority, kp: 40, kd: 1, force_gain: 0.7}
# The projected hardware start, held, as in E4a.
initial: {q: [0, -0.26, 3.78 - pi]}
reference:
  joints: [start, start, start]
force:
  joint: [0, 0.1, 0.05]
# Torque constants assumed as in E4a. Not the chapter's plant (docs/thesis.md):
# this derived law leaves nothing to hold passive joint 2, so the run keeps the
# ideal plane and 0.015 N m of Coulomb friction per joint, the least of 0.01,
# 0.015, 0.02 N m that holds the arm within 1e-4 rad (0.01 lets it creep, none
# lets it fold within 0.15 s; on the chapter's table it folds at 0.14 s).
saturation: {torque_constant: [0.1, 0.1, 0.1]}
plant:
  friction: [{coulomb: 0.015}, {coulomb: 0.015}, {coulomb: 0.015}]
duration: 5
settle: 4
expect: {steady_error: 1e-4}
thesis:
  reports: force ss 0.0002, 0.001 N m
  compare:   # the thesis had no force sensor: its figures are its estimate's (f_hat), the plant's beside them (f)
    - {metric: steady_force_error, axis: f_hat2, value: 0.0002, upper_bound: true, why: "the estimate, from the model and the commanded torque, agrees with the desired force as the thesis's did; the plant's force (f2) does not"}
    - {metric: steady_force_error, axis: f_hat3, value: 0.001, upper_bound: true, why: "as for f_hat2; the plant's f3 is off"}
    - {metric: steady_force_error, axis: f2, value: 0.0002, differs: true, why: "the law's torque is the frictionless dynamics' answer; with the arm held by friction the table takes only part of it, and the model-based estimate it feeds back cannot see that"}
    - {metric: steady_force_error, axis: f3, value: 0.001, differs: true, why: as for f2}
