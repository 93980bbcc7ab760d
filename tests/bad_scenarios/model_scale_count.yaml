robot: phantom_omni
model: {scale: {inertia: [1, 1]}}
controller: {law: joint_motion, kp: 10, kd: 5}
initial: {q: [0, pi/3, -pi/6]}
reference:
  joints: [0, pi/4, -pi/4]
duration: 1
