description: >-
  Thesis 5.3 (Fig. 5.23-5.24): operational-space hybrid control (4.39) on
  z = 0, fully actuated: a sinusoid in y while pressing with 0.1 N.
robot: phantom_omni
constraint:
  plane: {normal: [0, 0, 1], offset: 0, unilateral: true}   # a surface: it pushes, never pulls
controller: {law: task_hybrid, task: [x, y], kp: 65, kd: 5, force_gain: 0.8}
initial: {q: [0, pi/3, -2*pi/3]}
reference:
  task: [0.132, {amplitude: 0.02, omega: 1}]   # amplitude not given in the thesis
force:
  lambda: [-0.1]
duration: 10
settle: 8
expect: {steady_error: 1e-5, steady_force_error: 1e-6}
thesis: tracks
# The simulation chapter poses the arm in the model's angles, outside the
# hardware ranges of Table 6.1 (robots/phantom_omni.yaml), which the E runs keep.
plant: {limits: false}
