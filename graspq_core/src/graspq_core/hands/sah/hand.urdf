<?xml version="1.0"?>
<!-- graspq four-finger hand in the manner of the Schunk SAH / DLR Hand II, written for graspq from published dimensions (DLR Hand II data sheet: four identical fingers, 4 joints / 3 DoF, distal coupled 1:1 to the medial, link lengths 75 / 40 / 40 mm, ranges, masses; one palm DoF for the thumb opposition). Palm size, finger spacing and widths are [U] choices; see docs/hands.md. -->
<robot name="graspq_sah">
  <material name="dark"><color rgba="0.25 0.25 0.28 1"/></material>
  <material name="light"><color rgba="0.78 0.78 0.8 1"/></material>
  <!-- palm: base frame at the back of the palm, +z = approach (out of the palm), fingers along +y, thumb on +x; palm surface z = 0.04 -->
  <link name="palm">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0003706" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0006906"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.0075 0.02" rpy="0 0 0"/>
      <geometry><box size="0.12 0.115 0.04"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 -0.0075 0.02" rpy="0 0 0"/>
      <geometry><box size="0.12 0.115 0.04"/></geometry>
    </collision>
  </link>
  <!-- index finger abduction (spread), held at its preshape -->
  <joint name="index_abd_joint" type="revolute">
    <parent link="palm"/>
    <child link="index_knuckle"/>
    <origin xyz="0.038 0.05 0.03" rpy="0 0 1.5707963"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.64577182" upper="0.64577182" effort="5" velocity="6.28"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="index_knuckle">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.08e-06" ixy="0" ixz="0" iyy="1.08e-06" iyz="0" izz="1.08e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.018 0.018 0.018"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.018 0.018 0.018"/></geometry>
    </collision>
  </link>
  <!-- index proximal (MCP) flexion; closing + -->
  <joint name="index_prox_joint" type="revolute">
    <parent link="index_knuckle"/>
    <child link="index_prox"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.95993109" upper="1.3089969" effort="4.6" velocity="6.28"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="index_prox">
    <inertial>
      <origin xyz="0.0375 0 0" rpy="0 0 0"/>
      <mass value="0.18"/>
      <inertia ixx="1.74e-05" ixy="0" ixz="0" iyy="9.163e-05" iyz="0" izz="9.451e-05"/>
    </inertial>
    <visual>
      <origin xyz="0.0375 0 0" rpy="0 0 0"/>
      <geometry><box size="0.075 0.026 0.022"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0.0375 0 0" rpy="0 0 0"/>
      <geometry><box size="0.075 0.026 0.022"/></geometry>
    </collision>
  </link>
  <!-- index medial (PIP) flexion; closing + -->
  <joint name="index_med_joint" type="revolute">
    <parent link="index_prox"/>
    <child link="index_med"/>
    <origin xyz="0.075 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.34906585" upper="1.8325957" effort="2.4" velocity="6.28"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="index_med">
    <inertial>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="8.133e-06" ixy="0" ixz="0" iyy="1.667e-05" iyz="0" izz="1.813e-05"/>
    </inertial>
    <visual>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.024 0.02"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.024 0.02"/></geometry>
    </collision>
  </link>
  <!-- index distal (DIP) flexion, coupled 1:1 to the medial -->
  <joint name="index_dist_joint" type="revolute">
    <parent link="index_med"/>
    <child link="index_dist"/>
    <origin xyz="0.04 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.34906585" upper="1.8325957" effort="1.2" velocity="6.28"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="index_dist">
    <inertial>
      <origin xyz="0.015 0 0" rpy="0 0 0"/>
      <mass value="0.075"/>
      <inertia ixx="5.05e-06" ixy="0" ixz="0" iyy="7.65e-06" iyz="0" izz="8.65e-06"/>
    </inertial>
    <visual>
      <origin xyz="0.015 0 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.022 0.018"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0.015 0 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.022 0.018"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.03 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0.03 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>
  <!-- middle finger abduction (spread), held at its preshape -->
  <joint name="middle_abd_joint" type="revolute">
    <parent link="palm"/>
    <child link="middle_knuckle"/>
    <origin xyz="0 0.05 0.03" rpy="0 0 1.5707963"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.64577182" upper="0.64577182" effort="5" velocity="6.28"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="middle_knuckle">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.08e-06" ixy="0" ixz="0" iyy="1.08e-06" iyz="0" izz="1.08e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.018 0.018 0.018"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.018 0.018 0.018"/></geometry>
    </collision>
  </link>
  <!-- middle proximal (MCP) flexion; closing + -->
  <joint name="middle_prox_joint" type="revolute">
    <parent link="middle_knuckle"/>
    <child link="middle_prox"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.95993109" upper="1.3089969" effort="4.6" velocity="6.28"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="middle_prox">
    <inertial>
      <origin xyz="0.0375 0 0" rpy="0 0 0"/>
      <mass value="0.18"/>
      <inertia ixx="1.74e-05" ixy="0" ixz="0" iyy="9.163e-05" iyz="0" izz="9.451e-05"/>
    </inertial>
    <visual>
      <origin xyz="0.0375 0 0" rpy="0 0 0"/>
      <geometry><box size="0.075 0.026 0.022"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0.0375 0 0" rpy="0 0 0"/>
      <geometry><box size="0.075 0.026 0.022"/></geometry>
    </collision>
  </link>
  <!-- middle medial (PIP) flexion; closing + -->
  <joint name="middle_med_joint" type="revolute">
    <parent link="middle_prox"/>
    <child link="middle_med"/>
    <origin xyz="0.075 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.34906585" upper="1.8325957" effort="2.4" velocity="6.28"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="middle_med">
    <inertial>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="8.133e-06" ixy="0" ixz="0" iyy="1.667e-05" iyz="0" izz="1.813e-05"/>
    </inertial>
    <visual>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.024 0.02"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.024 0.02"/></geometry>
    </collision>
  </link>
  <!-- middle distal (DIP) flexion, coupled 1:1 to the medial -->
  <joint name="middle_dist_joint" type="revolute">
    <parent link="middle_med"/>
    <child link="middle_dist"/>
    <origin xyz="0.04 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.34906585" upper="1.8325957" effort="1.2" velocity="6.28"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="middle_dist">
    <inertial>
      <origin xyz="0.015 0 0" rpy="0 0 0"/>
      <mass value="0.075"/>
      <inertia ixx="5.05e-06" ixy="0" ixz="0" iyy="7.65e-06" iyz="0" izz="8.65e-06"/>
    </inertial>
    <visual>
      <origin xyz="0.015 0 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.022 0.018"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0.015 0 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.022 0.018"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.03 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0.03 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>
  <!-- ring finger abduction (spread), held at its preshape -->
  <joint name="ring_abd_joint" type="revolute">
    <parent link="palm"/>
    <child link="ring_knuckle"/>
    <origin xyz="-0.038 0.05 0.03" rpy="0 0 1.5707963"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.64577182" upper="0.64577182" effort="5" velocity="6.28"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="ring_knuckle">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.08e-06" ixy="0" ixz="0" iyy="1.08e-06" iyz="0" izz="1.08e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.018 0.018 0.018"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.018 0.018 0.018"/></geometry>
    </collision>
  </link>
  <!-- ring proximal (MCP) flexion; closing + -->
  <joint name="ring_prox_joint" type="revolute">
    <parent link="ring_knuckle"/>
    <child link="ring_prox"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.95993109" upper="1.3089969" effort="4.6" velocity="6.28"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="ring_prox">
    <inertial>
      <origin xyz="0.0375 0 0" rpy="0 0 0"/>
      <mass value="0.18"/>
      <inertia ixx="1.74e-05" ixy="0" ixz="0" iyy="9.163e-05" iyz="0" izz="9.451e-05"/>
    </inertial>
    <visual>
      <origin xyz="0.0375 0 0" rpy="0 0 0"/>
      <geometry><box size="0.075 0.026 0.022"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0.0375 0 0" rpy="0 0 0"/>
      <geometry><box size="0.075 0.026 0.022"/></geometry>
    </collision>
  </link>
  <!-- ring medial (PIP) flexion; closing + -->
  <joint name="ring_med_joint" type="revolute">
    <parent link="ring_prox"/>
    <child link="ring_med"/>
    <origin xyz="0.075 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.34906585" upper="1.8325957" effort="2.4" velocity="6.28"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="ring_med">
    <inertial>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="8.133e-06" ixy="0" ixz="0" iyy="1.667e-05" iyz="0" izz="1.813e-05"/>
    </inertial>
    <visual>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.024 0.02"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.024 0.02"/></geometry>
    </collision>
  </link>
  <!-- ring distal (DIP) flexion, coupled 1:1 to the medial -->
  <joint name="ring_dist_joint" type="revolute">
    <parent link="ring_med"/>
    <child link="ring_dist"/>
    <origin xyz="0.04 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.34906585" upper="1.8325957" effort="1.2" velocity="6.28"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="ring_dist">
    <inertial>
      <origin xyz="0.015 0 0" rpy="0 0 0"/>
      <mass value="0.075"/>
      <inertia ixx="5.05e-06" ixy="0" ixz="0" iyy="7.65e-06" iyz="0" izz="8.65e-06"/>
    </inertial>
    <visual>
      <origin xyz="0.015 0 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.022 0.018"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0.015 0 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.022 0.018"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.03 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0.03 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>
  <!-- thumb opposition (the palm DoF): 0 = thumb beside the palm pointing +x, pi/2 = thumb out of the palm opposing the fingers -->
  <joint name="thumb_opp_joint" type="revolute">
    <parent link="palm"/>
    <child link="thumb_base"/>
    <origin xyz="0.019 -0.05 0.03" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="1.5707963" effort="10" velocity="3.14"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="thumb_base">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="3.333e-06" ixy="0" ixz="0" iyy="3.333e-06" iyz="0" izz="3.333e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.02"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.02"/></geometry>
    </collision>
  </link>
  <!-- thumb abduction; the module frame turns so that the thumb curls towards the fingers (+y) -->
  <joint name="thumb_abd_joint" type="revolute">
    <parent link="thumb_base"/>
    <child link="thumb_knuckle"/>
    <origin xyz="0 0 0" rpy="-1.5707963 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.64577182" upper="0.64577182" effort="5" velocity="6.28"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="thumb_knuckle">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.08e-06" ixy="0" ixz="0" iyy="1.08e-06" iyz="0" izz="1.08e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.018 0.018 0.018"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.018 0.018 0.018"/></geometry>
    </collision>
  </link>
  <!-- thumb proximal (MCP) flexion; closing + -->
  <joint name="thumb_prox_joint" type="revolute">
    <parent link="thumb_knuckle"/>
    <child link="thumb_prox"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.95993109" upper="1.3089969" effort="4.6" velocity="6.28"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="thumb_prox">
    <inertial>
      <origin xyz="0.0375 0 0" rpy="0 0 0"/>
      <mass value="0.18"/>
      <inertia ixx="1.74e-05" ixy="0" ixz="0" iyy="9.163e-05" iyz="0" izz="9.451e-05"/>
    </inertial>
    <visual>
      <origin xyz="0.0375 0 0" rpy="0 0 0"/>
      <geometry><box size="0.075 0.026 0.022"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0.0375 0 0" rpy="0 0 0"/>
      <geometry><box size="0.075 0.026 0.022"/></geometry>
    </collision>
  </link>
  <!-- thumb medial (PIP) flexion; closing + -->
  <joint name="thumb_med_joint" type="revolute">
    <parent link="thumb_prox"/>
    <child link="thumb_med"/>
    <origin xyz="0.075 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.34906585" upper="1.8325957" effort="2.4" velocity="6.28"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="thumb_med">
    <inertial>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="8.133e-06" ixy="0" ixz="0" iyy="1.667e-05" iyz="0" izz="1.813e-05"/>
    </inertial>
    <visual>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.024 0.02"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.024 0.02"/></geometry>
    </collision>
  </link>
  <!-- thumb distal (DIP) flexion, coupled 1:1 to the medial -->
  <joint name="thumb_dist_joint" type="revolute">
    <parent link="thumb_med"/>
    <child link="thumb_dist"/>
    <origin xyz="0.04 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.34906585" upper="1.8325957" effort="1.2" velocity="6.28"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="thumb_dist">
    <inertial>
      <origin xyz="0.015 0 0" rpy="0 0 0"/>
      <mass value="0.075"/>
      <inertia ixx="5.05e-06" ixy="0" ixz="0" iyy="7.65e-06" iyz="0" izz="8.65e-06"/>
    </inertial>
    <visual>
      <origin xyz="0.015 0 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.022 0.018"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0.015 0 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.022 0.018"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.03 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0.03 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>
</robot>
