<?xml version="1.0"?>
<robot name="bad">
  <link name="base"/>
  <link name="tip"><inertial><mass value="-1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="tip"/></joint>
</robot>
