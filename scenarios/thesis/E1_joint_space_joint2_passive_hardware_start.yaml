description: >-
  E1 with the other start: the table through the hardware start, 14.8 mm
  above the plane of E1's target, so the run starts where the hardware
  did, unprojected, and its joint reference lies below the table. The
  steady errors are then where the table stops the arm short of the
  reference: the thesis's order, as its hardware's were.
angles: DH angles, hardware q3 = DH q3 + pi
robot: phantom_omni
constraint:
  plane: {normal: [0, 0, 1], offset: start}   # through the tool at the hardware start
passive: [2]
controller: {law: joint_motion, kp: 40, kd: 1}
# Hardware angles mapped to DH ones: q3_DH = q3_hw - pi, the map under which
# the target's tip lies at z = 0 (14.8 mm below this table).
# Start (0, -0.26, 3.78) hw = (0, -0.26, 0.6384) DH: on this table.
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
# The reference is below the table: joint 2 stops 6.7e-2 rad short of it.
expect: {steady_error: 7e-2}
thesis:
  reports: max e1 0.023; ss e2 0.017, e3 0.041 rad
  compare:
    - {metric: max_error, axis: e1, value: 0.023, factor: 2, why: "the same law and gains on estimated inertias (the thesis gives none): the same order"}
    - {metric: steady_error, axis: e2, value: 0.017, differs: true, why: "the table stops joint 2 short of a reference below it; ours is 2.7 to 5 times the thesis's"}
    - {metric: steady_error, axis: e3, value: 0.041, factor: 2, why: "the table stops joint 3 short of a reference below it, as the hardware's did: the same order"}
