description: >-
  Thesis 5.2 (Fig. 5.15-5.17): operational-space motion control (4.35) on the
  horizontal constraint x = 0.132 m, joint 3 passive: the tool up to z = 0.03.
robot: phantom_omni
constraint:
  plane: {normal: [1, 0, 0], offset: 0.132}   # the constraint x = 0.132 m, through x0
passive: [3]
controller: {law: task_motion, task: [y, z], kp: 15, kd: 5}
initial: {q: [0, pi/3, -2*pi/3]}
reference:
  task: [0, 0.03]
duration: 10
settle: 8
expect: {steady_error: 1e-5}
# The thesis's "small drift in the other axes" is not reproduced: from x0
# the task and the plane are symmetric in y, so this model-exact replay
# keeps y at 0 to rounding (the steady error is y's and z's).
thesis: q1 stays at q1(0); small drift in other axes
# The simulation chapter poses the arm in the model's angles, outside the
# hardware ranges of Table 6.1 (robots/phantom_omni.yaml), which the E runs keep.
plant: {limits: false}
