description: >-
  Thesis 6.3, experiment 5 (Fig. 6.9): as E4a with joint 3 passive, the
  law of 4.21 with the passive joint's B. As in E4a it keeps the motion and
  cannot control the force (Pi = 0). The force-priority variant does not
  run here: from this start, with joint 3 passive, it brings the arm to
  the singularity of W B (Jc inv(M) e2 = 0) within 40 ms, where the law
  refuses (tests/scenarios.rs checks it).
  From the projected start; E5_force_joint3_passive_hybrid_hardware_start runs the other.
angles: DH angles, hardware q3 = DH q3 + pi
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
# Torque constants assumed as in E4a.
saturation: {torque_constant: [0.1, 0.1, 0.1]}
# The chapter's plant, the same in E1-E5 (docs/thesis.md, "The plant of
# chapter 6"): the table is a compliant contact, with the stylus's friction.
plant:
  contact: {stiffness: 2000, damping: 12, friction: 0.005}
duration: 5
settle: 4
# The table gives under the arm and its pressing: the joints settle 1e-3 to
# 2e-3 rad from the start they hold.
expect: {steady_error: 3e-3}
thesis: plots only
