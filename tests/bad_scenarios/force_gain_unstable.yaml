robot: phantom_omni
constraint:
  plane: {normal: [0, 0, 1], offset: start}
controller: {law: joint_hybrid, kp: 10, kd: 5, force_gain: 1.2}
initial: {q: [0, pi/3, -pi/6]}
reference:
  joints: [0, pi/4, solve]
duration: 1
force: {lambda: [-0.5]}
