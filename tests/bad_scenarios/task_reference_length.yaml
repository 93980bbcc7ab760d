robot: phantom_omni
controller: {law: task_motion, task: [x, y], kp: 1, kd: 1}
initial: {q: [0, 1, -1]}
reference: {task: [0.1, 0, 0]}
duration: 1
