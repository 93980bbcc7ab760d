description: >-
  Thesis 6.3, experiment 2 (Fig. 6.9-6.11): as E1 with joint 3 passive.
robot: phantom_omni
constraint:
  plane: {normal: [0, 0, 1], offset: 0}   # the tip at z = 0 on the target (spec 7.3)
passive: [3]
controller: {law: joint_motion, kp: 40, kd: 1}
# Hardware angles mapped to DH ones as spec 7.3 proposes: q3_DH = q3_hw - pi.
# Start (0, -0.26, 3.78) hw; the simulator projects it onto the plane.
initial: {q: [0, -0.26, 3.78 - pi]}
reference:
  # (0.1 sin(0.4 pi t), -pi/4, 3 pi/2) hw = (., -pi/4, pi/2) DH
  joints: [{amplitude: 0.1, omega: 0.4*pi}, -pi/4, pi/2]
duration: 20
settle: 15
expect: {position_error: 0.021}
thesis: max e1 0.021; ss e2 0.025, e3 0.032 rad
