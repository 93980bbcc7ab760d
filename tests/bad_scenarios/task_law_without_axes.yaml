robot: phantom_omni
controller: {law: task_motion, kp: 1, kd: 1}
initial: {q: [0, 1, -1]}
reference: {task: [0.1, 0]}
duration: 1
