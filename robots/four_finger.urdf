<?xml version="1.0"?>
<!--
  four_finger: a dexterous four-finger hand (three fingers and an opposable thumb) with four revolute joints per
  finger: j1 abduction/adduction, j2 (MCP), j3 (PIP), j4 (DIP) flexion. Original model written for graspwell (a
  second, deliberately different hand so that no code is tied to the paper hand); see robots/README.md.

  Units: SI (m, rad, kg, N m, rad/s). Root link: palm (frame W, fixed in the world).
  W: origin on the palm's top face, under the axis of the reference grasp's cylinder; z up, x along that axis.
  The fingers stand on the top face at y = -0.075, the thumb hangs on the palm's +y side face; all flex toward
  the plane y = 0.
  In each finger's own frames: at q = 0 it points along +z; j1 axis -y (positive = tilt toward -x),
  j2..j4 axis -x (positive = curl toward +y). The thumb's frames are turned by its mount.
  Exercised features: non-zero rpy on joint origins, a fixed mount between the root and a finger base
  (thumb_mount), a fixed joint inside a chain (thumb_tip), a pad centre off the link axis, unequal fingers.
  Joint order per finger (chain order base -> tip): j1, j2, j3, j4.
-->
<robot name="four_finger">

  <!-- palm: 0.10 x 0.13 x 0.045 m block, top face in W's x-y plane (z = 0), spanning y in [-0.095, 0.035];
       the fingers stand on its top face near the -y edge, the thumb hangs on its +y side face -->
  <link name="palm">
    <inertial>
      <origin xyz="0 -0.03 -0.0225" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="6.308333e-04" ixy="0" ixz="0" iyy="4.008333e-04" iyz="0" izz="8.966667e-04"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.03 -0.0225" rpy="0 0 0"/>
      <geometry><box size="0.10 0.13 0.045"/></geometry>
    </visual>
  </link>

  <!-- thumb_mount: a bracket on the palm's +y side face, 0.033 m below the top face. rpy = (roll, 0, yaw) with
       yaw = pi turning the thumb to face the fingers (its local y is W's -y, so it curls toward W's -y) and
       roll = 0.33 leaning it back, away from the object (its local z is (0, sin roll, cos roll) in W). -->
  <!-- fixed: palm to thumb_mount -->
  <joint name="thumb_mount_joint" type="fixed">
    <parent link="palm"/>
    <child link="thumb_mount"/>
    <origin xyz="0.0 0.04 -0.033" rpy="0.33 0.0 3.141592653589793"/>
  </joint>
  <!-- thumb_mount: carries the thumb -->
  <link name="thumb_mount">
    <inertial>
      <origin xyz="0 0 0.005" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="1.812500e-06" ixy="0" ixz="0" iyy="1.812500e-06" iyz="0" izz="3.125000e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.005" rpy="0 0 0"/>
      <geometry><cylinder radius="0.012" length="0.01"/></geometry>
    </visual>
  </link>

  <!-- ================================================================
       index: -y side of the palm at x = -0.027, splayed 0.08 rad toward -x by its j1 origin rpy (pitch -0.08)
       ================================================================ -->
  <!-- index_j1: abduction/adduction -->
  <joint name="index_j1" type="revolute">
    <parent link="palm"/>
    <child link="index_knuckle"/>
    <origin xyz="-0.027 -0.075 0.012" rpy="0.0 -0.08 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="-0.45" upper="0.45" effort="3.0" velocity="3.0"/>
  </joint>
  <!-- index_knuckle: j1 to j2 -->
  <link name="index_knuckle">
    <inertial>
      <origin xyz="0 0 0.006" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="5.850000e-07" ixy="0" ixz="0" iyy="5.850000e-07" iyz="0" izz="8.100000e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.006" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.012"/></geometry>
    </visual>
  </link>
  <!-- index_j2: MCP flexion -->
  <joint name="index_j2" type="revolute">
    <parent link="index_knuckle"/>
    <child link="index_proximal"/>
    <origin xyz="0.0 0.0 0.012" rpy="0.0 0.0 0.0"/>
    <axis xyz="-1.0 0.0 0.0"/>
    <limit lower="-0.35" upper="1.6" effort="3.0" velocity="3.0"/>
  </joint>
  <!-- index_proximal: j2 to j3 -->
  <link name="index_proximal">
    <inertial>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="5.702500e-06" ixy="0" ixz="0" iyy="5.702500e-06" iyz="0" izz="1.280000e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><cylinder radius="0.008" length="0.045"/></geometry>
    </visual>
  </link>
  <!-- index_j3: PIP flexion -->
  <joint name="index_j3" type="revolute">
    <parent link="index_proximal"/>
    <child link="index_middle"/>
    <origin xyz="0.0 0.0 0.045" rpy="0.0 0.0 0.0"/>
    <axis xyz="-1.0 0.0 0.0"/>
    <limit lower="0.0" upper="1.75" effort="3.0" velocity="3.0"/>
  </joint>
  <!-- index_middle: j3 to j4 -->
  <link name="index_middle">
    <inertial>
      <origin xyz="0 0 0.014" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.681667e-06" ixy="0" ixz="0" iyy="1.681667e-06" iyz="0" izz="7.500000e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.014" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0075" length="0.028"/></geometry>
    </visual>
  </link>
  <!-- index_j4: DIP flexion -->
  <joint name="index_j4" type="revolute">
    <parent link="index_middle"/>
    <child link="index_distal"/>
    <origin xyz="0.0 0.0 0.028" rpy="0.0 0.0 0.0"/>
    <axis xyz="-1.0 0.0 0.0"/>
    <limit lower="0.0" upper="1.6" effort="3.0" velocity="3.0"/>
  </joint>
  <!-- index_distal: j4 to the pad; pad sphere (radius 0.009 m) centred at (0, 0, 0.022) in this frame -->
  <link name="index_distal">
    <inertial>
      <origin xyz="0 0 0.011" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="8.500000e-07" ixy="0" ixz="0" iyy="8.500000e-07" iyz="0" izz="4.900000e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.011" rpy="0 0 0"/>
      <geometry><cylinder radius="0.007" length="0.022"/></geometry>
    </visual>
    <visual>
      <origin xyz="0 0 0.022" rpy="0 0 0"/>
      <geometry><sphere radius="0.009"/></geometry>
    </visual>
  </link>

  <!-- ================================================================
       middle: -y side of the palm at x = 0, no splay
       ================================================================ -->
  <!-- middle_j1: abduction/adduction -->
  <joint name="middle_j1" type="revolute">
    <parent link="palm"/>
    <child link="middle_knuckle"/>
    <origin xyz="0.0 -0.075 0.012" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="-0.45" upper="0.45" effort="3.0" velocity="3.0"/>
  </joint>
  <!-- middle_knuckle: j1 to j2 -->
  <link name="middle_knuckle">
    <inertial>
      <origin xyz="0 0 0.006" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="5.850000e-07" ixy="0" ixz="0" iyy="5.850000e-07" iyz="0" izz="8.100000e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.006" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.012"/></geometry>
    </visual>
  </link>
  <!-- middle_j2: MCP flexion -->
  <joint name="middle_j2" type="revolute">
    <parent link="middle_knuckle"/>
    <child link="middle_proximal"/>
    <origin xyz="0.0 0.0 0.012" rpy="0.0 0.0 0.0"/>
    <axis xyz="-1.0 0.0 0.0"/>
    <limit lower="-0.35" upper="1.6" effort="3.0" velocity="3.0"/>
  </joint>
  <!-- middle_proximal: j2 to j3 -->
  <link name="middle_proximal">
    <inertial>
      <origin xyz="0 0 0.024" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="6.400000e-06" ixy="0" ixz="0" iyy="6.400000e-06" iyz="0" izz="1.280000e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.024" rpy="0 0 0"/>
      <geometry><cylinder radius="0.008" length="0.048"/></geometry>
    </visual>
  </link>
  <!-- middle_j3: PIP flexion -->
  <joint name="middle_j3" type="revolute">
    <parent link="middle_proximal"/>
    <child link="middle_middle"/>
    <origin xyz="0.0 0.0 0.048" rpy="0.0 0.0 0.0"/>
    <axis xyz="-1.0 0.0 0.0"/>
    <limit lower="0.0" upper="1.75" effort="3.0" velocity="3.0"/>
  </joint>
  <!-- middle_middle: j3 to j4 -->
  <link name="middle_middle">
    <inertial>
      <origin xyz="0 0 0.015" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.875000e-06" ixy="0" ixz="0" iyy="1.875000e-06" iyz="0" izz="7.500000e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.015" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0075" length="0.03"/></geometry>
    </visual>
  </link>
  <!-- middle_j4: DIP flexion -->
  <joint name="middle_j4" type="revolute">
    <parent link="middle_middle"/>
    <child link="middle_distal"/>
    <origin xyz="0.0 0.0 0.03" rpy="0.0 0.0 0.0"/>
    <axis xyz="-1.0 0.0 0.0"/>
    <limit lower="0.0" upper="1.6" effort="3.0" velocity="3.0"/>
  </joint>
  <!-- middle_distal: j4 to the pad; pad sphere (radius 0.009 m) centred at (0, 0, 0.022) in this frame -->
  <link name="middle_distal">
    <inertial>
      <origin xyz="0 0 0.011" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="8.500000e-07" ixy="0" ixz="0" iyy="8.500000e-07" iyz="0" izz="4.900000e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.011" rpy="0 0 0"/>
      <geometry><cylinder radius="0.007" length="0.022"/></geometry>
    </visual>
    <visual>
      <origin xyz="0 0 0.022" rpy="0 0 0"/>
      <geometry><sphere radius="0.009"/></geometry>
    </visual>
  </link>

  <!-- ================================================================
       ring: -y side of the palm at x = +0.027, splayed 0.08 rad toward +x (pitch +0.08)
       ================================================================ -->
  <!-- ring_j1: abduction/adduction -->
  <joint name="ring_j1" type="revolute">
    <parent link="palm"/>
    <child link="ring_knuckle"/>
    <origin xyz="0.027 -0.075 0.012" rpy="0.0 0.08 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="-0.45" upper="0.45" effort="3.0" velocity="3.0"/>
  </joint>
  <!-- ring_knuckle: j1 to j2 -->
  <link name="ring_knuckle">
    <inertial>
      <origin xyz="0 0 0.006" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="5.850000e-07" ixy="0" ixz="0" iyy="5.850000e-07" iyz="0" izz="8.100000e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.006" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.012"/></geometry>
    </visual>
  </link>
  <!-- ring_j2: MCP flexion -->
  <joint name="ring_j2" type="revolute">
    <parent link="ring_knuckle"/>
    <child link="ring_proximal"/>
    <origin xyz="0.0 0.0 0.012" rpy="0.0 0.0 0.0"/>
    <axis xyz="-1.0 0.0 0.0"/>
    <limit lower="-0.35" upper="1.6" effort="3.0" velocity="3.0"/>
  </joint>
  <!-- ring_proximal: j2 to j3 -->
  <link name="ring_proximal">
    <inertial>
      <origin xyz="0 0 0.022" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="5.480000e-06" ixy="0" ixz="0" iyy="5.480000e-06" iyz="0" izz="1.280000e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.022" rpy="0 0 0"/>
      <geometry><cylinder radius="0.008" length="0.044"/></geometry>
    </visual>
  </link>
  <!-- ring_j3: PIP flexion -->
  <joint name="ring_j3" type="revolute">
    <parent link="ring_proximal"/>
    <child link="ring_middle"/>
    <origin xyz="0.0 0.0 0.044" rpy="0.0 0.0 0.0"/>
    <axis xyz="-1.0 0.0 0.0"/>
    <limit lower="0.0" upper="1.75" effort="3.0" velocity="3.0"/>
  </joint>
  <!-- ring_middle: j3 to j4 -->
  <link name="ring_middle">
    <inertial>
      <origin xyz="0 0 0.0135" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.590000e-06" ixy="0" ixz="0" iyy="1.590000e-06" iyz="0" izz="7.500000e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0135" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0075" length="0.027"/></geometry>
    </visual>
  </link>
  <!-- ring_j4: DIP flexion -->
  <joint name="ring_j4" type="revolute">
    <parent link="ring_middle"/>
    <child link="ring_distal"/>
    <origin xyz="0.0 0.0 0.027" rpy="0.0 0.0 0.0"/>
    <axis xyz="-1.0 0.0 0.0"/>
    <limit lower="0.0" upper="1.6" effort="3.0" velocity="3.0"/>
  </joint>
  <!-- ring_distal: j4 to the pad; pad sphere (radius 0.009 m) centred at (0, 0, 0.021) in this frame -->
  <link name="ring_distal">
    <inertial>
      <origin xyz="0 0 0.0105" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="7.962500e-07" ixy="0" ixz="0" iyy="7.962500e-07" iyz="0" izz="4.900000e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0105" rpy="0 0 0"/>
      <geometry><cylinder radius="0.007" length="0.021"/></geometry>
    </visual>
    <visual>
      <origin xyz="0 0 0.021" rpy="0 0 0"/>
      <geometry><sphere radius="0.009"/></geometry>
    </visual>
  </link>

  <!-- ================================================================
       thumb: opposed to the fingers; mounted on thumb_mount (fixed to the palm, turned by yaw = pi and tilted),
       so in ITS frames it is built like the other fingers. Its distal link carries a fixed tip link thumb_tip
       (yawed by pi/2) in which the pad centre is given; the pad is offset 4 mm toward the palmar side.
       ================================================================ -->
  <!-- thumb_j1: abduction/adduction -->
  <joint name="thumb_j1" type="revolute">
    <parent link="thumb_mount"/>
    <child link="thumb_knuckle"/>
    <origin xyz="0.0 0.0 0.01" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="-0.45" upper="0.45" effort="6.0" velocity="3.0"/>
  </joint>
  <!-- thumb_knuckle: j1 to j2 -->
  <link name="thumb_knuckle">
    <inertial>
      <origin xyz="0 0 0.006" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="5.850000e-07" ixy="0" ixz="0" iyy="5.850000e-07" iyz="0" izz="8.100000e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.006" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.012"/></geometry>
    </visual>
  </link>
  <!-- thumb_j2: MCP flexion -->
  <joint name="thumb_j2" type="revolute">
    <parent link="thumb_knuckle"/>
    <child link="thumb_proximal"/>
    <origin xyz="0.0 0.0 0.012" rpy="0.0 0.0 0.0"/>
    <axis xyz="-1.0 0.0 0.0"/>
    <limit lower="-0.35" upper="1.6" effort="6.0" velocity="3.0"/>
  </joint>
  <!-- thumb_proximal: j2 to j3 -->
  <link name="thumb_proximal">
    <inertial>
      <origin xyz="0 0 0.017" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="3.530000e-06" ixy="0" ixz="0" iyy="3.530000e-06" iyz="0" izz="1.280000e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.017" rpy="0 0 0"/>
      <geometry><cylinder radius="0.008" length="0.034"/></geometry>
    </visual>
  </link>
  <!-- thumb_j3: PIP flexion -->
  <joint name="thumb_j3" type="revolute">
    <parent link="thumb_proximal"/>
    <child link="thumb_middle"/>
    <origin xyz="0.0 0.0 0.034" rpy="0.0 0.0 0.0"/>
    <axis xyz="-1.0 0.0 0.0"/>
    <limit lower="0.0" upper="1.75" effort="6.0" velocity="3.0"/>
  </joint>
  <!-- thumb_middle: j3 to j4 -->
  <link name="thumb_middle">
    <inertial>
      <origin xyz="0 0 0.014" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.681667e-06" ixy="0" ixz="0" iyy="1.681667e-06" iyz="0" izz="7.500000e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.014" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0075" length="0.028"/></geometry>
    </visual>
  </link>
  <!-- thumb_j4: DIP flexion -->
  <joint name="thumb_j4" type="revolute">
    <parent link="thumb_middle"/>
    <child link="thumb_distal"/>
    <origin xyz="0.0 0.0 0.028" rpy="0.0 0.0 0.0"/>
    <axis xyz="-1.0 0.0 0.0"/>
    <limit lower="0.0" upper="1.6" effort="6.0" velocity="3.0"/>
  </joint>
  <!-- thumb_distal: j4 to the fixed tip link -->
  <link name="thumb_distal">
    <inertial>
      <origin xyz="0 0 0.008" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="9.666667e-07" ixy="0" ixz="0" iyy="9.666667e-07" iyz="0" izz="1.080000e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.008" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.016"/></geometry>
    </visual>
  </link>
  <!-- fixed: thumb_tip frame 0.016 m above j4, yawed by pi/2 (so thumb_tip x = thumb_distal y, the palmar side) -->
  <joint name="thumb_tip_joint" type="fixed">
    <parent link="thumb_distal"/>
    <child link="thumb_tip"/>
    <origin xyz="0.0 0.0 0.016" rpy="0.0 0.0 1.5707963267948966"/>
  </joint>
  <!-- thumb_tip: pad sphere (radius 0.011 m) centred at (0.004, 0, 0.006) in this frame -->
  <link name="thumb_tip">
    <inertial>
      <origin xyz="0 0 0.005" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="3.533333e-07" ixy="0" ixz="0" iyy="3.533333e-07" iyz="0" izz="5.400000e-07"/>
    </inertial>
    <visual>
      <origin xyz="0.004 0 0.006" rpy="0 0 0"/>
      <geometry><sphere radius="0.011"/></geometry>
    </visual>
  </link>
</robot>
