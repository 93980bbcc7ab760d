name: puma560
description: >-
  Unimation PUMA 560 (standard DH) with the Armstrong, Khatib and Burdick
  (1986) inertial parameters as published in the Robotics Toolbox's
  mdl_puma560; motor inertia and friction are left out. Link 1 has zero mass,
  and links 1 and 3 break the inertia triangle inequality as published.
convention: standard
gravity: [0, 0, -9.81]
joints:
  - name: waist
    type: revolute
    a: 0
    alpha: pi/2
    d: 0
    theta: 0
    limits: {lower: -2.792527, upper: 2.792527}
    link:
      mass: 0
      com: [0, 0, 0]
      inertia: [0, 0.35, 0, 0, 0, 0]
      known_violations: [triangle_inequality]   # as published; kept for comparison
  - name: shoulder
    type: revolute
    a: 0.4318
    alpha: 0
    d: 0
    theta: 0
    limits: {lower: -0.785398, upper: 3.926991}
    link:
      mass: 17.4
      com: [-0.3638, 0.006, 0.2275]
      inertia: [0.13, 0.524, 0.539, 0, 0, 0]
  - name: elbow
    type: revolute
    a: 0.0203
    alpha: -pi/2
    d: 0.15005
    theta: 0
    limits: {lower: -3.926991, upper: 0.785398}
    link:
      mass: 4.8
      com: [-0.0203, -0.0141, 0.070]
      inertia: [0.066, 0.086, 0.0125, 0, 0, 0]
      known_violations: [triangle_inequality]   # as published; kept for comparison
  - name: wrist_roll
    type: revolute
    a: 0
    alpha: pi/2
    d: 0.4318
    theta: 0
    limits: {lower: -1.919862, upper: 2.967060}
    link:
      mass: 0.82
      com: [0, 0.019, 0]
      inertia: [1.8e-3, 1.3e-3, 1.8e-3, 0, 0, 0]
  - name: wrist_bend
    type: revolute
    a: 0
    alpha: -pi/2
    d: 0
    theta: 0
    limits: {lower: -1.745329, upper: 1.745329}
    link:
      mass: 0.34
      com: [0, 0, 0]
      inertia: [0.3e-3, 0.4e-3, 0.3e-3, 0, 0, 0]
  - name: wrist_swivel
    type: revolute
    a: 0
    alpha: 0
    d: 0
    theta: 0
    limits: {lower: -4.642576, upper: 4.642576}
    link:
      mass: 0.09
      com: [0, 0, 0.032]
      inertia: [0.15e-3, 0.15e-3, 0.04e-3, 0, 0, 0]
