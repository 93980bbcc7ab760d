robot: phantom_omni
controller: {law: joint_motion, kp: 10, kd: 5}
initial: {q: [0, -0.5, 0.5]}
reference:
  joints: [0, -0.5, 0.5]
noise: {torque: [1e-3, 1e-3]}
duration: 1
