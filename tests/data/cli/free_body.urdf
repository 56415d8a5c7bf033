<?xml version="1.0"?>
<!-- One rigid body for the floating-base CLI tests: mass 2 kg, its CoM off the
     link origin at (0.1, -0.05, 0.2) and its principal axes turned by
     rpy = (0.3, -0.2, 0.5) from the link axes, principal moments
     (0.1, 0.15, 0.2) kg m^2. -->
<robot name="free_body">
  <link name="body">
    <inertial>
      <origin xyz="0.1 -0.05 0.2" rpy="0.3 -0.2 0.5"/>
      <mass value="2"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.15" iyz="0" izz="0.2"/>
    </inertial>
  </link>
</robot>
