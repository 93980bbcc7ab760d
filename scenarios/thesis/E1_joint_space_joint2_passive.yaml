description: >-
  Thesis 6.3, experiment 1 (Fig. 6.2-6.3): joint-space motion control (4.19)
  of the PHANTOM on the table, joint 2 passive.
  From the projected start; E1_joint_space_joint2_passive_hardware_start runs the other.
angles: DH angles, hardware q3 = DH q3 + pi
robot: phantom_omni
constraint:
  plane: {normal: [0, 0, 1], offset: 0}   # the tip at z = 0 on the target
passive: [2]
controller: {law: joint_motion, kp: 40, kd: 1}
# Hardware angles mapped to DH ones: q3_DH = q3_hw - pi, the map under which
# the target's tip lies on the table and E3's (0, 0.1, 0.05) N m is Jc^T lambda.
# Start (0, -0.26, 3.78) hw = (0, -0.26, 0.6384) DH lies 14.8 mm above the
# table; the run starts from its projection (0, -0.3076, 0.6151).
initial: {q: [0, -0.26, 3.78 - pi]}
reference:
  # (0.1 sin(0.4 pi t), -pi/4, 3 pi/2) hw = (., -pi/4, pi/2) DH
  joints: [{amplitude: 0.1, omega: 0.4*pi}, -pi/4, pi/2]
# The chapter's plant, the same in E1-E5 (docs/thesis.md, "The plant of
# chapter 6"): the table is a compliant contact, with the stylus's friction.
plant:
  contact: {stiffness: 2000, damping: 12, friction: 0.005}
duration: 20
# G_D = 1 leaves a damping ratio of about 0.08; on the table the start's
# transient has died out by 15 s (the window's trend is flat).
settle: 15
# On the chapter's plant the stylus's friction lags joint 1's sine by up to
# 2e-2 rad; the table's give leaves joints 2 and 3 about 1e-3 rad off.
expect: {steady_error: 3e-2}
thesis:
  reports: max e1 0.023; ss e2 0.017, e3 0.041 rad
  compare:
    - {metric: max_error, axis: e1, value: 0.023, factor: 2, why: "the same law and gains on estimated inertias (the thesis gives none): the same order"}
    - {metric: steady_error, axis: e2, value: 0.017, upper_bound: true, why: "the chapter's plant has the table's give and the stylus's friction, not the hardware's noise or its masses"}
    - {metric: steady_error, axis: e3, value: 0.041, upper_bound: true, why: "the chapter's plant has the table's give and the stylus's friction, not the hardware's noise or its masses"}
