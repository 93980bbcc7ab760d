<?xml version="1.0"?>
<robot name="bad">
  <link name="base"/>
  <link name="hand"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="hand"/></joint>
</robot>
