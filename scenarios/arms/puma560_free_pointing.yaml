description: >-
  PUMA 560 (six joints) in free space: the tool's position and two of its
  rotations (about the base x and y axes, so its spin about the vertical is
  free) to a target; that one spare direction is the posture's.
robot: puma560
controller:
  law: task_motion
  task: [x, y, z, rx, ry]
  kp: 49
  kd: 14
  posture: {q: start, kp: 16, kd: 8}
initial: {q: [0, 0.5, -1.2, 0, -0.6, 0]}
reference:
  task: [0.6, -0.1, 0.45]
  orientation: {rpy: [0, 1.6, 0]}
duration: 5
settle: 4
expect: {steady_error: 1e-6, steady_orientation_error: 1e-6}
