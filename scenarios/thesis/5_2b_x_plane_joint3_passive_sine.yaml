description: >-
  Thesis 5.2 (Fig. 5.18-5.19): as 5.2a with a sinusoidal reference
  y = 0.03 sin(0.5 t), with the thesis's own gains Kp 10, Kd 0.
robot: phantom_omni
constraint:
  plane: {normal: [1, 0, 0], offset: 0.132}   # the constraint x = 0.132 m, through x0
passive: [3]
# Kd 0: undamped, the tracking error of the start (the reference starts
# with yd = 0.015 m/s at rest) never decays; 5_2b_..._damped runs Kd 5.
controller: {law: task_motion, task: [y, z], kp: 10, kd: 0}
initial: {q: [0, pi/3, -2*pi/3]}
reference:
  task: [{amplitude: 0.03, omega: 0.5}, 0]
duration: 20
settle: 15
# The start's oscillation stays: about 5e-3 m in y, as long as the run goes.
expect: {steady_error: 1e-2}
thesis: q1, q2 both move
# The simulation chapter poses the arm in the model's angles, outside the
# hardware ranges of Table 6.1 (robots/phantom_omni.yaml), which the E runs keep.
plant: {limits: false}
