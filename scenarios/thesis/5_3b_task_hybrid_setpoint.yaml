description: >-
  Thesis 5.3 (Fig. 5.21-5.22): operational-space hybrid motion/force control
  (4.39) on z = 0, fully actuated: a set-point while pressing with 0.1 N.
robot: phantom_omni
constraint:
  plane: {normal: [0, 0, 1], offset: 0, unilateral: true}   # a surface: it pushes, never pulls
controller: {law: task_hybrid, task: [x, y], kp: 55, kd: 10, force_gain: 0.8}
initial: {q: [0, pi/3, -2*pi/3]}
reference:
  task: [0.15, 0.03]   # the thesis gives no values
force:
  lambda: [-0.1]
duration: 5
settle: 4
expect: {steady_error: 1e-5, steady_force_error: 1e-6}
thesis: tracks
# The simulation chapter poses the arm in the model's angles, outside the
# hardware ranges of Table 6.1 (robots/phantom_omni.yaml), which the E runs keep.
plant: {limits: false}
