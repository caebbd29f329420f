<?xml version="1.0"?>
<!--
  paper_hand: idealised three-finger hand for the cylindrical beam grasp of the paper's case study
  (graspwell docs/model.md section 8). Original model written for graspwell; see robots/README.md.

  Units: SI (m, rad, kg, N m, rad/s). Root link: palm (frame W, fixed in the world).
  W: origin at the centre of the palm's top face, z up (out of the palm), x along the beam.
  The hand is mirror-symmetric in the plane x = 0, exactly (see the comments on each finger).

  Every finger: j1 abduction (axis perpendicular to the finger and to the flexion axis), j2 and j3 flexion
  (parallel axes along +-x). At q = 0 each finger points straight up (+z).
    j1 at the mount, 0.015 m above the palm face
    j2 0.015 m above j1 (knuckle link)
    j3 0.055 m above j2 (proximal link)
    pad centre 0.045 m above j3 (distal link; tip_offset in paper_hand.toml), pad radius 0.008 m
  Joint order per finger (chain order base -> tip): j1, j2, j3.
-->
<robot name="paper_hand">

  <!-- palm: 0.24 x 0.17 x 0.02 m plate below W's x-y plane (top face at z = 0) -->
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
  <!-- ================================================================
       f1: the opposed finger, on the +y side of the palm, in the mirror plane x = 0; it reaches C_1 at the middle of the beam.
       Positive flexion (axis +x) curls it toward -y, onto the beam. Abduction axis +y (its mirror image is -y, so the
       mirror maps f1 at (q1, q2, q3) to f1 at (-q1, q2, q3); limits of q1 are symmetric and q1 = 0 at the grasp).
       ================================================================ -->
  <!-- f1_j1: abduction -->
  <joint name="f1_j1" type="revolute">
    <parent link="palm"/>
    <child link="f1_knuckle"/>
    <origin xyz="0.0 0.065 0.015" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-0.5" upper="0.5" effort="5.0" velocity="3.0"/>
  </joint>
  <!-- f1_knuckle: between j1 and j2 -->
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
  <!-- f1_j2: flexion (proximal) -->
  <joint name="f1_j2" type="revolute">
    <parent link="f1_knuckle"/>
    <child link="f1_proximal"/>
    <origin xyz="0.0 0.0 0.015" rpy="0.0 0.0 0.0"/>
    <axis xyz="1.0 0.0 0.0"/>
    <limit lower="-0.3" upper="1.6" effort="5.0" velocity="3.0"/>
  </joint>
  <!-- f1_proximal: j2 to j3 -->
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
  <!-- f1_j3: flexion (distal) -->
  <joint name="f1_j3" type="revolute">
    <parent link="f1_proximal"/>
    <child link="f1_distal"/>
    <origin xyz="0.0 0.0 0.055" rpy="0.0 0.0 0.0"/>
    <axis xyz="1.0 0.0 0.0"/>
    <limit lower="0.0" upper="2.0" effort="5.0" velocity="3.0"/>
  </joint>
  <!-- f1_distal: j3 to the pad; the pad sphere (radius 0.008 m) is centred at (0, 0, 0.045) in this frame -->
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
  <!-- ================================================================
       f2: on the -y side at x = -bx; it reaches C_2 at x = -0.1. Positive flexion (axis -x) curls it toward +y, onto the beam.
       Abduction axis -y: positive abduction splays the finger away from the mirror plane (toward -x).
       ================================================================ -->
  <!-- f2_j1: abduction -->
  <joint name="f2_j1" type="revolute">
    <parent link="palm"/>
    <child link="f2_knuckle"/>
    <origin xyz="-0.08 -0.065 0.015" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="-0.5" upper="0.8" effort="5.0" velocity="3.0"/>
  </joint>
  <!-- f2_knuckle: between j1 and j2 -->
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
  <!-- f2_j2: flexion (proximal) -->
  <joint name="f2_j2" type="revolute">
    <parent link="f2_knuckle"/>
    <child link="f2_proximal"/>
    <origin xyz="0.0 0.0 0.015" rpy="0.0 0.0 0.0"/>
    <axis xyz="-1.0 0.0 0.0"/>
    <limit lower="-0.3" upper="1.6" effort="5.0" velocity="3.0"/>
  </joint>
  <!-- f2_proximal: j2 to j3 -->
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
  <!-- f2_j3: flexion (distal) -->
  <joint name="f2_j3" type="revolute">
    <parent link="f2_proximal"/>
    <child link="f2_distal"/>
    <origin xyz="0.0 0.0 0.055" rpy="0.0 0.0 0.0"/>
    <axis xyz="-1.0 0.0 0.0"/>
    <limit lower="0.0" upper="2.0" effort="5.0" velocity="3.0"/>
  </joint>
  <!-- f2_distal: j3 to the pad; the pad sphere (radius 0.008 m) is centred at (0, 0, 0.045) in this frame -->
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
  <!-- ================================================================
       f3: exact mirror image of f2 in the plane x = 0 (origins x -> -x; axes a -> -M a, M = diag(-1, 1, 1): x-components kept,
       y- and z-components negated). Hence f3 at q equals the mirror of f2 at the SAME q; limits are equal.
       ================================================================ -->
  <!-- f3_j1: abduction -->
  <joint name="f3_j1" type="revolute">
    <parent link="palm"/>
    <child link="f3_knuckle"/>
    <origin xyz="0.08 -0.065 0.015" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-0.5" upper="0.8" effort="5.0" velocity="3.0"/>
  </joint>
  <!-- f3_knuckle: between j1 and j2 -->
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
  <!-- f3_j2: flexion (proximal) -->
  <joint name="f3_j2" type="revolute">
    <parent link="f3_knuckle"/>
    <child link="f3_proximal"/>
    <origin xyz="0.0 0.0 0.015" rpy="0.0 0.0 0.0"/>
    <axis xyz="-1.0 0.0 0.0"/>
    <limit lower="-0.3" upper="1.6" effort="5.0" velocity="3.0"/>
  </joint>
  <!-- f3_proximal: j2 to j3 -->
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
  <!-- f3_j3: flexion (distal) -->
  <joint name="f3_j3" type="revolute">
    <parent link="f3_proximal"/>
    <child link="f3_distal"/>
    <origin xyz="0.0 0.0 0.055" rpy="0.0 0.0 0.0"/>
    <axis xyz="-1.0 0.0 0.0"/>
    <limit lower="0.0" upper="2.0" effort="5.0" velocity="3.0"/>
  </joint>
  <!-- f3_distal: j3 to the pad; the pad sphere (radius 0.008 m) is centred at (0, 0, 0.045) in this frame -->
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
