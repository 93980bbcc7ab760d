description: >-
  Thesis 6.3, experiment 5 (Fig. 6.9): as E4a with joint 3 passive, the
  law of 4.21 with the passive joint's B. As in E4a it keeps the motion and
  cannot control the force (Pi = 0). The force-priority variant does not
  run here: from this start, with joint 3 passive, it brings the arm to
  the singularity of W B (Jc inv(M) e2 = 0) within 40 ms, where the law
  refuses (tests/scenarios.rs checks it).
robot: phantom_omni
constraint:
  plane: {normal: [0, 0, 1], offset: 0, unilateral: true}   # the table: it pushes, never pulls
passive: [3]
controller: {law: joint_hybrid, kp: 40, kd: 1, force_gain: 0.7}
# The projected hardware start, held, as in E4a.
initial: {q: [0, -0.26, 3.78 - pi]}
reference:
  joints: [start, start, start]
force:
  joint: [0, 0.1, 0.05]
# Torque constants and friction assumed as in E4a.
saturation: {torque_constant: [0.1, 0.1, 0.1]}
plant:
  friction: [{coulomb: 0.015}, {coulomb: 0.015}, {coulomb: 0.015}]
duration: 5
settle: 4
expect: {steady_error: 1e-9}
thesis: plots only
