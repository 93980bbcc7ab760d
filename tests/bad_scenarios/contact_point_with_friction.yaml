robot: panda
constraint:
  point: start
controller:
  law: task_motion
  task: [rx, ry, rz]
  kp: 16
  kd: 8
initial: {q: [0, -0.3, 0, -2, 0, 1.8, 0.8]}
reference:
  task: []
plant:
  contact: {stiffness: 10000, damping: 200, friction: 0.3}
duration: 1
