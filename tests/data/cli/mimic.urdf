<?xml version="1.0"?>
<!-- Two fingers, the second mimicking the first: the loader keeps both as
     independent joints and warns about 'finger_right'. -->
<robot name="gripper">
  <link name="palm">
    <inertial><mass value="0.5"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>
  </link>
  <joint name="finger_left" type="prismatic">
    <parent link="palm"/><child link="left"/>
    <origin xyz="0 0.02 0.05"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.2"/>
  </joint>
  <link name="left">
    <inertial><mass value="0.05"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
  </link>
  <joint name="finger_right" type="prismatic">
    <parent link="palm"/><child link="right"/>
    <origin xyz="0 -0.02 0.05"/><axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.2"/>
    <mimic joint="finger_left" multiplier="1" offset="0"/>
  </joint>
  <link name="right">
    <inertial><mass value="0.05"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
  </link>
</robot>
