robot: phantom_omni
controller: {law: joint_motion, kp: 1, kd: 1}
initial: {q: [0, 1, -1]}
reference: {joints: [0, 1, -1]}
duration: 1
thesis:
  reports: max e1 0.02
  compare:
    - {metric: max_error, axis: e4, value: 0.02, upper_bound: true}
