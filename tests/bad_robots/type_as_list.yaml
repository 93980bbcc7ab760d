name: arm
convention: modified
joints:
  - name: shoulder
    type: [revolute]
    a: 0
    alpha: 0
    d: 0
    theta: 0
    link: {mass: 1, com: [0, 0, 0], inertia: [0.01, 0.01, 0.01, 0, 0, 0]}
