<?xml version="1.0"?>
<!-- A 1 kg solid ball of radius 5 cm (I = 2/5 m r^2) with its collision
     sphere: the collision tests (tests/python/test_simulation.py, c_api). -->
<robot name="ball">
  <link name="ball">
    <inertial>
      <mass value="1.0"/>
      <inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <geometry><sphere radius="0.05"/></geometry>
    </collision>
  </link>
</robot>
