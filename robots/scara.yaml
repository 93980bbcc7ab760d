name: scara
description: >-
  Four-axis SCARA (standard DH, Spong's table): two parallel revolute arms, a
  prismatic quill (its variable added to d) and a tool roll. Inertial values
  are representative of a 3 kg-payload SCARA; link 2 has an off-axis centre
  of mass and a non-diagonal inertia.
convention: standard
gravity: [0, 0, -9.81]
joints:
  - name: j1
    type: revolute
    a: 0.325
    alpha: 0
    d: 0.387
    theta: 0
    link:
      mass: 6.5
      com: [-0.16, 0, -0.05]
      inertia: [0.012, 0.065, 0.07, 0, 0.002, 0]
  - name: j2
    type: revolute
    a: 0.275
    alpha: pi
    d: 0
    theta: 0
    link:
      mass: 4.2
      com: [-0.13, 0.01, 0.03]
      inertia: [0.008, 0.035, 0.038, 0.0012, -0.0015, 0.0004]
  - name: quill
    type: prismatic
    a: 0
    alpha: 0
    d: 0.05
    theta: 0
    limits: {lower: 0, upper: 0.2}
    link:
      mass: 1.1
      com: [0, 0, -0.1]
      inertia: [0.004, 0.004, 0.0002, 0, 0, 0]
  - name: roll
    type: revolute
    a: 0
    alpha: 0
    d: 0.02
    theta: 0
    link:
      mass: 0.4
      com: [0, 0, 0.01]
      inertia: [0.0003, 0.0003, 0.0002, 0, 0, 0]
tool:
  a: 0
  alpha: 0
  d: 0.04
  theta: 0
