robot: phantom_omni
controller:
  law: joint_motion
  kp: 10
  kd: 5
  friction_compensation: true
initial: {q: [0, pi/3, -pi/6]}
reference:
  joints: [0, pi/4, -pi/6]
duration: 1
