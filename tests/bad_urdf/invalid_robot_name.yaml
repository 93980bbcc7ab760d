name: Bad Name
urdf: ../urdf/tree.urdf
tip: tool
