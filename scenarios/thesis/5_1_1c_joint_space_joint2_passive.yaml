description: >-
  Thesis 5.1.1 (Fig. 5.9-5.10): joint-space motion control of the
  underactuated arm (4.19) on the vertical constraint, joint 2 passive.
robot: phantom_omni
constraint:
  plane: {normal: [0, 0, 1], offset: start}   # the plane's height is not stated: through the start
passive: [2]
controller: {law: joint_motion, kp: 10, kd: 5}
initial: {q: [0, pi/3, -pi/6]}
reference:
  joints: [{amplitude: 0.1, omega: 1}, pi/4, solve]
duration: 20
settle: 18
expect: {steady_error: 1e-3}
thesis: tracks
# The simulation chapter poses the arm in the model's angles, outside the
# hardware ranges of Table 6.1 (robots/phantom_omni.yaml), which the E runs keep.
plant: {limits: false}
