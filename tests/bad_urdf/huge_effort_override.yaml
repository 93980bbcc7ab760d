name: huge_effort
urdf: ../urdf/tree.urdf
tip: tool
joints:
  elbow: {limits: {effort: 1e300}}
