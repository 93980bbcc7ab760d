robot: phantom_omni
controller: {law: task_motion, task: [x, y], kp: 1, kd: 1}
initial: {q: [0, 1, -1]}
reference: {task: [start, 0]}
duration: 1
