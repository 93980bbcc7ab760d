name: bad_override
urdf: ../urdf/tree.urdf
tip: tool
joints:
  wrist: {armature: 0.1}
