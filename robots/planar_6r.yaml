name: planar_6r
description: >-
  Planar 6R chain (modified DH, six parallel revolute axes along z), the
  benchmark of customized Newton-Euler generators (Khalil and Dombre's
  SYMORO+ reports 160 additions and 186 multiplications for its inverse
  dynamics with full inertia tensors). Every link has a full non-diagonal
  inertia tensor and an off-axis centre of mass; gravity lies in the plane.
convention: modified
gravity: [0, -9.81, 0]
joints:
  - name: j1
    type: revolute
    a: 0
    alpha: 0
    d: 0
    theta: 0
    link:
      mass: 3.0
      com: [0.18, 0.01, 0.005]
      inertia: [0.012, 0.04, 0.046, 0.0006, 0.00048, -0.00036]
  - name: j2
    type: revolute
    a: 0.4
    alpha: 0
    d: 0
    theta: 0
    link:
      mass: 2.6
      com: [0.1575, -0.02, 0.01]
      inertia: [0.007962, 0.02654, 0.03052, -0.0003981, 0.0003185, -0.0002389]
  - name: j3
    type: revolute
    a: 0.35
    alpha: 0
    d: 0
    theta: 0
    link:
      mass: 2.2
      com: [0.135, 0.03, 0.015]
      inertia: [0.00495, 0.0165, 0.01897, 0.0002475, 0.000198, -0.0001485]
  - name: j4
    type: revolute
    a: 0.3
    alpha: 0
    d: 0
    theta: 0
    link:
      mass: 1.8
      com: [0.1125, -0.04, 0.02]
      inertia: [0.002812, 0.009375, 0.01078, -0.0001406, 0.0001125, -8.437e-05]
  - name: j5
    type: revolute
    a: 0.25
    alpha: 0
    d: 0
    theta: 0
    link:
      mass: 1.4
      com: [0.09, 0.05, 0.025]
      inertia: [0.0014, 0.004667, 0.005367, 7e-05, 5.6e-05, -4.2e-05]
  - name: j6
    type: revolute
    a: 0.2
    alpha: 0
    d: 0
    theta: 0
    link:
      mass: 1.0
      com: [0.0675, -0.06, 0.03]
      inertia: [0.0005625, 0.001875, 0.002156, -2.812e-05, 2.25e-05, -1.687e-05]
tool:
  a: 0.15
  alpha: 0
  d: 0
  theta: 0
