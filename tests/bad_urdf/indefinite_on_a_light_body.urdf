<?xml version="1.0"?>
<!-- The same antenna inertia (eigenvalue -3.5e-8) fixed to a body that has
     no inertia of its own: merged, the body is not positive semi-definite,
     so the link's inertia is refused. -->
<robot name="light">
  <link name="base"/>
  <joint name="j1" type="revolute">
    <axis xyz="0 0 1"/>
    <parent link="base"/>
    <child link="arm"/>
  </joint>
  <link name="arm"><inertial><mass value="0.5"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
  <joint name="fix" type="fixed">
    <parent link="arm"/>
    <child link="tip"/>
  </joint>
  <link name="tip">
    <inertial>
      <mass value="0.000001"/>
      <inertia ixx="0.00000002371" ixy="0.00000006119" ixz="0.00000001179"
               iyy="0.00000002833" iyz="0.00000000774" izz="0.00000003849"/>
    </inertial>
  </link>
</robot>
