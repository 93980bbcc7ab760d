name: arm
convention: modified
gravity: [0, 0, -9.81]
joints:
  - name: shoulder
    type: revolute
    a: 0
    alpha: 0
    d: 0
    theta: 0
    link:
      mass: 1.0
      com: [0, 0, 0.1]
      inertia: [0.01, 0.01, 0.01, 0, 0, 0]
  - name: elbow
    type: revolute
    a: 0.3
    a: 0.4
    alpha: -pi/2
    d: 0
    theta: 0
    limits: {lower: -1, upper: 1}
    link:
      mass: 0.5
      com: [0.1, 0, 0]
      inertia: [0.001, 0.002, 0.002, 0, 0, 0]
