robot: phantom_omni
constraint:
  plane: {normal: [0, 0, 1], offset: start}
controller: {law: joint_motion, kp: 10, kd: 10}
initial: {q: [0, 1.0, -0.5]}
reference:
  joints: [start, start, start]
plant:
  contact: {stiffness: 2000, damping: 1e300, friction: 0.1}
duration: 1
