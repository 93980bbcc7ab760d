robot: phantom_omni
controller: {law: joint_motion, kp: 10, kd: 5}
reference:
  joints: [0, -0.5, 0.5]
duration: 1
