name: twice
urdf: ../urdf/tree.urdf
tip: tool
joints:
  elbow: {armature: 0.1}
  elbow: {armature: 0.2}
