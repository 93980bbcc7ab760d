description: >-
  Thesis 6.3, experiment 4 (Fig. 6.16-6.17): force control only, joint 2
  passive, with the force-priority law (spec 4.6); its free direction (joint 1) holds q1.
robot: phantom_omni
constraint:
  plane: {normal: [0, 0, 1], offset: 0}   # the tip at z = 0 on the target (spec 7.3)
passive: [2]
controller: {law: force_priority, kp: 20, kd: 5, force_gain: 0.7}   # G_f assumed; the PD acts in the free directions
initial: {q: [0, -pi/4, pi/2]}
reference:
  joints: [0, -pi/4, pi/2]
force:
  joint: [0, 0.1, 0.05]
# On the frictionless plane the force law leaves the arm's other motion free:
# with a link unpowered the elbow folds under gravity within a few tenths of
# a second (the hardware held through friction). The replay covers the
# force transient, which settles in about 20 samples (e[k] = -0.7 e[k-1]).
duration: 0.15
settle: 0.05
output_dt: 0.001
expect: {force_error: 2e-4}
thesis: force ss 0.0002, 0.001 N m
