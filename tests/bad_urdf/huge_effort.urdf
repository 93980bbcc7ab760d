<?xml version="1.0" encoding="utf-8"?>
<!-- A tree that exercises every rule of the URDF front end: a world link and
     a fixed joint with rpy before the first movable joint, a continuous joint
     about an unaligned axis, a fixed joint with rpy inside the chain, a
     prismatic joint whose axis is not unit length, inertial origins with rpy,
     links without <inertial>, a second branch (a camera on a locked revolute
     joint) off the chain, a gripper beyond the tip with a mimic finger, and
     elements the dynamics ignores (visual, collision, transmission, gazebo,
     ros2_control, unknown tags). -->
<robot name="Test-Tree 3R">
  <link name="world"/>
  <joint name="world_to_base" type="fixed">
    <origin xyz="0.1 -0.2 0.3" rpy="0.1 -0.2 0.3"/>
    <parent link="world"/>
    <child link="base_link"/>
  </joint>
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.05"/>
      <mass value="5"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
    <visual><geometry><mesh filename="package://tree/meshes/base.dae"/></geometry></visual>
  </link>
  <joint name="base_sensor" type="fixed">
    <origin xyz="0 0.1 0"/>
    <parent link="base_link"/>
    <child link="sensor"/>
  </joint>
  <link name="sensor">
    <inertial><mass value="0.2"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial>
  </link>
  <joint name="shoulder" type="continuous">
    <origin xyz="0 0 0.2" rpy="0 0 0.5"/>
    <parent link="base_link"/>
    <child link="upper_arm"/>
    <axis xyz="0.3 0.4 0.8660254037844386"/>
    <dynamics damping="0.3" friction="0.1"/>
    <limit effort="50" velocity="3"/>
  </joint>
  <link name="upper_arm">
    <inertial>
      <origin xyz="0.05 0.02 0.15" rpy="0.3 0.2 -0.4"/>
      <mass value="2.5"/>
      <inertia ixx="0.02" ixy="0.001" ixz="-0.002" iyy="0.03" iyz="0.0015" izz="0.015"/>
    </inertial>
    <collision><geometry><cylinder radius="0.05" length="0.3"/></geometry></collision>
  </link>
  <joint name="camera_tilt" type="revolute">
    <origin xyz="0.05 0 0.1" rpy="0 1.5707963267948966 0"/>
    <parent link="upper_arm"/>
    <child link="camera"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="camera">
    <inertial>
      <origin xyz="0.02 0 0.01"/>
      <mass value="0.4"/>
      <inertia ixx="2e-4" ixy="0" ixz="0" iyy="3e-4" iyz="0" izz="2e-4"/>
    </inertial>
  </link>
  <joint name="elbow" type="revolute">
    <origin xyz="0.02 -0.03 0.3" rpy="-1.5707963267948966 0 0.2"/>
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" effort="1e300" velocity="3"/>
  </joint>
  <link name="forearm">
    <inertial>
      <origin xyz="0.1 0 0.01" rpy="0 0.5 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.004" ixy="0" ixz="0.0005" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="forearm_bend" type="fixed">
    <origin xyz="0.25 0 0" rpy="0.4 0 -0.7"/>
    <parent link="forearm"/>
    <child link="forearm_end"/>
  </joint>
  <link name="forearm_end">
    <inertial>
      <origin xyz="0.01 0.02 0"/>
      <mass value="0.3"/>
      <inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/>
    </inertial>
  </link>
  <joint name="slide" type="prismatic">
    <origin xyz="0.05 0 0" rpy="0 0 0"/>
    <parent link="forearm_end"/>
    <child link="carriage"/>
    <axis xyz="1 1 0"/>
    <limit lower="-0.1" upper="0.2" effort="100" velocity="0.5"/>
    <dynamics damping="2"/>
  </joint>
  <link name="carriage">
    <inertial>
      <origin xyz="0 0 0.02" rpy="0.1 0.1 0.1"/>
      <mass value="0.8"/>
      <inertia ixx="1e-3" ixy="1e-4" ixz="0" iyy="2e-3" iyz="0" izz="1.5e-3"/>
    </inertial>
  </link>
  <joint name="tool_joint" type="fixed">
    <origin xyz="0 0.01 0.08" rpy="0 0 1.5707963267948966"/>
    <parent link="carriage"/>
    <child link="tool"/>
  </joint>
  <link name="tool"/>
  <joint name="finger_left" type="prismatic">
    <origin xyz="0 0.02 0.03"/>
    <parent link="tool"/>
    <child link="left_finger"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.2"/>
  </joint>
  <link name="left_finger">
    <inertial><origin xyz="0 0 0.02"/><mass value="0.05"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
  </link>
  <joint name="finger_right" type="prismatic">
    <origin xyz="0 -0.02 0.03"/>
    <parent link="tool"/>
    <child link="right_finger"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.2"/>
    <mimic joint="finger_left"/>
  </joint>
  <link name="right_finger">
    <inertial><origin xyz="0 0 0.02"/><mass value="0.05"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
  </link>
  <transmission name="elbow_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="elbow"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="elbow_motor"><mechanicalReduction>50</mechanicalReduction></actuator>
  </transmission>
  <gazebo reference="forearm"><material>Gazebo/Orange</material></gazebo>
  <ros2_control name="tree" type="system">
    <joint name="shoulder"><command_interface name="effort"/></joint>
  </ros2_control>
  <unknown_tag answer="42"/>
</robot>
