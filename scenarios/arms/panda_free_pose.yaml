description: >-
  Panda in free space: the tool's whole pose (three positions, three
  rotations) to a target 0.19 m away, levelled and turned about the
  vertical; the seventh joint's freedom held by a posture in the null space
  of the task (the start), so the elbow does not wander.
robot: panda
controller:
  law: task_motion
  task: [x, y, z, rx, ry, rz]
  kp: 49
  kd: 14
  posture: {q: start, kp: 16, kd: 8}
initial: {q: [0, -0.3, 0, -2, 0, 1.8, 0.8]}
reference:
  task: [0.45, 0.15, 0.48]
  orientation: {rpy: [pi, 0, 0]}   # the tool's axis straight down (URDF roll-pitch-yaw)
duration: 5
settle: 4
expect: {steady_error: 1e-6, steady_orientation_error: 1e-6}
