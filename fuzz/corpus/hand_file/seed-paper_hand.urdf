<?xml version="1.0"?>
<robot name="paper_hand">
  <link name="palm">
    <inertial>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="1.220833e-03" ixy="0" ixz="0" iyy="2.416667e-03" iyz="0" izz="3.604167e-03"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <geometry><box size="0.24 0.17 0.02"/></geometry>
    </visual>
  </link>
  <joint name="f1_j1" type="revolute">
    <parent link="palm"/>
    <child link="f1_knuckle"/>
    <origin xyz="0.0 0.065 0.015" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-0.5" upper="0.5" effort="5.0" velocity="3.0"/>
  </joint>
  <link name="f1_knuckle">
    <inertial>
      <origin xyz="0 0 0.0075" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.041667e-06" ixy="0" ixz="0" iyy="1.041667e-06" iyz="0" izz="1.333333e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.015"/></geometry>
    </visual>
  </link>
  <joint name="f1_j2" type="revolute">
    <parent link="f1_knuckle"/>
    <child link="f1_proximal"/>
    <origin xyz="0.0 0.0 0.015" rpy="0.0 0.0 0.0"/>
    <axis xyz="1.0 0.0 0.0"/>
    <limit lower="-0.3" upper="1.6" effort="5.0" velocity="3.0"/>
  </joint>
  <link name="f1_proximal">
    <inertial>
      <origin xyz="0 0 0.0275" rpy="0 0 0"/>
      <mass value="0.04"/>
      <inertia ixx="1.093667e-05" ixy="0" ixz="0" iyy="1.093667e-05" iyz="0" izz="1.706667e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0275" rpy="0 0 0"/>
      <geometry><cylinder radius="0.008" length="0.055"/></geometry>
    </visual>
  </link>
  <joint name="f1_j3" type="revolute">
    <parent link="f1_proximal"/>
    <child link="f1_distal"/>
    <origin xyz="0.0 0.0 0.055" rpy="0.0 0.0 0.0"/>
    <axis xyz="1.0 0.0 0.0"/>
    <limit lower="0.0" upper="2.0" effort="5.0" velocity="3.0"/>
  </joint>
  <link name="f1_distal">
    <inertial>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="5.552500e-06" ixy="0" ixz="0" iyy="5.552500e-06" iyz="0" izz="9.800000e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><cylinder radius="0.007" length="0.045"/></geometry>
    </visual>
    <visual>
      <origin xyz="0 0 0.045" rpy="0 0 0"/>
      <geometry><sphere radius="0.008"/></geometry>
    </visual>
  </link>
  <joint name="f2_j1" type="revolute">
    <parent link="palm"/>
    <child link="f2_knuckle"/>
    <origin xyz="-0.08 -0.065 0.015" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="-0.5" upper="0.8" effort="5.0" velocity="3.0"/>
  </joint>
  <link name="f2_knuckle">
    <inertial>
      <origin xyz="0 0 0.0075" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.041667e-06" ixy="0" ixz="0" iyy="1.041667e-06" iyz="0" izz="1.333333e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.015"/></geometry>
    </visual>
  </link>
  <joint name="f2_j2" type="revolute">
    <parent link="f2_knuckle"/>
    <child link="f2_proximal"/>
    <origin xyz="0.0 0.0 0.015" rpy="0.0 0.0 0.0"/>
    <axis xyz="-1.0 0.0 0.0"/>
    <limit lower="-0.3" upper="1.6" effort="5.0" velocity="3.0"/>
  </joint>
  <link name="f2_proximal">
    <inertial>
      <origin xyz="0 0 0.0275" rpy="0 0 0"/>
      <mass value="0.04"/>
      <inertia ixx="1.093667e-05" ixy="0" ixz="0" iyy="1.093667e-05" iyz="0" izz="1.706667e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0275" rpy="0 0 0"/>
      <geometry><cylinder radius="0.008" length="0.055"/></geometry>
    </visual>
  </link>
  <joint name="f2_j3" type="revolute">
    <parent link="f2_proximal"/>
    <child link="f2_distal"/>
    <origin xyz="0.0 0.0 0.055" rpy="0.0 0.0 0.0"/>
    <axis xyz="-1.0 0.0 0.0"/>
    <limit lower="0.0" upper="2.0" effort="5.0" velocity="3.0"/>
  </joint>
  <link name="f2_distal">
    <inertial>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="5.552500e-06" ixy="0" ixz="0" iyy="5.552500e-06" iyz="0" izz="9.800000e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><cylinder radius="0.007" length="0.045"/></geometry>
    </visual>
    <visual>
      <origin xyz="0 0 0.045" rpy="0 0 0"/>
      <geometry><sphere radius="0.008"/></geometry>
    </visual>
  </link>
  <joint name="f3_j1" type="revolute">
    <parent link="palm"/>
    <child link="f3_knuckle"/>
    <origin xyz="0.08 -0.065 0.015" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-0.5" upper="0.8" effort="5.0" velocity="3.0"/>
  </joint>
  <link name="f3_knuckle">
    <inertial>
      <origin xyz="0 0 0.0075" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.041667e-06" ixy="0" ixz="0" iyy="1.041667e-06" iyz="0" izz="1.333333e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.015"/></geometry>
    </visual>
  </link>
  <joint name="f3_j2" type="revolute">
    <parent link="f3_knuckle"/>
    <child link="f3_proximal"/>
    <origin xyz="0.0 0.0 0.015" rpy="0.0 0.0 0.0"/>
    <axis xyz="-1.0 0.0 0.0"/>
    <limit lower="-0.3" upper="1.6" effort="5.0" velocity="3.0"/>
  </joint>
  <link name="f3_proximal">
    <inertial>
      <origin xyz="0 0 0.0275" rpy="0 0 0"/>
      <mass value="0.04"/>
      <inertia ixx="1.093667e-05" ixy="0" ixz="0" iyy="1.093667e-05" iyz="0" izz="1.706667e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0275" rpy="0 0 0"/>
      <geometry><cylinder radius="0.008" length="0.055"/></geometry>
    </visual>
  </link>
  <joint name="f3_j3" type="revolute">
    <parent link="f3_proximal"/>
    <child link="f3_distal"/>
    <origin xyz="0.0 0.0 0.055" rpy="0.0 0.0 0.0"/>
    <axis xyz="-1.0 0.0 0.0"/>
    <limit lower="0.0" upper="2.0" effort="5.0" velocity="3.0"/>
  </joint>
  <link name="f3_distal">
    <inertial>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="5.552500e-06" ixy="0" ixz="0" iyy="5.552500e-06" iyz="0" izz="9.800000e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><cylinder radius="0.007" length="0.045"/></geometry>
    </visual>
    <visual>
      <origin xyz="0 0 0.045" rpy="0 0 0"/>
      <geometry><sphere radius="0.008"/></geometry>
    </visual>
  </link>
</robot>
