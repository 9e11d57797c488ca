<?xml version="1.0"?>
<!-- Schunk SDH (7 DoF) written for graspq from the published kinematics (SDHLibrary l1 86.5 mm, l2 68.5 mm, d 66 mm, h 17 mm; ipa320 frames); masses placeholders. -->
<robot name="schunk_sdh">
  <material name="dark"><color rgba="0.25 0.25 0.28 1"/></material>
  <material name="light"><color rgba="0.75 0.75 0.78 1"/></material>
  <material name="pad"><color rgba="0.15 0.35 0.6 1"/></material>
  <!-- palm: mounting face at z = 0, palm surface z = 0.0745, +z = approach; the rounded-triangular prism is modelled as a cylinder r 0.06 -->
  <link name="palm">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.001608" ixy="0" ixz="0" iyy="0.001608" iyz="0" izz="0.0024"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0403" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.068"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.0403" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.068"/></geometry>
    </collision>
  </link>
  <!-- F1 base rotation; one axis shared (mirrored) by fingers 1 and 2 -->
  <joint name="knuckle_joint" type="revolute">
    <parent link="palm"/>
    <child link="f1_base"/>
    <origin xyz="0.01905 0.033 0.0745" rpy="0 0 3.14159265"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.57079633" effort="5" velocity="1.4"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <!-- F2 base rotation; one axis shared (mirrored) by fingers 1 and 2 -->
  <joint name="f2_rot_joint" type="revolute">
    <parent link="palm"/>
    <child link="f2_base"/>
    <origin xyz="0.01905 -0.033 0.0745" rpy="0 0 3.14159265"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="1.57079633" effort="5" velocity="1.4"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <!-- thumb: fixed base -->
  <joint name="thumb_base_joint" type="fixed">
    <parent link="palm"/>
    <child link="thumb_base"/>
    <origin xyz="-0.03811 0 0.0745" rpy="0 0 0"/>
  </joint>
  <link name="f1_base">
    <inertial>
      <origin xyz="0 0 0.00825" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="8.802e-06" ixy="0" ixz="0" iyy="8.802e-06" iyz="0" izz="1.307e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.00825" rpy="0 0 0"/>
      <geometry><cylinder radius="0.014" length="0.0165"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.00825" rpy="0 0 0"/>
      <geometry><cylinder radius="0.014" length="0.0165"/></geometry>
    </collision>
  </link>
  <!-- f1 proximal; closing + -->
  <joint name="f1_prox_joint" type="revolute">
    <parent link="f1_base"/>
    <child link="f1_prox"/>
    <origin xyz="0 0 0.0165" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.57079633" upper="1.57079633" effort="2.1" velocity="3.5"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="f1_prox">
    <inertial>
      <origin xyz="0 0 0.04325" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0001378" ixy="0" ixz="0" iyy="0.0001343" iyz="0" izz="2.267e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.04325" rpy="0 0 0"/>
      <geometry><box size="0.028 0.024 0.0865"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.04325" rpy="0 0 0"/>
      <geometry><box size="0.028 0.024 0.0865"/></geometry>
    </collision>
  </link>
  <!-- f1 distal; closing + -->
  <joint name="f1_dist_joint" type="revolute">
    <parent link="f1_prox"/>
    <child link="f1_dist"/>
    <origin xyz="0 0 0.0865" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.57079633" upper="1.57079633" effort="1.4" velocity="2.75"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="f1_dist">
    <inertial>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="6.845e-05" ixy="0" ixz="0" iyy="6.585e-05" iyz="0" izz="1.7e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.02725" rpy="0 0 0"/>
      <geometry><box size="0.028 0.024 0.0545"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.02725" rpy="0 0 0"/>
      <geometry><box size="0.028 0.024 0.0545"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0.0545" rpy="1.57079633 0 0"/>
      <geometry><cylinder radius="0.012" length="0.024"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.0545" rpy="1.57079633 0 0"/>
      <geometry><cylinder radius="0.012" length="0.024"/></geometry>
    </collision>
  </link>
  <link name="f2_base">
    <inertial>
      <origin xyz="0 0 0.00825" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="8.802e-06" ixy="0" ixz="0" iyy="8.802e-06" iyz="0" izz="1.307e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.00825" rpy="0 0 0"/>
      <geometry><cylinder radius="0.014" length="0.0165"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.00825" rpy="0 0 0"/>
      <geometry><cylinder radius="0.014" length="0.0165"/></geometry>
    </collision>
  </link>
  <!-- f2 proximal; closing + -->
  <joint name="f2_prox_joint" type="revolute">
    <parent link="f2_base"/>
    <child link="f2_prox"/>
    <origin xyz="0 0 0.0165" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.57079633" upper="1.57079633" effort="2.1" velocity="3.5"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="f2_prox">
    <inertial>
      <origin xyz="0 0 0.04325" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0001378" ixy="0" ixz="0" iyy="0.0001343" iyz="0" izz="2.267e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.04325" rpy="0 0 0"/>
      <geometry><box size="0.028 0.024 0.0865"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.04325" rpy="0 0 0"/>
      <geometry><box size="0.028 0.024 0.0865"/></geometry>
    </collision>
  </link>
  <!-- f2 distal; closing + -->
  <joint name="f2_dist_joint" type="revolute">
    <parent link="f2_prox"/>
    <child link="f2_dist"/>
    <origin xyz="0 0 0.0865" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.57079633" upper="1.57079633" effort="1.4" velocity="2.75"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="f2_dist">
    <inertial>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="6.845e-05" ixy="0" ixz="0" iyy="6.585e-05" iyz="0" izz="1.7e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.02725" rpy="0 0 0"/>
      <geometry><box size="0.028 0.024 0.0545"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.02725" rpy="0 0 0"/>
      <geometry><box size="0.028 0.024 0.0545"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0.0545" rpy="1.57079633 0 0"/>
      <geometry><cylinder radius="0.012" length="0.024"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.0545" rpy="1.57079633 0 0"/>
      <geometry><cylinder radius="0.012" length="0.024"/></geometry>
    </collision>
  </link>
  <link name="thumb_base">
    <inertial>
      <origin xyz="0 0 0.00825" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="8.802e-06" ixy="0" ixz="0" iyy="8.802e-06" iyz="0" izz="1.307e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.00825" rpy="0 0 0"/>
      <geometry><cylinder radius="0.014" length="0.0165"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.00825" rpy="0 0 0"/>
      <geometry><cylinder radius="0.014" length="0.0165"/></geometry>
    </collision>
  </link>
  <!-- thumb proximal; closing + -->
  <joint name="thumb_prox_joint" type="revolute">
    <parent link="thumb_base"/>
    <child link="thumb_prox"/>
    <origin xyz="0 0 0.0165" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.57079633" upper="1.57079633" effort="2.1" velocity="3.5"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="thumb_prox">
    <inertial>
      <origin xyz="0 0 0.04325" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0001378" ixy="0" ixz="0" iyy="0.0001343" iyz="0" izz="2.267e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.04325" rpy="0 0 0"/>
      <geometry><box size="0.028 0.024 0.0865"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.04325" rpy="0 0 0"/>
      <geometry><box size="0.028 0.024 0.0865"/></geometry>
    </collision>
  </link>
  <!-- thumb distal; closing + -->
  <joint name="thumb_dist_joint" type="revolute">
    <parent link="thumb_prox"/>
    <child link="thumb_dist"/>
    <origin xyz="0 0 0.0865" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.57079633" upper="1.57079633" effort="1.4" velocity="2.75"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="thumb_dist">
    <inertial>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="6.845e-05" ixy="0" ixz="0" iyy="6.585e-05" iyz="0" izz="1.7e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.02725" rpy="0 0 0"/>
      <geometry><box size="0.028 0.024 0.0545"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.02725" rpy="0 0 0"/>
      <geometry><box size="0.028 0.024 0.0545"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0.0545" rpy="1.57079633 0 0"/>
      <geometry><cylinder radius="0.012" length="0.024"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.0545" rpy="1.57079633 0 0"/>
      <geometry><cylinder radius="0.012" length="0.024"/></geometry>
    </collision>
  </link>
</robot>
