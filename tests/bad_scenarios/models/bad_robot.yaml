name: phantom_omni
description: >-
  PHANTOM Omni haptic arm, first three (actuated) joints; Table 3.1 of the
  thesis (modified DH, l1 = l2 = 0.132 m). The thesis prints no masses: the
  masses here are estimates (spec section 7.2 placeholders m2 = m3 = 0.05 kg,
  Izz1 = 1.6e-5 kg m^2), links 2 and 3 are thin rods with their centre of mass
  at the midpoint and Iyy = Izz = m l^2 / 12 about it.
convention: modified
gravity: [0, 0, -9.81]
parameters:
  l1: 0.132
  l2: 0.132
  m1: 0.035
  m2: 0.05
  m3: 0.05
joints:
  - name: q1
    type: revolute
    a: 0
    alpha: 0
    d: 0
    theta: 0
    limits: {lower: -1.01, upper: 0.954}
    link:
      mass: m1
      com: [0, 0, 0]
      inertia: [1.6e-5, 1.6e-5, 1.6e-5, 0, 0, 0]
  - name: q2
    type: revolute
    a: 0
    alpha: -pi/2
    d: 0
    theta: 0
    limits: {lower: -1.79, upper: -0.033}
    link:
      mass: m2
      com: [l1/2, 0, 0]
      inertia: [0, m2*l1*l1/12, m2*l1*l1/12, 0, 0, 0]
  - name: q3
    type: revolute
    a: l1
    alpha: 0
    d: 0
    theta: 0
    link:
      mass: -m3
      com: [l2/2, 0, 0]
      inertia: [0, m3*l2*l2/12, m3*l2*l2/12, 0, 0, 0]
tool:
  a: l2
  alpha: 0
  d: 0
  theta: 0
