description: >-
  Thesis 6.3, experiment 6 (Fig. 6.10): operational-space motion
  control, fully actuated and unconstrained, to x0 + (0.02, 0.03, -0.035) m.
angles: DH angles, hardware q3 = DH q3 + pi
robot: phantom_omni
# No constraint: P = I, Khatib's law (docs/control.md 5).
controller: {law: task_motion, task: [x, y, z], kp: 25, kd: 10}   # gains not given
# The thesis's x(0) = x0 = (0.132, 0, 0) m: DH (0, -pi/3, 2 pi/3), hardware
# (0, -1.047, 5.236), within Table 6.1; the reference is x(0) + the offsets.
initial: {q: [0, -pi/3, 2*pi/3]}
reference:
  task: [0.152, 0.03, -0.035]
duration: 5
settle: 4
expect: {steady_error: 1e-5}
thesis: plots only
