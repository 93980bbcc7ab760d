description: >-
  Thesis 6.3, experiment 7 (Fig. 6.11): as E6 with x = x0 + 0.001 sin(2 pi t).
angles: DH angles, hardware q3 = DH q3 + pi
robot: phantom_omni
# No constraint: P = I, Khatib's law (docs/control.md 5).
controller: {law: task_motion, task: [x, y, z], kp: 25, kd: 10}
# The thesis's x(0) = x0 = (0.132, 0, 0) m: DH (0, -pi/3, 2 pi/3), hardware
# (0, -1.047, 5.236), within Table 6.1; the reference is x(0) + the offsets.
initial: {q: [0, -pi/3, 2*pi/3]}
reference:
  task: [{amplitude: 0.001, omega: 2*pi, offset: 0.132}, 0.03, -0.035]
duration: 5
settle: 4
expect: {steady_error: 1e-5}
thesis: plots only
