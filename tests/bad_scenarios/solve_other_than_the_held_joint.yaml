robot: phantom_omni
constraint:
  joint: {index: 1, value: start}
controller: {law: joint_motion, kp: 10, kd: 5}
initial: {q: [0, pi/3, -pi/6]}
reference:
  joints: [0, solve, 0]
duration: 1
