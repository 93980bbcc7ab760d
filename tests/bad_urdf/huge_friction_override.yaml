name: huge_friction
urdf: ../urdf/tree.urdf
tip: tool
joints:
  elbow: {friction: {viscous: 1e300}}
