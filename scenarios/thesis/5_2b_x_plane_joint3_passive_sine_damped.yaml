description: >-
  Thesis 5.2 (Fig. 5.18-5.19) with Kd 5 in place of the thesis's 0: as
  5.2a with a sinusoidal reference y = 0.03 sin(0.5 t).
robot: phantom_omni
constraint:
  plane: {normal: [1, 0, 0], offset: 0.132}   # the constraint x = 0.132 m, through x0
passive: [3]
# The thesis runs Kp 10, Kd 0: undamped, its tracking error never decays
# (the reference starts with yd = 0.015 m/s at rest). Kd 5 here.
controller: {law: task_motion, task: [y, z], kp: 10, kd: 5}
initial: {q: [0, pi/3, -2*pi/3]}
reference:
  task: [{amplitude: 0.03, omega: 0.5}, 0]
duration: 20
settle: 15
# The remaining error (about 2e-5 m) is the 1 ms zero-order hold of the torque.
expect: {steady_error: 1e-4}
thesis: q1, q2 both move
# The simulation chapter poses the arm in the model's angles, outside the
# hardware ranges of Table 6.1 (robots/phantom_omni.yaml), which the E runs keep.
plant: {limits: false}
