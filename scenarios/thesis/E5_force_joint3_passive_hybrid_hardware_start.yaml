description: >-
  E5 with the other start: the table through the hardware start, 14.8 mm
  above E5's, so the joints hold the hardware start itself, unprojected.
angles: DH angles, hardware q3 = DH q3 + pi
robot: phantom_omni
constraint:
  plane: {normal: [0, 0, 1], offset: start, unilateral: true}   # the table: it pushes, never pulls
passive: [3]
controller: {law: joint_hybrid, kp: 40, kd: 1, force_gain: 0.7}
# The hardware start, on this table, held.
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
