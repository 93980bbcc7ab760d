name: ur5
description: >-
  Universal Robots UR5 (standard DH, the manufacturer's table), link masses
  and centres of mass as in Kufieta (2014); the inertias are those of solid
  cylinders of the links' size, illustrative rather than identified.
  Joint friction is zero here, so the passive-joint scenarios of
  scenarios/arms show what the coupling allows and nothing else;
  examples/user-crate/robots/ur5.yaml has the same arm with friction,
  which ur5_friction_*.yaml drive with the friction compensation at rest.
convention: standard
gravity: [0, 0, -9.81]
joints:
  - name: shoulder_pan
    type: revolute
    a: 0
    alpha: pi/2
    d: 0.089159
    theta: 0
    limits: {lower: -2*pi, upper: 2*pi, velocity: 3.15, effort: 150}
    armature: 0.05
    friction: {viscous: 0, coulomb: 0}
    link: {mass: 3.7, com: [0, -0.02561, 0.00193], inertia: [0.0103, 0.0103, 0.0067, 0, 0, 0]}
  - name: shoulder_lift
    type: revolute
    a: -0.425
    alpha: 0
    d: 0
    theta: 0
    limits: {lower: -2*pi, upper: 2*pi, velocity: 3.15, effort: 150}
    armature: 0.05
    friction: {viscous: 0, coulomb: 0}
    link: {mass: 8.393, com: [0.2125, 0, 0.11336], inertia: [0.0151, 0.1338, 0.1338, 0, 0, 0]}
  - name: elbow
    type: revolute
    a: -0.39225
    alpha: 0
    d: 0
    theta: 0
    limits: {lower: -pi, upper: pi, velocity: 3.15, effort: 150}
    armature: 0.05
    friction: {viscous: 0, coulomb: 0}
    link: {mass: 2.275, com: [0.15, 0, 0.0265], inertia: [0.0041, 0.0312, 0.0312, 0, 0, 0]}
  - name: wrist_1
    type: revolute
    a: 0
    alpha: pi/2
    d: 0.10915
    theta: 0
    limits: {lower: -2*pi, upper: 2*pi, velocity: 3.2, effort: 28}
    armature: 0.01
    friction: {viscous: 0, coulomb: 0}
    link: {mass: 1.219, com: [0, -0.0018, 0.01634], inertia: [0.0022, 0.0022, 0.0019, 0, 0, 0]}
  - name: wrist_2
    type: revolute
    a: 0
    alpha: -pi/2
    d: 0.09465
    theta: 0
    limits: {lower: -2*pi, upper: 2*pi, velocity: 3.2, effort: 28}
    armature: 0.01
    friction: {viscous: 0, coulomb: 0}
    link: {mass: 1.219, com: [0, 0.0018, 0.01634], inertia: [0.0022, 0.0022, 0.0019, 0, 0, 0]}
  - name: wrist_3
    type: revolute
    a: 0
    alpha: 0
    d: 0.0823
    theta: 0
    limits: {lower: -2*pi, upper: 2*pi, velocity: 3.2, effort: 28}
    armature: 0.01
    friction: {viscous: 0, coulomb: 0}
    link: {mass: 0.1879, com: [0, 0, -0.001159], inertia: [0.0001, 0.0001, 0.0001, 0, 0, 0]}
