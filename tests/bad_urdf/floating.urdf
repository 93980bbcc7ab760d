<?xml version="1.0"?>
<robot name="bad">
  <link name="world"/>
  <link name="base"/>
  <link name="tip"/>
  <joint name="float" type="floating"><parent link="world"/><child link="base"/></joint>
  <joint name="j1" type="revolute"><parent link="base"/><child link="tip"/></joint>
</robot>
