<?xml version="1.0"?>
<!-- Test fixture: pendulum_foot.urdf with effort="0" on the knee (tests/data/sim/bad_effort_zero.yaml). -->
<!--
  pendulum_foot: a double inverted pendulum standing on a foot, after the
  sagittal model of Kajita et al. (Fig. 8). Written for Fulcrum; it is the
  robot `fulcrum demo` loads.

  Kinematics (all frames share their axes at q = 0: x forward, y left, z up)
    foot   fixed root. Its frame is at the centre of the sole, on the ground.
           A box 0.10 (x) x 0.05 (y) x 0.02 (z) m; its centre is 0.01 m above
           the sole.
    ankle  revolute pitch joint (axis y) between foot and lower, on top of the
           foot: origin (0, 0, 0.02) in the foot frame.
    lower  lower link, 0.10 m long along z, square section 0.03 x 0.03 m.
    knee   revolute pitch joint (axis y) between lower and upper, at the top of
           the lower link: origin (0, 0, 0.10) in the lower frame. (The paper
           calls this upper joint the hip; "knee" here.)
    upper  upper link, 0.40 m long along z, square section 0.05 x 0.05 m.
    top    massless frame at the tip of the upper link, welded by the fixed
           joint upper_tip at (0, 0, 0.40). Height at q = 0: 0.02 + 0.10 + 0.40
           = 0.52 m.

  Dynamics: every link is a uniform solid box of mass m and edges a (x), b (y),
  c (z), with its centre of mass at the box centre and principal axes along
  the link axes. For such a box (about its centre)
      Ixx = m (b^2 + c^2) / 12,  Iyy = m (a^2 + c^2) / 12,  Izz = m (a^2 + b^2) / 12.
    foot   m = 0.3 kg, a = 0.10, b = 0.05, c = 0.02, centre (0, 0, 0.01)
           Ixx = 0.025 (0.0025 + 0.0004) = 7.25e-5
           Iyy = 0.025 (0.0100 + 0.0004) = 2.60e-4
           Izz = 0.025 (0.0100 + 0.0025) = 3.125e-4        [kg m^2]
    lower  m = 0.5 kg, a = b = 0.03, c = 0.10, centre (0, 0, 0.05)
           Ixx = Iyy = (0.5 / 12) (0.0009 + 0.0100) = 4.5416666666666667e-4
           Izz       = (0.5 / 12) (0.0009 + 0.0009) = 7.5e-5
    upper  m = 2.0 kg, a = b = 0.05, c = 0.40, centre (0, 0, 0.20)
           Ixx = Iyy = (2.0 / 12) (0.0025 + 0.1600) = 2.7083333333333333e-2
           Izz       = (2.0 / 12) (0.0025 + 0.0025) = 8.3333333333333333e-4
  Total mass 2.8 kg. Each box's moments satisfy the triangle inequality.

  Limits: ankle +-0.8 rad, knee +-2.0 rad; 20 N m and 6 rad/s for both. The
  largest gravity torque about the ankle (both links horizontal) is
  (0.5 * 0.05 + 2.0 * 0.30) * 9.81 = 6.13 N m, so 20 N m leaves room to
  accelerate. Motor armature cannot be written in URDF and is left out.
-->
<robot name="pendulum_foot">
  <link name="foot">
    <inertial>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="7.25e-5" ixy="0" ixz="0" iyy="2.6e-4" iyz="0" izz="3.125e-4"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <geometry><box size="0.1 0.05 0.02"/></geometry>
    </visual>
  </link>

  <joint name="ankle" type="revolute">
    <parent link="foot"/>
    <child link="lower"/>
    <origin xyz="0 0 0.02" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.8" upper="0.8" effort="20" velocity="6"/>
  </joint>

  <link name="lower">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="4.5416666666666667e-4" ixy="0" ixz="0" iyy="4.5416666666666667e-4" iyz="0" izz="7.5e-5"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><box size="0.03 0.03 0.1"/></geometry>
    </visual>
  </link>

  <joint name="knee" type="revolute">
    <parent link="lower"/>
    <child link="upper"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="0" velocity="6"/>
  </joint>

  <link name="upper">
    <inertial>
      <origin xyz="0 0 0.2" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="2.7083333333333333e-2" ixy="0" ixz="0" iyy="2.7083333333333333e-2" iyz="0" izz="8.3333333333333333e-4"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.2" rpy="0 0 0"/>
      <geometry><box size="0.05 0.05 0.4"/></geometry>
    </visual>
  </link>

  <joint name="upper_tip" type="fixed">
    <parent link="upper"/>
    <child link="top"/>
    <origin xyz="0 0 0.4" rpy="0 0 0"/>
  </joint>

  <link name="top"/>
</robot>
