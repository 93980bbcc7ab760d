robot: phantom_omni
controller: {law: joint_motion, kp: 10, kd: 5}
initial: {q: [0, 0, 0]}
reference:
  joints: [0,0,0]
duration: 1
plant: {friction: 7}
