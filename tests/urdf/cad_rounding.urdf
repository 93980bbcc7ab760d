<?xml version="1.0"?>
<!-- Placeholder links as CAD exports write them: the inertia of PAL's antenna
     link (the TIAGo's base_antenna_left_link: 1 mg, eigenvalue -3.5e-8
     kg m^2), once fixed to the base and once to the forearm, where it is
     negligible against the forearm's own inertia. -->
<robot name="cad_rounding">
  <link name="base_link">
    <inertial><mass value="10"/><inertia ixx="0.2" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.2"/></inertial>
  </link>
  <joint name="base_antenna_joint" type="fixed">
    <origin xyz="0.1 0 0.2"/>
    <parent link="base_link"/>
    <child link="base_antenna_left_link"/>
  </joint>
  <link name="base_antenna_left_link">
    <inertial>
      <mass value="0.000001"/>
      <inertia ixx="0.00000002371" ixy="0.00000006119" ixz="0.00000001179"
               iyy="0.00000002833" iyz="0.00000000774" izz="0.00000003849"/>
    </inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <origin xyz="0 0 0.3"/>
    <axis xyz="0 0 1"/>
    <parent link="base_link"/>
    <child link="upper_arm"/>
    <limit lower="-3" upper="3" effort="50" velocity="2"/>
  </joint>
  <link name="upper_arm">
    <inertial><origin xyz="0.15 0 0"/><mass value="2"/><inertia ixx="0.002" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial>
  </link>
  <joint name="elbow" type="revolute">
    <origin xyz="0.3 0 0"/>
    <axis xyz="0 1 0"/>
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <limit lower="-3" upper="3" effort="30" velocity="2"/>
  </joint>
  <link name="forearm">
    <inertial><origin xyz="0.1 0 0"/><mass value="1"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.008" iyz="0" izz="0.008"/></inertial>
  </link>
  <joint name="forearm_antenna_joint" type="fixed">
    <origin xyz="0.2 0 0.02"/>
    <parent link="forearm"/>
    <child link="forearm_antenna_link"/>
  </joint>
  <link name="forearm_antenna_link">
    <inertial>
      <mass value="0.000001"/>
      <inertia ixx="0.00000002371" ixy="0.00000006119" ixz="0.00000001179"
               iyy="0.00000002833" iyz="0.00000000774" izz="0.00000003849"/>
    </inertial>
  </link>
</robot>
