robot: planar_2r
controller: {law: task_motion, task: [x, y, z], kp: 1, kd: 1}
initial: {q: [0.3, 0.6]}
reference: {task: [0.3, 0.1, 0]}
duration: 1
