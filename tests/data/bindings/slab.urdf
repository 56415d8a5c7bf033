<?xml version="1.0"?>
<!-- A 2 kg slab 0.2 x 0.1 x 0.02 m, its link origin at the centre of its
     underside (the sole frame of slab_incline.yaml). -->
<robot name="slab">
  <link name="slab">
    <inertial>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.0017333" ixy="0" ixz="0" iyy="0.0067333" iyz="0" izz="0.0083333"/>
    </inertial>
  </link>
</robot>
