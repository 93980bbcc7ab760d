<?xml version="1.0"?>
<robot name="bad">
  <link name="base"/>
  <link name="tip"><inertial><mass value="1e400"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="tip"/></joint>
</robot>
