robot: phantom_omni
controller: {law: joint_hybrid, kp: 1, kd: 1, force_gain: 0.5}
initial: {q: [0, 1, -1]}
reference: {joints: [0, 1, -1]}
force: {lambda: [-1]}
duration: 1
