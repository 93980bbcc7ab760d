robot: phantom_omni
constraint:
  plane: {normal: [0, 0, 1], offset: start}
controller: {law: joint_motion, kp: 10, kd: 5}
initial: {q: [0, pi/3, -pi/6]}
reference:
  joints: [{move: [0.3, 0.5], duration: [1, 0]}, pi/4, solve]
duration: 1
