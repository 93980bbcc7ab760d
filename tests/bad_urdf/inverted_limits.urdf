<?xml version="1.0"?>
<robot name="bad">
  <link name="base"/>
  <link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="tip"/><limit lower="1" upper="-1" effort="1" velocity="1"/></joint>
</robot>
