description: >-
  Thesis 5.1.2 (Fig. 5.11-5.12): operational-space motion control (4.30) on
  the vertical constraint z = 0, fully actuated: the tool to (0.152, 0.1).
robot: phantom_omni
constraint:
  plane: {normal: [0, 0, 1], offset: 0}
controller: {law: task_motion, task: [x, y], kp: 0.5, kd: 0.3}
initial: {q: [0, pi/3, -2*pi/3]}   # tool at x0 = (0.132, 0, 0)
reference:
  task: [0.152, 0.1]
duration: 60
settle: 55
expect: {steady_error: 1e-4}
thesis: plots only
# The simulation chapter poses the arm in the model's angles, outside the
# hardware ranges of Table 6.1 (robots/phantom_omni.yaml), which the E runs keep.
plant: {limits: false}
