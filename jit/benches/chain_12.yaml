name: chain_12
description: >-
  A 12-joint serial chain for the load-time benchmark: modified DH, twists
  alternating -pi/2 and pi/2, offset links with off-axis centres of mass
  and full inertias, armature and friction on every joint.
convention: modified
gravity: [0, 0, -9.81]
joints:
  - name: j1
    type: revolute
    a: 0
    alpha: 0
    d: 0.10
    theta: 0
    limits: {lower: -2.9, upper: 2.9, velocity: 2.5, effort: 80}
    armature: 0.05
    friction: {viscous: 0.1, coulomb: 0.2}
    link: {mass: 3.00, com: [0.01, -0.02, 0.04], inertia: [0.020, 0.018, 0.012, 0.001, -0.0005, 0.0008]}
  - name: j2
    type: revolute
    a: 0.06
    alpha: -pi/2
    d: 0.12
    theta: 0
    limits: {lower: -2.9, upper: 2.9, velocity: 2.5, effort: 80}
    armature: 0.05
    friction: {viscous: 0.1, coulomb: 0.2}
    link: {mass: 2.80, com: [0.01, -0.02, 0.04], inertia: [0.021, 0.018, 0.012, 0.001, -0.0005, 0.0008]}
  - name: j3
    type: revolute
    a: 0.07
    alpha: pi/2
    d: 0.14
    theta: 0
    limits: {lower: -2.9, upper: 2.9, velocity: 2.5, effort: 80}
    armature: 0.05
    friction: {viscous: 0.1, coulomb: 0.2}
    link: {mass: 2.60, com: [0.01, -0.02, 0.04], inertia: [0.022, 0.018, 0.012, 0.001, -0.0005, 0.0008]}
  - name: j4
    type: revolute
    a: 0.05
    alpha: -pi/2
    d: 0.16
    theta: 0
    limits: {lower: -2.9, upper: 2.9, velocity: 2.5, effort: 80}
    armature: 0.05
    friction: {viscous: 0.1, coulomb: 0.2}
    link: {mass: 2.40, com: [0.01, -0.02, 0.04], inertia: [0.023, 0.018, 0.012, 0.001, -0.0005, 0.0008]}
  - name: j5
    type: revolute
    a: 0.06
    alpha: pi/2
    d: 0.10
    theta: 0
    limits: {lower: -2.9, upper: 2.9, velocity: 2.5, effort: 80}
    armature: 0.05
    friction: {viscous: 0.1, coulomb: 0.2}
    link: {mass: 2.20, com: [0.01, -0.02, 0.04], inertia: [0.024, 0.018, 0.012, 0.001, -0.0005, 0.0008]}
  - name: j6
    type: revolute
    a: 0.07
    alpha: -pi/2
    d: 0.12
    theta: 0
    limits: {lower: -2.9, upper: 2.9, velocity: 2.5, effort: 80}
    armature: 0.05
    friction: {viscous: 0.1, coulomb: 0.2}
    link: {mass: 2.00, com: [0.01, -0.02, 0.04], inertia: [0.025, 0.018, 0.012, 0.001, -0.0005, 0.0008]}
  - name: j7
    type: revolute
    a: 0.05
    alpha: pi/2
    d: 0.14
    theta: 0
    limits: {lower: -2.9, upper: 2.9, velocity: 2.5, effort: 80}
    armature: 0.05
    friction: {viscous: 0.1, coulomb: 0.2}
    link: {mass: 1.80, com: [0.01, -0.02, 0.04], inertia: [0.026, 0.018, 0.012, 0.001, -0.0005, 0.0008]}
  - name: j8
    type: revolute
    a: 0.06
    alpha: -pi/2
    d: 0.16
    theta: 0
    limits: {lower: -2.9, upper: 2.9, velocity: 2.5, effort: 80}
    armature: 0.05
    friction: {viscous: 0.1, coulomb: 0.2}
    link: {mass: 1.60, com: [0.01, -0.02, 0.04], inertia: [0.027, 0.018, 0.012, 0.001, -0.0005, 0.0008]}
  - name: j9
    type: revolute
    a: 0.07
    alpha: pi/2
    d: 0.10
    theta: 0
    limits: {lower: -2.9, upper: 2.9, velocity: 2.5, effort: 80}
    armature: 0.05
    friction: {viscous: 0.1, coulomb: 0.2}
    link: {mass: 1.40, com: [0.01, -0.02, 0.04], inertia: [0.028, 0.018, 0.012, 0.001, -0.0005, 0.0008]}
  - name: j10
    type: revolute
    a: 0.05
    alpha: -pi/2
    d: 0.12
    theta: 0
    limits: {lower: -2.9, upper: 2.9, velocity: 2.5, effort: 80}
    armature: 0.05
    friction: {viscous: 0.1, coulomb: 0.2}
    link: {mass: 1.20, com: [0.01, -0.02, 0.04], inertia: [0.029, 0.018, 0.012, 0.001, -0.0005, 0.0008]}
  - name: j11
    type: revolute
    a: 0.06
    alpha: pi/2
    d: 0.14
    theta: 0
    limits: {lower: -2.9, upper: 2.9, velocity: 2.5, effort: 80}
    armature: 0.05
    friction: {viscous: 0.1, coulomb: 0.2}
    link: {mass: 1.00, com: [0.01, -0.02, 0.04], inertia: [0.030, 0.018, 0.012, 0.001, -0.0005, 0.0008]}
  - name: j12
    type: revolute
    a: 0.07
    alpha: -pi/2
    d: 0.16
    theta: 0
    limits: {lower: -2.9, upper: 2.9, velocity: 2.5, effort: 80}
    armature: 0.05
    friction: {viscous: 0.1, coulomb: 0.2}
    link: {mass: 0.80, com: [0.01, -0.02, 0.04], inertia: [0.031, 0.018, 0.012, 0.001, -0.0005, 0.0008]}
tool: {a: 0, alpha: 0, d: 0.1, theta: 0}
