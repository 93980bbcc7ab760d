name: bad_armature
urdf: ../urdf/tree.urdf
tip: tool
joints:
  elbow: {armature: -0.1}
