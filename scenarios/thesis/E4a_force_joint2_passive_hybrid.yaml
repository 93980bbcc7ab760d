description: >-
  Thesis 6.3, experiment 4 (Fig. 6.8): force control with joint 2 passive,
  the joints kept at their initial positions, with the law the thesis
  names, 4.21: (I + H) Gamma_hyb with the passive joint's B (docs/control.md 4.5).
  With one constraint and one passive joint Pi = 0: the law keeps the
  motion and cannot control the force (the thesis: "only position or
  constraint force can be controlled"). E4b runs the force-priority law.
  From the projected start; E4a_force_joint2_passive_hybrid_hardware_start runs the other.
angles: DH angles, hardware q3 = DH q3 + pi
robot: phantom_omni
constraint:
  plane: {normal: [0, 0, 1], offset: 0, unilateral: true}   # the table: it pushes, never pulls
passive: [2]
controller: {law: joint_hybrid, kp: 40, kd: 1, force_gain: 0.7}   # E1-E3's gains and G_f
# Hardware start (0, -0.26, 3.78) hw = (0, -0.26, 0.6384) DH (q3_DH = q3_hw - pi,
# as in E1) lies 14.8 mm above the table; the run starts from its projection
# (0, -0.3076, 0.6151), and "kept at their initial positions" holds that.
initial: {q: [0, -0.26, 3.78 - pi]}
reference:
  joints: [start, start, start]
force:
  joint: [0, 0.1, 0.05]   # N m; at this start only its part (I - P) Gamma_d is reachable
# Assumed, as the thesis gives none: torque constants 0.1 N m/A (1.6 A is
# then 0.16 N m, above what the experiment asks).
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
thesis:
  reports: force ss 0.0002, 0.001 N m
  compare:   # the thesis had no force sensor: its figures are its estimate's (f_hat), the plant's beside them (f)
    - {metric: steady_force_error, axis: f_hat2, value: 0.0002, differs: true, why: "Pi = 0: the estimate sees the force this law cannot control, as the plant has it (docs/control.md 4.5)"}
    - {metric: steady_force_error, axis: f_hat3, value: 0.001, differs: true, why: "Pi = 0, as above"}
    - {metric: steady_force_error, axis: f2, value: 0.0002, differs: true, why: "Pi = 0: this law cannot control the force with joint 2 passive (docs/control.md 4.5)"}
    - {metric: steady_force_error, axis: f3, value: 0.001, differs: true, why: "Pi = 0, as above"}
