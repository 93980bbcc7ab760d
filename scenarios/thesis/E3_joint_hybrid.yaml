description: >-
  Thesis 6.3, experiment 3 (Fig. 6.12-6.15): joint-space hybrid motion/force
  control, (4.21) with B = I, i.e. (4.12), pressing with (0, 0.1, 0.05) N m.
robot: phantom_omni
constraint:
  plane: {normal: [0, 0, 1], offset: 0, unilateral: true}   # the tip at z = 0 on the target, a surface (spec 7.3)
# G_P 40, G_D 1 assumed from E1/E2; G_f 0.7 (spec 7.3).
controller: {law: joint_hybrid, kp: 40, kd: 1, force_gain: 0.7}
# Hardware angles mapped to DH ones as spec 7.3 proposes: q3_DH = q3_hw - pi.
# Start (0, -0.26, 3.78) hw; the simulator projects it onto the plane.
initial: {q: [0, -0.26, 3.78 - pi]}
reference:
  # (0.1 sin(0.4 pi t), -pi/4, 3 pi/2) hw = (., -pi/4, pi/2) DH
  joints: [{amplitude: 0.1, omega: 0.4*pi}, -pi/4, pi/2]
force:
  joint: [0, 0.1, 0.05]   # = Jc^T lambda with lambda = -0.536 N on the target (spec 7.3)
duration: 20
settle: 15
expect: {position_error: 0.015, force_error: 0.003}
thesis: max e1 0.015; ss e2 0.013, e3 0.022 rad; force ss 0.004 (j2), 0.003 (j3) N m
