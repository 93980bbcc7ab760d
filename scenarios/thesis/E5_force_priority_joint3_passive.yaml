description: >-
  Thesis 6.3, experiment 5 (Fig. 6.18-6.19): as E4 with joint 3 passive.
robot: phantom_omni
constraint:
  plane: {normal: [0, 0, 1], offset: 0}   # the tip at z = 0 on the target (spec 7.3)
passive: [3]
controller: {law: force_priority, kp: 20, kd: 5, force_gain: 0.7}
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
expect: {force_error: 1e-3}
thesis: plots only
