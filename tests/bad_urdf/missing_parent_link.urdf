<?xml version="1.0"?>
<robot name="bad">
  <link name="base"/>
  <joint name="j1" type="revolute"><parent link="ghost"/><child link="tip"/><axis xyz="0 0 1"/></joint>
  <link name="tip"/>
</robot>
