description: >-
  Thesis 6.3, experiment 6 (Fig. 6.20-6.21): operational-space motion
  control, fully actuated and unconstrained, to x0 + (0.02, 0.03, -0.035) m.
robot: phantom_omni
# No constraint: P = I, Khatib's law (spec 5).
controller: {law: task_motion, task: [x, y, z], kp: 25, kd: 10}   # gains not given
initial: {q: [0, -0.26, 3.78 - pi]}
reference:
  task: [0.152, 0.03, -0.035]
duration: 5
settle: 4
expect: {position_error: 1e-5}
thesis: plots only
