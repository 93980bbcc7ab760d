name: panda_urdf
description: >-
  Franka Emika Panda read from its URDF (panda.urdf: the same table and
  inertial parameters as panda.yaml), with motor armature and joint friction
  added here. The actuator values are illustrative (the order of magnitude of
  a harmonic-drive arm of this size), not identified.
urdf: panda.urdf
tip: panda_link8
gravity: [0, 0, -9.81]
joints:
  panda_joint1: {armature: 0.1, friction: {viscous: 0.2, coulomb: 0.4}}
  panda_joint2: {armature: 0.1, friction: {viscous: 0.2, coulomb: 0.4}}
  panda_joint3: {armature: 0.1, friction: {viscous: 0.2, coulomb: 0.4}}
  panda_joint4: {armature: 0.1, friction: {viscous: 0.2, coulomb: 0.4, offset: -0.05}}
  panda_joint5: {armature: 0.05, friction: {viscous: 0.1, coulomb: 0.2}}
  panda_joint6: {armature: 0.05, friction: {viscous: 0.1, coulomb: 0.2}}
  panda_joint7: {armature: 0.05, friction: {viscous: 0.1, coulomb: 0.2}}
