<?xml version="1.0"?>
<robot name="bad">
  <link name="base"/>
  <link name="tip"/>
  <joint name="p1" type="planar"><parent link="base"/><child link="tip"/></joint>
</robot>
