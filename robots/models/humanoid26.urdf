<?xml version="1.0"?>
<!--
  humanoid26: a small servo-driven humanoid like the testbed of Kajita et al.
  (540 mm tall, 8 kg, 26 revolute joints). Designed for Fulcrum; no
  meshes, every link is a box or a cylinder. Described in docs/robots.md.

  Conventions
    All frames share their axes at q = 0: x forward, y left, z up. Every joint
    axis is +x (roll), +y (pitch) or +z (yaw) in its joint frame; left and right
    joints use the same axis directions, so the right side's roll and yaw
    limits are the left side's mirrored (lower_r = -upper_l, upper_r = -lower_l)
    while pitch limits are equal on both sides. Signs at q = 0:
      pitch > 0 turns the distal link's far end backward (-x): hip pitch < 0
      is hip flexion (thigh forward), knee > 0 flexes the knee, ankle pitch < 0
      is dorsiflexion, shoulder pitch < 0 raises the arm forward, elbow < 0
      flexes the elbow, waist pitch > 0 bends the torso forward.
      roll > 0 turns the far end of a hanging link toward +y: for the left leg
      and arm that is abduction (outward), for the right side adduction.

  Kinematics at q = 0 (heights above the floor with the pelvis at z = 0.32 m)
    pelvis     root link (floating base, IMU at its origin, frame `imu`).
               Its frame is the centre of the pelvis box, 0.32 m above the floor.
    legs       hip yaw (z) at (0, +-0.045, -0.02) from the pelvis  z = 0.30
               hip roll (x) 0.02 below hip yaw                       z = 0.28
               hip pitch (y) at the hip roll axis                    z = 0.28
               knee pitch (y) 0.12 below (thigh 0.12 m)              z = 0.16
               ankle pitch (y) 0.12 below (shank 0.12 m)             z = 0.04
               ankle roll (x) at the ankle pitch axis                z = 0.04
               The ankle is pitch above roll: ankle pitch moves ankle_link,
               ankle roll moves the foot.
    feet       sole rectangle 0.10 (x) x 0.06 (y) m, centred under the ankle;
               foot box 0.10 x 0.06 x 0.02 from z = 0 to 0.02.
               l_ft / r_ft: 6-axis force/torque sensor frames, 0.02 m below
                 the ankle axes (on top of the foot plate, z = 0.02).
               l_sole / r_sole: sole centres, 0.04 m below the ankle axes
                 (z = 0, on the sole plane, z up).
    waist      waist yaw (z) 0.03 above the pelvis origin            z = 0.35
               waist pitch (y) 0.02 above waist yaw                  z = 0.37
    torso      box 0.08 x 0.12 x 0.10 above the waist pitch axis (0.37 to 0.47)
    neck       neck yaw (z) 0.10 above waist pitch                   z = 0.47
               neck pitch (y) 0.01 above neck yaw                    z = 0.48
    head       box 0.07 x 0.07 x 0.06 above neck pitch; frame head_top at its
               top, z = 0.54: the standing height, sole to top of head.
    arms       shoulder pitch (y) at (0, +-0.07, 0.08) from the torso  z = 0.45
               shoulder roll (x) 0.02 further out (y = +-0.09)
               upper arm yaw (z) 0.05 below shoulder roll
               elbow pitch (y) 0.05 below upper arm yaw
               wrist yaw (z) 0.08 below elbow pitch
               hand 0.05 long; frame l_hand_tip / r_hand_tip at its end, z = 0.22
    Joint count: 2 x 6 (legs) + 2 x 5 (arms) + 2 (waist) + 2 (neck) = 26.

  Dynamics: every link is a uniform solid, its centre of mass at the centre of
  its visual shape, principal axes along the link axes. About the centre:
    box m, edges a (x), b (y), c (z):
      Ixx = m (b^2 + c^2) / 12, Iyy = m (a^2 + c^2) / 12, Izz = m (a^2 + b^2) / 12
    cylinder m, radius r, length h along z:
      Ixx = Iyy = m (3 r^2 + h^2) / 12, Izz = m r^2 / 2
  Masses (kg): pelvis 1.10, waist 0.20, torso 1.90 (battery and computer),
  neck 0.08, head 0.56; per leg hip yaw 0.10, hip roll 0.15, thigh 0.55,
  shank 0.50, ankle 0.15, foot 0.25 (1.70); per arm shoulder 0.05,
  upper arm 0.10, elbow 0.08, forearm 0.10, hand 0.05 (0.38).
  Total 3.84 + 2 x 1.70 + 2 x 0.38 = 8.00 kg. At q = 0 the centre of mass is
  at x = 0, y = 0, 0.2904 m above the floor (directly above the sole centres'
  midpoint).

  Limits: small hobby servos, 2 to 6 N m and 6 to 8 rad/s. Ranges allow a deep
  sit (knee to 2.4 rad, hip pitch to -2.2 rad), the arms raised overhead and
  down to the floor, and a kick swing of one leg (hip pitch -2.2 to 0.6).
  Motor armature cannot be written in URDF and is left out.
-->
<robot name="humanoid26">
  <link name="pelvis">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.1"/>
      <inertia ixx="0.002025833333333" ixy="0" ixz="0" iyy="0.000815833333333" iyz="0" izz="0.002383333333333"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.08 0.14 0.05"/></geometry>
    </visual>
  </link>

  <joint name="waist_yaw" type="revolute">
    <parent link="pelvis"/>
    <child link="waist"/>
    <origin xyz="0 0 0.03" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.2" upper="1.2" effort="4" velocity="6"/>
  </joint>
  <link name="waist">
    <inertial>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="3.7916666667e-05" ixy="0" ixz="0" iyy="3.7916666667e-05" iyz="0" izz="6.25e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <geometry><cylinder radius="0.025" length="0.02"/></geometry>
    </visual>
  </link>

  <joint name="waist_pitch" type="revolute">
    <parent link="waist"/>
    <child link="torso"/>
    <origin xyz="0 0 0.02" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.5" upper="1.5" effort="6" velocity="6"/>
  </joint>
  <link name="torso">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="1.9"/>
      <inertia ixx="0.003863333333333" ixy="0" ixz="0" iyy="0.002596666666667" iyz="0" izz="0.003293333333333"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><box size="0.08 0.12 0.1"/></geometry>
    </visual>
  </link>

  <joint name="neck_yaw" type="revolute">
    <parent link="torso"/>
    <child link="neck"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="2" velocity="8"/>
  </joint>
  <link name="neck">
    <inertial>
      <origin xyz="0 0 0.005" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="2.666666667e-06" ixy="0" ixz="0" iyy="2.666666667e-06" iyz="0" izz="4e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.005" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01" length="0.01"/></geometry>
    </visual>
  </link>

  <joint name="neck_pitch" type="revolute">
    <parent link="neck"/>
    <child link="head"/>
    <origin xyz="0 0 0.01" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.8" upper="0.8" effort="2" velocity="8"/>
  </joint>
  <link name="head">
    <inertial>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <mass value="0.56"/>
      <inertia ixx="0.000396666666667" ixy="0" ixz="0" iyy="0.000396666666667" iyz="0" izz="0.000457333333333"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry><box size="0.07 0.07 0.06"/></geometry>
    </visual>
  </link>

  <joint name="head_top_joint" type="fixed">
    <parent link="head"/>
    <child link="head_top"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/>
  </joint>
  <link name="head_top"/>

  <joint name="l_shoulder_pitch" type="revolute">
    <parent link="torso"/>
    <child link="l_shoulder"/>
    <origin xyz="0 0.07 0.08" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.0" upper="1.0" effort="4" velocity="8"/>
  </joint>
  <link name="l_shoulder">
    <inertial>
      <origin xyz="0 0.01 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="5.416666667e-06" ixy="0" ixz="0" iyy="7.5e-06" iyz="0" izz="5.416666667e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0.01 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.02 0.03"/></geometry>
    </visual>
  </link>

  <joint name="l_shoulder_roll" type="revolute">
    <parent link="l_shoulder"/>
    <child link="l_upper_arm"/>
    <origin xyz="0 0.02 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.2" upper="2.5" effort="4" velocity="8"/>
  </joint>
  <link name="l_upper_arm">
    <inertial>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="2.8333333333e-05" ixy="0" ixz="0" iyy="2.8333333333e-05" iyz="0" izz="1.5e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><box size="0.03 0.03 0.05"/></geometry>
    </visual>
  </link>

  <joint name="l_upper_arm_yaw" type="revolute">
    <parent link="l_upper_arm"/>
    <child link="l_elbow"/>
    <origin xyz="0 0 -0.05" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="2" velocity="8"/>
  </joint>
  <link name="l_elbow">
    <inertial>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="2.2666666667e-05" ixy="0" ixz="0" iyy="2.2666666667e-05" iyz="0" izz="1.2e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><box size="0.03 0.03 0.05"/></geometry>
    </visual>
  </link>

  <joint name="l_elbow_pitch" type="revolute">
    <parent link="l_elbow"/>
    <child link="l_forearm"/>
    <origin xyz="0 0 -0.05" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.2" upper="0" effort="2" velocity="8"/>
  </joint>
  <link name="l_forearm">
    <inertial>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="6.0833333333e-05" ixy="0" ixz="0" iyy="6.0833333333e-05" iyz="0" izz="1.5e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <geometry><box size="0.03 0.03 0.08"/></geometry>
    </visual>
  </link>

  <joint name="l_wrist_yaw" type="revolute">
    <parent link="l_forearm"/>
    <child link="l_hand"/>
    <origin xyz="0 0 -0.08" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="2" velocity="8"/>
  </joint>
  <link name="l_hand">
    <inertial>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.7083333333e-05" ixy="0" ixz="0" iyy="1.2083333333e-05" iyz="0" izz="8.333333333e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><box size="0.02 0.04 0.05"/></geometry>
    </visual>
  </link>

  <joint name="l_hand_tip_joint" type="fixed">
    <parent link="l_hand"/>
    <child link="l_hand_tip"/>
    <origin xyz="0 0 -0.05" rpy="0 0 0"/>
  </joint>
  <link name="l_hand_tip"/>

  <joint name="r_shoulder_pitch" type="revolute">
    <parent link="torso"/>
    <child link="r_shoulder"/>
    <origin xyz="0 -0.07 0.08" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.0" upper="1.0" effort="4" velocity="8"/>
  </joint>
  <link name="r_shoulder">
    <inertial>
      <origin xyz="0 -0.01 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="5.416666667e-06" ixy="0" ixz="0" iyy="7.5e-06" iyz="0" izz="5.416666667e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.01 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.02 0.03"/></geometry>
    </visual>
  </link>

  <joint name="r_shoulder_roll" type="revolute">
    <parent link="r_shoulder"/>
    <child link="r_upper_arm"/>
    <origin xyz="0 -0.02 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.5" upper="0.2" effort="4" velocity="8"/>
  </joint>
  <link name="r_upper_arm">
    <inertial>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="2.8333333333e-05" ixy="0" ixz="0" iyy="2.8333333333e-05" iyz="0" izz="1.5e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><box size="0.03 0.03 0.05"/></geometry>
    </visual>
  </link>

  <joint name="r_upper_arm_yaw" type="revolute">
    <parent link="r_upper_arm"/>
    <child link="r_elbow"/>
    <origin xyz="0 0 -0.05" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="2" velocity="8"/>
  </joint>
  <link name="r_elbow">
    <inertial>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="2.2666666667e-05" ixy="0" ixz="0" iyy="2.2666666667e-05" iyz="0" izz="1.2e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><box size="0.03 0.03 0.05"/></geometry>
    </visual>
  </link>

  <joint name="r_elbow_pitch" type="revolute">
    <parent link="r_elbow"/>
    <child link="r_forearm"/>
    <origin xyz="0 0 -0.05" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.2" upper="0" effort="2" velocity="8"/>
  </joint>
  <link name="r_forearm">
    <inertial>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="6.0833333333e-05" ixy="0" ixz="0" iyy="6.0833333333e-05" iyz="0" izz="1.5e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <geometry><box size="0.03 0.03 0.08"/></geometry>
    </visual>
  </link>

  <joint name="r_wrist_yaw" type="revolute">
    <parent link="r_forearm"/>
    <child link="r_hand"/>
    <origin xyz="0 0 -0.08" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="2" velocity="8"/>
  </joint>
  <link name="r_hand">
    <inertial>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.7083333333e-05" ixy="0" ixz="0" iyy="1.2083333333e-05" iyz="0" izz="8.333333333e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><box size="0.02 0.04 0.05"/></geometry>
    </visual>
  </link>

  <joint name="r_hand_tip_joint" type="fixed">
    <parent link="r_hand"/>
    <child link="r_hand_tip"/>
    <origin xyz="0 0 -0.05" rpy="0 0 0"/>
  </joint>
  <link name="r_hand_tip"/>

  <joint name="imu_joint" type="fixed">
    <parent link="pelvis"/>
    <child link="imu"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="imu"/>

  <joint name="l_hip_yaw" type="revolute">
    <parent link="pelvis"/>
    <child link="l_hip_yaw_link"/>
    <origin xyz="0 0.045 -0.02" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.0" upper="1.0" effort="4" velocity="6"/>
  </joint>
  <link name="l_hip_yaw_link">
    <inertial>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="1.6666666667e-05" ixy="0" ixz="0" iyy="1.6666666667e-05" iyz="0" izz="2.6666666667e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 0.02"/></geometry>
    </visual>
  </link>

  <joint name="l_hip_roll" type="revolute">
    <parent link="l_hip_yaw_link"/>
    <child link="l_hip_roll_link"/>
    <origin xyz="0 0 -0.02" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.6" upper="1.2" effort="6" velocity="6"/>
  </joint>
  <link name="l_hip_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="3.125e-05" ixy="0" ixz="0" iyy="3.125e-05" iyz="0" izz="4e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 0.03"/></geometry>
    </visual>
  </link>

  <joint name="l_hip_pitch" type="revolute">
    <parent link="l_hip_roll_link"/>
    <child link="l_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.2" upper="0.6" effort="6" velocity="6"/>
  </joint>
  <link name="l_thigh">
    <inertial>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <mass value="0.55"/>
      <inertia ixx="0.000733333333333" ixy="0" ixz="0" iyy="0.000733333333333" iyz="0" izz="0.000146666666667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 0.12"/></geometry>
    </visual>
  </link>

  <joint name="l_knee_pitch" type="revolute">
    <parent link="l_thigh"/>
    <child link="l_shank"/>
    <origin xyz="0 0 -0.12" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.4" effort="6" velocity="6"/>
  </joint>
  <link name="l_shank">
    <inertial>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000666666666667" ixy="0" ixz="0" iyy="0.000666666666667" iyz="0" izz="0.000133333333333"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 0.12"/></geometry>
    </visual>
  </link>

  <joint name="l_ankle_pitch" type="revolute">
    <parent link="l_shank"/>
    <child link="l_ankle_link"/>
    <origin xyz="0 0 -0.12" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="1.0" effort="6" velocity="6"/>
  </joint>
  <link name="l_ankle_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="3.125e-05" ixy="0" ixz="0" iyy="3.125e-05" iyz="0" izz="4e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 0.03"/></geometry>
    </visual>
  </link>

  <joint name="l_ankle_roll" type="revolute">
    <parent link="l_ankle_link"/>
    <child link="l_foot"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.6" upper="0.6" effort="6" velocity="6"/>
  </joint>
  <link name="l_foot">
    <inertial>
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="8.3333333333e-05" ixy="0" ixz="0" iyy="0.000216666666667" iyz="0" izz="0.000283333333333"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <geometry><box size="0.1 0.06 0.02"/></geometry>
    </visual>
  </link>

  <joint name="l_ft_joint" type="fixed">
    <parent link="l_foot"/>
    <child link="l_ft"/>
    <origin xyz="0 0 -0.02" rpy="0 0 0"/>
  </joint>
  <link name="l_ft"/>

  <joint name="l_sole_joint" type="fixed">
    <parent link="l_foot"/>
    <child link="l_sole"/>
    <origin xyz="0 0 -0.04" rpy="0 0 0"/>
  </joint>
  <link name="l_sole"/>

  <joint name="r_hip_yaw" type="revolute">
    <parent link="pelvis"/>
    <child link="r_hip_yaw_link"/>
    <origin xyz="0 -0.045 -0.02" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.0" upper="1.0" effort="4" velocity="6"/>
  </joint>
  <link name="r_hip_yaw_link">
    <inertial>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="1.6666666667e-05" ixy="0" ixz="0" iyy="1.6666666667e-05" iyz="0" izz="2.6666666667e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 0.02"/></geometry>
    </visual>
  </link>

  <joint name="r_hip_roll" type="revolute">
    <parent link="r_hip_yaw_link"/>
    <child link="r_hip_roll_link"/>
    <origin xyz="0 0 -0.02" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.2" upper="0.6" effort="6" velocity="6"/>
  </joint>
  <link name="r_hip_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="3.125e-05" ixy="0" ixz="0" iyy="3.125e-05" iyz="0" izz="4e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 0.03"/></geometry>
    </visual>
  </link>

  <joint name="r_hip_pitch" type="revolute">
    <parent link="r_hip_roll_link"/>
    <child link="r_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.2" upper="0.6" effort="6" velocity="6"/>
  </joint>
  <link name="r_thigh">
    <inertial>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <mass value="0.55"/>
      <inertia ixx="0.000733333333333" ixy="0" ixz="0" iyy="0.000733333333333" iyz="0" izz="0.000146666666667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 0.12"/></geometry>
    </visual>
  </link>

  <joint name="r_knee_pitch" type="revolute">
    <parent link="r_thigh"/>
    <child link="r_shank"/>
    <origin xyz="0 0 -0.12" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.4" effort="6" velocity="6"/>
  </joint>
  <link name="r_shank">
    <inertial>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000666666666667" ixy="0" ixz="0" iyy="0.000666666666667" iyz="0" izz="0.000133333333333"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 0.12"/></geometry>
    </visual>
  </link>

  <joint name="r_ankle_pitch" type="revolute">
    <parent link="r_shank"/>
    <child link="r_ankle_link"/>
    <origin xyz="0 0 -0.12" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="1.0" effort="6" velocity="6"/>
  </joint>
  <link name="r_ankle_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="3.125e-05" ixy="0" ixz="0" iyy="3.125e-05" iyz="0" izz="4e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 0.03"/></geometry>
    </visual>
  </link>

  <joint name="r_ankle_roll" type="revolute">
    <parent link="r_ankle_link"/>
    <child link="r_foot"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.6" upper="0.6" effort="6" velocity="6"/>
  </joint>
  <link name="r_foot">
    <inertial>
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="8.3333333333e-05" ixy="0" ixz="0" iyy="0.000216666666667" iyz="0" izz="0.000283333333333"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <geometry><box size="0.1 0.06 0.02"/></geometry>
    </visual>
  </link>

  <joint name="r_ft_joint" type="fixed">
    <parent link="r_foot"/>
    <child link="r_ft"/>
    <origin xyz="0 0 -0.02" rpy="0 0 0"/>
  </joint>
  <link name="r_ft"/>

  <joint name="r_sole_joint" type="fixed">
    <parent link="r_foot"/>
    <child link="r_sole"/>
    <origin xyz="0 0 -0.04" rpy="0 0 0"/>
  </joint>
  <link name="r_sole"/>
</robot>
