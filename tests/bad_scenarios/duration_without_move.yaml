robot: phantom_omni
constraint:
  plane: {normal: [0, 0, 1], offset: start}
controller: {law: joint_motion, kp: 10, kd: 5}
initial: {q: [0, pi/3, -pi/6]}
reference:
  joints: [{amplitude: 0.1, omega: 1, duration: 2}, pi/4, solve]
duration: 1
