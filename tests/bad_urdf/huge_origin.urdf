<?xml version="1.0"?>
<robot name="bad">
  <link name="base"/>
  <link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="tip"/><origin xyz="1e160 0 0"/></joint>
</robot>
