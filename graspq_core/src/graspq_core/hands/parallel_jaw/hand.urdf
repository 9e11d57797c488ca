<?xml version="1.0"?>
<!-- graspq simple parallel-jaw gripper: two independent prismatic jaws, 0-0.085 m opening, 55 mm long 22 mm wide pads. -->
<robot name="parallel_jaw">
  <material name="dark"><color rgba="0.25 0.25 0.28 1"/></material>
  <material name="light"><color rgba="0.75 0.75 0.78 1"/></material>
  <material name="pad"><color rgba="0.15 0.35 0.6 1"/></material>
  <!-- palm: mounting face z = 0, palm surface z = 0.05; fingers slide along x -->
  <link name="palm">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.000205" ixy="0" ixz="0" iyy="0.000845" iyz="0" izz="0.0008"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><box size="0.12 0.04 0.05"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><box size="0.12 0.04 0.05"/></geometry>
    </collision>
  </link>
  <!-- left jaw: 0 = fully open (faces 0.085 apart), + closes -->
  <joint name="left_finger_joint" type="prismatic">
    <parent link="palm"/>
    <child link="left_finger"/>
    <origin xyz="-0.0425 0 0.05" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.0425" effort="40" velocity="0.15"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="left_finger">
    <inertial>
      <origin xyz="-0.005 0 0.0275" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.462e-05" ixy="0" ixz="0" iyy="1.302e-05" iyz="0" izz="2.433e-06"/>
    </inertial>
    <visual>
      <origin xyz="-0.005 0 0.0275" rpy="0 0 0"/>
      <geometry><box size="0.01 0.022 0.055"/></geometry>
      <material name="pad"/>
    </visual>
    <collision>
      <origin xyz="-0.005 0 0.0275" rpy="0 0 0"/>
      <geometry><box size="0.01 0.022 0.055"/></geometry>
    </collision>
  </link>
  <!-- right jaw: 0 = fully open (faces 0.085 apart), + closes -->
  <joint name="right_finger_joint" type="prismatic">
    <parent link="palm"/>
    <child link="right_finger"/>
    <origin xyz="0.0425 0 0.05" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0" upper="0.0425" effort="40" velocity="0.15"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="right_finger">
    <inertial>
      <origin xyz="0.005 0 0.0275" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.462e-05" ixy="0" ixz="0" iyy="1.302e-05" iyz="0" izz="2.433e-06"/>
    </inertial>
    <visual>
      <origin xyz="0.005 0 0.0275" rpy="0 0 0"/>
      <geometry><box size="0.01 0.022 0.055"/></geometry>
      <material name="pad"/>
    </visual>
    <collision>
      <origin xyz="0.005 0 0.0275" rpy="0 0 0"/>
      <geometry><box size="0.01 0.022 0.055"/></geometry>
    </collision>
  </link>
</robot>
