name: missing_urdf
urdf: no_such.urdf
tip: tool
