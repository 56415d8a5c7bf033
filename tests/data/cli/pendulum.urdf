<?xml version="1.0"?>
<!-- A single pendulum for the CLI tests: a massless support, a revolute joint
     about y at height 1 m, and an arm whose mass (1.5 kg) sits 0.8 m below the
     pivot, with a small inertia about its own CoM (Iyy = 2e-4 kg m^2).
     Hanging straight down at q = 0.
       M = m l^2 + Iyy = 1.5 * 0.64 + 2e-4 = 0.9602
       bias = m g l sin q          (gravity 9.81 along -z) -->
<robot name="single_pendulum">
  <link name="support"/>
  <joint name="hinge" type="revolute">
    <parent link="support"/>
    <child link="arm"/>
    <origin xyz="0 0 1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="50" velocity="10"/>
  </joint>
  <link name="arm">
    <inertial>
      <origin xyz="0 0 -0.8" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="1.5e-4" ixy="0" ixz="0" iyy="2e-4" iyz="0" izz="1e-4"/>
    </inertial>
  </link>
  <joint name="arm_to_bob" type="fixed">
    <parent link="arm"/>
    <child link="bob"/>
    <origin xyz="0 0 -0.8" rpy="0 0 0"/>
  </joint>
  <link name="bob"/>
</robot>
