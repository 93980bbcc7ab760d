name: planar_2r
description: >-
  Planar two-link arm in the x-y plane (standard DH), uniform links with the
  centre of mass at the middle; gravity along -y. The textbook example of
  Spong, Hutchinson and Vidyasagar, chapter 7.
convention: standard
gravity: [0, -9.81, 0]
parameters:
  l1: 1.0
  l2: 0.8
  m1: 2.0
  m2: 1.5
joints:
  - name: shoulder
    type: revolute
    a: l1
    alpha: 0
    d: 0
    theta: 0
    link:
      mass: m1
      com: [-l1/2, 0, 0]
      inertia: [0.001, m1*l1*l1/12, m1*l1*l1/12, 0, 0, 0]
  - name: elbow
    type: revolute
    a: l2
    alpha: 0
    d: 0
    theta: 0
    link:
      mass: m2
      com: [-l2/2, 0, 0]
      inertia: [0.001, m2*l2*l2/12, m2*l2*l2/12, 0, 0, 0]
