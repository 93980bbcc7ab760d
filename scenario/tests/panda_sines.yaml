description: The Panda tracking a sine on every joint, for identification from its series.
robot: panda
controller:
  law: joint_motion
  kp: 400
  kd: 40
initial:
  q: [0.000000, -0.060287, 0.673177, -1.401503, 0.454649, 2.039389, 0.856448]
  qd: [0.900000, 0.570429, 0.734811, 0.089129, -0.540991, -0.993418, -1.465189]
reference:
  joints:
    - {amplitude: 1.0, omega: 0.9, offset: 0.0, phase: 0.0}
    - {amplitude: 0.5, omega: 1.3, offset: -0.3, phase: 0.5}
    - {amplitude: 0.8, omega: 1.7, offset: 0.0, phase: 1.0}
    - {amplitude: 0.6, omega: 2.1, offset: -2.0, phase: 1.5}
    - {amplitude: 0.5, omega: 2.6, offset: 0.0, phase: 2.0}
    - {amplitude: 0.4, omega: 3.1, offset: 1.8, phase: 2.5}
    - {amplitude: 0.4, omega: 3.7, offset: 0.8, phase: 3.0}
duration: 60
output_dt: 0.005
noise:
  encoder: 1e-5
  filter_wn: 150
  seed: 1
