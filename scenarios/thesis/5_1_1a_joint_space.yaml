description: >-
  Thesis 5.1.1 (Fig. 5.4-5.5): joint-space motion control (4.6) on the
  vertical constraint (tool on a horizontal plane), fully actuated.
robot: phantom_omni
constraint:
  plane: {normal: [0, 0, 1], offset: start}   # the plane's height is not stated: through the start
controller: {law: joint_motion, kp: 15, kd: 10}
initial: {q: [0, pi/3, -pi/6]}
reference:
  # The printed q_d = (0.1 sin t, pi/4, 0) lies 6.4 mm off the plane through the start;
  # q3 is solved onto it instead.
  joints: [{amplitude: 0.1, omega: 1}, pi/4, solve]
duration: 20
settle: 15
expect: {steady_error: 1e-5}
thesis: tracks (plots only)
# The simulation chapter poses the arm in the model's angles, outside the
# hardware ranges of Table 6.1 (robots/phantom_omni.yaml), which the E runs keep.
plant: {limits: false}
