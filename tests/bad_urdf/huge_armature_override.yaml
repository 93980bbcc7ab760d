name: huge_armature
urdf: ../urdf/tree.urdf
tip: tool
joints:
  elbow: {armature: 1e300}
