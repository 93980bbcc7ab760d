<?xml version="1.0"?>
<robot name="bad">
  <link name="base"/>
  <link name="a"/>
  <link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/></joint>
  <joint name="j2" type="revolute"><parent link="a"/><child link="tip"/><mimic joint="j1"/></joint>
</robot>
