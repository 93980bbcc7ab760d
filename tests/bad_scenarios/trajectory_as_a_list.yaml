robot: phantom_omni
controller: {law: joint_motion, kp: 10, kd: 5}
initial: {q: [0, 0, 0]}
reference:
  trajectory: [1]
duration: 1
