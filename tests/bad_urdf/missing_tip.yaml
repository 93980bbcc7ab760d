name: no_tip
urdf: ../urdf/tree.urdf
