robot: phantom_omni
constraint:
  joint: {index: 1, value: start}
controller: {law: joint_motion, kp: 10, kd: 10}
initial: {q: [0, 1.0, -0.5]}
reference:
  joints: [start, start, start]
plant:
  contact: {stiffness: 2000, damping: 12, friction: 0.1}
duration: 1
