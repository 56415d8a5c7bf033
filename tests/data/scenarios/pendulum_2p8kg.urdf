<?xml version="1.0"?>
<!--
  TEST FIXTURE: a frozen copy of robots/models/paper_pendulum.urdf in its
  2.8 kg version, so that the scenario tests' known answers (masses, CoG
  height, gains) do not change when the bundled model is retuned.

  paper_pendulum: the double inverted pendulum with a foot of Kajita et al.,
  Fig. 8: an upper link (0.4 m) and a lower link (0.1 m) on a small foot
  (0.1 m) that stands on the ground through springs and dampers; the relative
  angle between the upper and the lower link is driven by a geared servo. The
  lower link is rigid with the foot, so the robot has two degrees of freedom in
  the sagittal plane besides the foot's contact: the foot-and-lower-link body
  tipping on its sole, and the servo joint `hip`. Written for Fulcrum; the
  paper's pendulum scenarios (scenarios/) load it with a floating base.

  Kinematics (all frames share their axes at q = 0: x forward, y left, z up)
    foot   root link. Its frame is at the centre of the sole, on the ground.
           A plate 0.10 (x) x 0.05 (y) x 0.02 (z) m; its centre 0.01 m above
           the sole.
    sole   massless frame at the centre of the sole (the contact rectangle is
           0.10 x 0.05 m in this frame), welded to the foot.
    ft     massless frame of the 6-axis force/torque sensor between the foot
           plate and the lower link: (0, 0, 0.02) in the foot frame.
    lower  lower link, welded on top of the foot plate at (0, 0, 0.02); 0.10 m
           long along z, square section 0.03 x 0.03 m.
    hip    revolute pitch joint (axis y) between lower and upper, at the top of
           the lower link: (0, 0, 0.12) in the foot frame. The servo.
    upper  upper link, 0.40 m long along z, square section 0.05 x 0.05 m.
    top    massless frame at the tip of the upper link (0, 0, 0.40) in upper:
           0.52 m above the sole at q = 0.

  Dynamics: every link is a uniform solid box of mass m and edges a (x), b (y),
  c (z), centre of mass at the box centre, principal axes along the link axes:
      Ixx = m (b^2 + c^2) / 12,  Iyy = m (a^2 + c^2) / 12,  Izz = m (a^2 + b^2) / 12.
    foot   m = 0.3 kg, a = 0.10, b = 0.05, c = 0.02, centre (0, 0, 0.01)
           Ixx = 7.25e-5, Iyy = 2.60e-4, Izz = 3.125e-4         [kg m^2]
    lower  m = 0.5 kg, a = b = 0.03, c = 0.10, centre (0, 0, 0.05) in lower
           Ixx = Iyy = 4.5416666666666667e-4, Izz = 7.5e-5
    upper  m = 2.0 kg, a = b = 0.05, c = 0.40, centre (0, 0, 0.20) in upper
           Ixx = Iyy = 2.7083333333333333e-2, Izz = 8.3333333333333333e-4
  Total mass 2.8 kg; centre of gravity at q = 0 at height
  (0.3 * 0.01 + 0.5 * 0.07 + 2.0 * 0.32) / 2.8 = 0.24214285714285714 m.

  Limits: hip +-1.5 rad, 20 N m, 6 rad/s. The geared servo's reflected rotor
  inertia cannot be written in URDF: the scenarios give it to the actuator
  (docs/robots.md).
-->
<robot name="paper_pendulum">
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

  <joint name="foot_sole" type="fixed">
    <parent link="foot"/>
    <child link="sole"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="sole"/>

  <joint name="foot_ft" type="fixed">
    <parent link="foot"/>
    <child link="ft"/>
    <origin xyz="0 0 0.02" rpy="0 0 0"/>
  </joint>
  <link name="ft"/>

  <joint name="foot_lower" type="fixed">
    <parent link="foot"/>
    <child link="lower"/>
    <origin xyz="0 0 0.02" rpy="0 0 0"/>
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

  <joint name="hip" type="revolute">
    <parent link="lower"/>
    <child link="upper"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="20" velocity="6"/>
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

  <joint name="upper_top" type="fixed">
    <parent link="upper"/>
    <child link="top"/>
    <origin xyz="0 0 0.4" rpy="0 0 0"/>
  </joint>
  <link name="top"/>
</robot>
