robot: panda
controller: {law: task_motion, task: [x, yaw], kp: 1, kd: 1}
initial: {q: [0, -0.3, 0, -2, 0, 1.8, 0.8]}
reference: {task: [0.3]}
duration: 1
