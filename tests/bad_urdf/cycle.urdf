<?xml version="1.0"?>
<robot name="bad">
  <link name="base"/>
  <link name="a"/><link name="tip"/>
  <joint name="j0" type="revolute"><parent link="base"/><child link="tip"/></joint>
  <joint name="j1" type="revolute"><parent link="a"/><child link="a"/></joint>
</robot>
