description: >-
  Thesis 5.3 (Fig. 5.20): operational-space force control (4.36) on
  z = 0 from x0, pressing down with 1 N while holding the tool.
robot: phantom_omni
constraint:
  plane: {normal: [0, 0, 1], offset: 0, unilateral: true}   # a surface: it pushes, never pulls
# The pure force law of 4.36: K_f 0.4 and no motion gains (Kp = Kd = 0), so
# the motion part only keeps the task acceleration zero; from rest the tool
# stays at x0.
controller: {law: task_hybrid, task: [x, y], kp: 0, kd: 0, force_gain: 0.4}
initial: {q: [0, pi/3, -2*pi/3]}
reference:
  task: [0.132, 0]
force:
  lambda: [-1]   # N along the plane normal; negative: the robot pushes down (docs/control.md 3)
duration: 5
settle: 1
expect: {steady_error: 1e-6, steady_force_error: 1e-6}
thesis: reached within a short period
# The simulation chapter poses the arm in the model's angles, outside the
# hardware ranges of Table 6.1 (robots/phantom_omni.yaml), which the E runs keep.
plant: {limits: false}
