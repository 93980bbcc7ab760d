description: >-
  Thesis 6.3, experiment 1 (Fig. 6.6-6.8): joint-space motion control (4.19)
  of the PHANTOM on the table, joint 2 passive. Hardware figures (friction,
  stylus, estimated force) are upper bounds for this model-exact replay.
robot: phantom_omni
constraint:
  plane: {normal: [0, 0, 1], offset: 0}   # the tip at z = 0 on the target (spec 7.3)
passive: [2]
controller: {law: joint_motion, kp: 40, kd: 1}
# Hardware angles mapped to DH ones as spec 7.3 proposes: q3_DH = q3_hw - pi.
# Start (0, -0.26, 3.78) hw; the simulator projects it onto the plane.
initial: {q: [0, -0.26, 3.78 - pi]}
reference:
  # (0.1 sin(0.4 pi t), -pi/4, 3 pi/2) hw = (., -pi/4, pi/2) DH
  joints: [{amplitude: 0.1, omega: 0.4*pi}, -pi/4, pi/2]
duration: 20
settle: 15
expect: {position_error: 0.023}
thesis: max e1 0.023; ss e2 0.017, e3 0.041 rad
