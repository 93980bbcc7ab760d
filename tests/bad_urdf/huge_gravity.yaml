name: huge_gravity
urdf: ../urdf/tree.urdf
tip: tool
gravity: [1e160, 0, 0]
