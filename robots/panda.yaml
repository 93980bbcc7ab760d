name: panda
description: >-
  Franka Emika Panda, 7 joints (modified DH, Franka's published table, flange
  0.107 m past frame 7). Inertial parameters from the identification of Gaz,
  Cognetti, Oliva, Robuffo Giordano and De Luca (RA-L 2019), about the centre
  of mass in each link frame.
convention: modified
gravity: [0, 0, -9.81]
joints:
  - name: joint1
    type: revolute
    a: 0
    alpha: 0
    d: 0.333
    theta: 0
    limits: {lower: -2.8973, upper: 2.8973, velocity: 2.175, effort: 87}
    link:
      mass: 4.970684
      com: [3.875e-03, 2.081e-03, -4.762e-02]
      inertia: [7.0337e-01, 7.0661e-01, 9.1170e-03, -1.3900e-04, 6.7720e-03, 1.9169e-02]
  - name: joint2
    type: revolute
    a: 0
    alpha: -pi/2
    d: 0
    theta: 0
    limits: {lower: -1.7628, upper: 1.7628, velocity: 2.175, effort: 87}
    link:
      mass: 0.646926
      com: [-3.141e-03, -2.872e-02, 3.495e-03]
      inertia: [7.9620e-03, 2.8110e-02, 2.5995e-02, -3.9250e-03, 1.0254e-02, 7.0400e-04]
  - name: joint3
    type: revolute
    a: 0
    alpha: pi/2
    d: 0.316
    theta: 0
    limits: {lower: -2.8973, upper: 2.8973, velocity: 2.175, effort: 87}
    link:
      mass: 3.228604
      com: [2.7518e-02, 3.9252e-02, -6.6502e-02]
      inertia: [3.7242e-02, 3.6155e-02, 1.0830e-02, -4.7610e-03, -1.1396e-02, -1.2805e-02]
  - name: joint4
    type: revolute
    a: 0.0825
    alpha: pi/2
    d: 0
    theta: 0
    limits: {lower: -3.0718, upper: -0.0698, velocity: 2.175, effort: 87}
    link:
      mass: 3.587895
      com: [-5.317e-02, 1.04419e-01, 2.7454e-02]
      inertia: [2.5853e-02, 1.9552e-02, 2.8323e-02, 7.7960e-03, -1.3320e-03, 8.6410e-03]
  - name: joint5
    type: revolute
    a: -0.0825
    alpha: -pi/2
    d: 0.384
    theta: 0
    limits: {lower: -2.8973, upper: 2.8973, velocity: 2.61, effort: 12}
    link:
      mass: 1.225946
      com: [-1.1953e-02, 4.1065e-02, -3.8437e-02]
      inertia: [3.5549e-02, 2.9474e-02, 8.6270e-03, -2.1170e-03, -4.0370e-03, 2.2900e-04]
  - name: joint6
    type: revolute
    a: 0
    alpha: pi/2
    d: 0
    theta: 0
    limits: {lower: -0.0175, upper: 3.7525, velocity: 2.61, effort: 12}
    link:
      mass: 1.666555
      com: [6.0149e-02, -1.4117e-02, -1.0517e-02]
      inertia: [1.9640e-03, 4.3540e-03, 5.4330e-03, 1.0900e-04, -1.1580e-03, 3.4100e-04]
  - name: joint7
    type: revolute
    a: 0.088
    alpha: pi/2
    d: 0
    theta: 0
    limits: {lower: -2.8973, upper: 2.8973, velocity: 2.61, effort: 12}
    link:
      mass: 7.35522e-01
      com: [1.0517e-02, -4.252e-03, 6.1597e-02]
      inertia: [1.2516e-02, 1.0027e-02, 4.8150e-03, -4.2800e-04, -1.1960e-03, -7.4100e-04]
tool:
  a: 0
  alpha: 0
  d: 0.107
  theta: 0
