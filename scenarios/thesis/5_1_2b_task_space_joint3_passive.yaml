description: >-
  Thesis 5.1.2 (Fig. 5.13-5.14): operational-space motion control of the
  underactuated arm (4.35, null-space torque) on z = 0, joint 3 passive.
robot: phantom_omni
constraint:
  plane: {normal: [0, 0, 1], offset: 0}
passive: [3]
controller: {law: task_motion, task: [x, y], kp: 0.1, kd: 0.5}
initial: {q: [0, pi/3, -2*pi/3]}
reference:
  task: [0.152, 0.1]
duration: 60
settle: 59
expect: {steady_error: 1e-4}
thesis: "plots only"
# The simulation chapter poses the arm in the model's angles, outside the
# hardware ranges of Table 6.1 (robots/phantom_omni.yaml), which the E runs keep.
plant: {limits: false}
