description: >-
  Thesis 5.3 (Fig. 5.25-5.26): as 5.3c with joint 2 passive, (I + H) applied
  to the hybrid law. One plane and one passive joint leave no controllable
  force (Pi = 0, docs/control.md 4.5): motion is kept, the force is not.
robot: phantom_omni
constraint:
  plane: {normal: [0, 0, 1], offset: 0, unilateral: true}   # a surface: it pushes, never pulls
passive: [2]
controller: {law: task_hybrid, task: [x, y], kp: 65, kd: 5, force_gain: 0.8}
initial: {q: [0, pi/3, -2*pi/3]}
reference:
  task: [0.132, {amplitude: 0.02, omega: 1}]
force:
  lambda: [-0.1]
duration: 10
settle: 8
expect: {steady_error: 1e-5}
thesis: hybrid goal NOT achieved
# The simulation chapter poses the arm in the model's angles, outside the
# hardware ranges of Table 6.1 (robots/phantom_omni.yaml), which the E runs keep.
plant: {limits: false}
