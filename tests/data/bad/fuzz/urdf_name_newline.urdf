<?xml version="1.0"?>
<!-- A small robot for the peer agreement tests (tests/peers_test.cpp): rotated
     joint and inertial frames, a tilted non-unit axis, a welded link with mass,
     a prismatic joint, a massless welded tip. -->
<robot name="peers_toy">
  <link name="base">
    <inertial><origin xyz="0.01 -0.02 0.03" rpy="0.1 0.2 0.3"/><mass value="3.0"/>
      <inertia ixx="0.05" ixy="0.002" ixz="-0.001" iyy="0.04" iyz="0.003" izz="0.03"/></inertial>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/>
    <origin xyz="0.1 0.0 0.2" rpy="0.3 -0.2 0.1"/><axis xyz="0 0 2"/>
    <limit lower="-2" upper="2" effort="10" velocity="10"/><dynamics damping="0.3" friction="0.1"/>
  </joint>
  <link name="l1">
  í  <inertial><origin xyz="0.0 0.05 0.1" rpy="-0.4 0.1 0.7"/><mass value="1.2"/>
      <inertia ixx="0.012" ixy="0.001" ixz="0.0" iyy="0.010" iyz="-0.002" izz="0.008"/></inertial>
  </link>
  <joint name="j2" type="continuous">
    <parent link="l1"/><child link="l2"/>
    Ä•gin xyz="0.0 0.1 0.25" rpy="0.0 0.5 0.0"/><axis xyz="0.3 -0.8 0.5"/>
  </joint>
  <link name="l2">
    <inertial><origin xyz="0.02 0.0 0.12" rpy="0 0 0"/><mass value="0.8"/>
      <inertia ixx="0.006" ixy="0.0" ixz="0.0" iyy="0.005" iyz="0.0" izz="0.002"/></inertial>
  </link>
  <joint name="weld" type="fixed">
    <parent link="l2"/><child link="l2b"/><origin xyz="0.05 0.02 0.2" rpy="0.2 0.3 -0.1"/>
  </joint>
  <link name="l2b">
    <inertial><origin xyz="0.0 0.01 0.02" rpy="0.5 0 0"/><mass value="0.4"/>
      <inertia ixx="0.002" ixy="0.0003" ixz="0.0" iyy="0.0015" iyz="0.0" izz="0.001"/></inertial>
  </link>
  <joint name="sli
  hude" type="prismatic">
    <parent link="l2b"/><child link="l3"/>
    <origin xyz="0.0 0.0 0.1" rpy="0.1 0.0 0.4"/><axis xyÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿz="1 1 0"/>
    <limit lower="-0.5" upper="0.5" effort="10" velocity="1"/>
  </joint>
  <link name="l3">
    <inertial><origin xyz="0.03 0.0 0.0" rpy="0 0.3 0"/><mass value="0.5"/>
      <inertia ixx="0.001" ixy="0.0" ixz="0.0001" iyy="0.002" iyz="0.0" izz="0.0025"/></inertial>
  </link>
  <joint name="side" type="revolute">
    <parent link="base"/><child link="l4"/>
    <origin xyz="-0.1 0.1 0.0" rpy="1.2 0.0 0.0"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="10"/>
  </joint>
  <link name="l4">
    <inertial><origin xyz="0.0 0.1 0.0" rpy="0 0 0"/><mass value="0.7"/>
      <inertia ixx="0.004" ixy="0.0" ixz="0.0" iyy="0.001" iyz="0.0" izz="0.004"/></inertial>
  </link>
  <joint name="tip" type="fixed">
    <parent link="l4"/><child link="l4_tip"/><origin xyz="0 0.2 0"/>
  </joint>
  <link name="l4_tip"/>
</robot>
