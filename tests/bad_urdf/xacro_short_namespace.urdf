<?xml version="1.0"?>
<robot name="bad">
  <xacro:macro name="arm" xmlns:xacro="http://ros.org/wiki/xacro"/>
  <link name="base"/>
</robot>
