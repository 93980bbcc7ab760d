description: >-
  UR5 in free space with joint 1 (the base turn) passive: the tool 0.1 m up and in, within the plane of the arm (the tool starts at (-0.626, -0.109, 0.290) m). Nothing needs the base to turn, and the other five joints reach the target with its momentum left at zero: converges.
robot: robots/ur5.yaml
passive: [1]
controller:
  law: task_motion
  task: [x, y, z]
  kp: 25
  kd: 10
  posture: {q: start, kp: 16, kd: 8}
initial: {q: [0, -1.2, 1.5, -1.9, -1.57, 0]}
reference:
  task: [-0.55, -0.109, 0.35]
duration: 6
settle: 5
expect: {steady_error: 1e-6}
