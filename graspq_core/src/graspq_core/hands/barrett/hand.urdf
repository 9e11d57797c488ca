<?xml version="1.0"?>
<!-- BarrettHand BH8-282 written for graspq from the published kinematics (docs/hands.md, shared/reference/hands.md): JHU frames, DH lengths 25/50/70/50 mm, limits spread 0..pi, flexion 0..2.443, distal 0..0.838; masses JHU. -->
<robot name="barrett_bh8_282">
  <material name="dark"><color rgba="0.25 0.25 0.28 1"/></material>
  <material name="light"><color rgba="0.75 0.75 0.78 1"/></material>
  <material name="pad"><color rgba="0.15 0.35 0.6 1"/></material>
  <!-- palm: mounting face at z = 0, palm surface at z = 0.0784, +z = approach. Inertial origin kept at the link frame so that pybullet base pose = URDF frame. -->
  <link name="palm">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.50573"/>
      <inertia ixx="0.0006111" ixy="0" ixz="0" iyy="0.0006111" iyz="0" izz="0.0006827"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.021" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.042"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.021" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.042"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0.011 0.0577" rpy="0 0 0"/>
      <geometry><box size="0.024 0.108 0.033"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0.011 0.0577" rpy="0 0 0"/>
      <geometry><box size="0.024 0.108 0.033"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0.0724" rpy="0 0 0"/>
      <geometry><box size="0.076 0.046 0.012"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.0724" rpy="0 0 0"/>
      <geometry><box size="0.076 0.046 0.012"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0.05 0.0754" rpy="0 1.57079633 0"/>
      <geometry><cylinder radius="0.015" length="0.024"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0.05 0.0754" rpy="0 1.57079633 0"/>
      <geometry><cylinder radius="0.015" length="0.024"/></geometry>
    </collision>
  </link>
  <!-- F1 spread; F1 and F2 mirror each other (one motor) -->
  <joint name="f1_spread" type="revolute">
    <parent link="palm"/>
    <child link="f1_prox"/>
    <origin xyz="-0.025 0 0.0415" rpy="0 0 -1.57079633"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="3.14159265" effort="5" velocity="2"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="f1_prox">
    <inertial>
      <origin xyz="0.032 0 0.0167" rpy="0 0 0"/>
      <mass value="0.14109"/>
      <inertia ixx="1.958e-05" ixy="0" ixz="0" iyy="6.402e-05" iyz="0" izz="5.799e-05"/>
    </inertial>
    <visual>
      <origin xyz="0.032 0 0.0167" rpy="0 0 0"/>
      <geometry><box size="0.066 0.024 0.033"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0.032 0 0.0167" rpy="0 0 0"/>
      <geometry><box size="0.066 0.024 0.033"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.05 0 0.034" rpy="1.57079633 0 0"/>
      <geometry><cylinder radius="0.015" length="0.024"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0.05 0 0.034" rpy="1.57079633 0 0"/>
      <geometry><cylinder radius="0.015" length="0.024"/></geometry>
    </collision>
  </link>
  <!-- F1 flexion (proximal, "med"); 0 = finger straight out, closing + -->
  <joint name="f1_med_joint" type="revolute">
    <parent link="f1_prox"/>
    <child link="f1_med"/>
    <origin xyz="0.05 0 0.0339" rpy="1.57079633 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="2.443" effort="2" velocity="2.4"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="f1_med">
    <inertial>
      <origin xyz="0.035 0 0" rpy="0 0 0"/>
      <mass value="0.062139"/>
      <inertia ixx="4.852e-06" ixy="0" ixz="0" iyy="2.836e-05" iyz="0" izz="2.724e-05"/>
    </inertial>
    <visual>
      <origin xyz="0.035 0 0" rpy="0 0 0"/>
      <geometry><box size="0.07 0.019 0.024"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0.035 0 0" rpy="0 0 0"/>
      <geometry><box size="0.07 0.019 0.024"/></geometry>
    </collision>
  </link>
  <!-- F1 distal; the 45 deg built-in bend is in the origin rpy -->
  <joint name="f1_dist_joint" type="revolute">
    <parent link="f1_med"/>
    <child link="f1_dist"/>
    <origin xyz="0.06994 0.003 0" rpy="0 0 0.785398163"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.838" effort="1" velocity="2.4"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="f1_dist">
    <inertial>
      <origin xyz="0.022 0 0" rpy="0 0 0"/>
      <mass value="0.041377"/>
      <inertia ixx="2.707e-06" ixy="0" ixz="0" iyy="1.044e-05" iyz="0" izz="9.503e-06"/>
    </inertial>
    <visual>
      <origin xyz="0.022 0 0" rpy="0 0 0"/>
      <geometry><box size="0.044 0.016 0.023"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0.022 0 0" rpy="0 0 0"/>
      <geometry><box size="0.044 0.016 0.023"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.044 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.008" length="0.023"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0.044 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.008" length="0.023"/></geometry>
    </collision>
  </link>
  <!-- F2 spread; F1 and F2 mirror each other (one motor) -->
  <joint name="f2_spread" type="revolute">
    <parent link="palm"/>
    <child link="f2_prox"/>
    <origin xyz="0.025 0 0.0415" rpy="0 0 -1.57079633"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="3.14159265" effort="5" velocity="2"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="f2_prox">
    <inertial>
      <origin xyz="0.032 0 0.0167" rpy="0 0 0"/>
      <mass value="0.14109"/>
      <inertia ixx="1.958e-05" ixy="0" ixz="0" iyy="6.402e-05" iyz="0" izz="5.799e-05"/>
    </inertial>
    <visual>
      <origin xyz="0.032 0 0.0167" rpy="0 0 0"/>
      <geometry><box size="0.066 0.024 0.033"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0.032 0 0.0167" rpy="0 0 0"/>
      <geometry><box size="0.066 0.024 0.033"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.05 0 0.034" rpy="1.57079633 0 0"/>
      <geometry><cylinder radius="0.015" length="0.024"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0.05 0 0.034" rpy="1.57079633 0 0"/>
      <geometry><cylinder radius="0.015" length="0.024"/></geometry>
    </collision>
  </link>
  <!-- F2 flexion (proximal, "med"); 0 = finger straight out, closing + -->
  <joint name="f2_med_joint" type="revolute">
    <parent link="f2_prox"/>
    <child link="f2_med"/>
    <origin xyz="0.05 0 0.0339" rpy="1.57079633 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="2.443" effort="2" velocity="2.4"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="f2_med">
    <inertial>
      <origin xyz="0.035 0 0" rpy="0 0 0"/>
      <mass value="0.062139"/>
      <inertia ixx="4.852e-06" ixy="0" ixz="0" iyy="2.836e-05" iyz="0" izz="2.724e-05"/>
    </inertial>
    <visual>
      <origin xyz="0.035 0 0" rpy="0 0 0"/>
      <geometry><box size="0.07 0.019 0.024"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0.035 0 0" rpy="0 0 0"/>
      <geometry><box size="0.07 0.019 0.024"/></geometry>
    </collision>
  </link>
  <!-- F2 distal; the 45 deg built-in bend is in the origin rpy -->
  <joint name="f2_dist_joint" type="revolute">
    <parent link="f2_med"/>
    <child link="f2_dist"/>
    <origin xyz="0.06994 0.003 0" rpy="0 0 0.785398163"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.838" effort="1" velocity="2.4"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="f2_dist">
    <inertial>
      <origin xyz="0.022 0 0" rpy="0 0 0"/>
      <mass value="0.041377"/>
      <inertia ixx="2.707e-06" ixy="0" ixz="0" iyy="1.044e-05" iyz="0" izz="9.503e-06"/>
    </inertial>
    <visual>
      <origin xyz="0.022 0 0" rpy="0 0 0"/>
      <geometry><box size="0.044 0.016 0.023"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0.022 0 0" rpy="0 0 0"/>
      <geometry><box size="0.044 0.016 0.023"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.044 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.008" length="0.023"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0.044 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.008" length="0.023"/></geometry>
    </collision>
  </link>
  <!-- F3 flexion (fixed finger, no spread) -->
  <joint name="f3_med_joint" type="revolute">
    <parent link="palm"/>
    <child link="f3_med"/>
    <origin xyz="0 0.05 0.0754" rpy="1.57079633 0 1.57079633"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="2.443" effort="2" velocity="2.4"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="f3_med">
    <inertial>
      <origin xyz="0.035 0 0" rpy="0 0 0"/>
      <mass value="0.062139"/>
      <inertia ixx="4.852e-06" ixy="0" ixz="0" iyy="2.836e-05" iyz="0" izz="2.724e-05"/>
    </inertial>
    <visual>
      <origin xyz="0.035 0 0" rpy="0 0 0"/>
      <geometry><box size="0.07 0.019 0.024"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0.035 0 0" rpy="0 0 0"/>
      <geometry><box size="0.07 0.019 0.024"/></geometry>
    </collision>
  </link>
  <!-- F3 distal; the 45 deg built-in bend is in the origin rpy -->
  <joint name="f3_dist_joint" type="revolute">
    <parent link="f3_med"/>
    <child link="f3_dist"/>
    <origin xyz="0.06994 0.003 0" rpy="0 0 0.785398163"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.838" effort="1" velocity="2.4"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="f3_dist">
    <inertial>
      <origin xyz="0.022 0 0" rpy="0 0 0"/>
      <mass value="0.041377"/>
      <inertia ixx="2.707e-06" ixy="0" ixz="0" iyy="1.044e-05" iyz="0" izz="9.503e-06"/>
    </inertial>
    <visual>
      <origin xyz="0.022 0 0" rpy="0 0 0"/>
      <geometry><box size="0.044 0.016 0.023"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0.022 0 0" rpy="0 0 0"/>
      <geometry><box size="0.044 0.016 0.023"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.044 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.008" length="0.023"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0.044 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.008" length="0.023"/></geometry>
    </collision>
  </link>
</robot>
