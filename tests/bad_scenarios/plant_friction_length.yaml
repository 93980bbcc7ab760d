robot: planar_2r
controller: {law: joint_motion, kp: 1, kd: 1}
initial: {q: [0, 0.5]}
reference: {joints: [0, 0.5]}
plant:
  friction: [{viscous: 0.1}]
duration: 1
