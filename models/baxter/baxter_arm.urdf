<?xml version="1.0"?>
<!--
  One Baxter arm (left and right are identical apart from the mount), authored for teleassist from the
  published figures collected in docs BAXTER.md (Rethink Robotics' public robot description, BSD-3, and the
  Rethink SDK hardware specification). No file of Rethink's is copied; the original DAE meshes are replaced
  by primitive cylinders sized like the original collision cylinders.

  Frames: every arm joint turns about the child frame's local z axis. `arm_mount` is the root (the composer
  places it on a torso mount); `hand` is the end-effector frame (origin at the tool flange, z along the
  hand axis), rigidly attached to `wrist` by the fixed joint `hand_joint`.

  Inertias: URDF order ixx ixy ixz iyy iyz izz (the BAXTER.md table lists Ixx Iyy Izz Ixy Ixz Iyz); the
  inertial frames carry no rotation.

  Effort limits: the faithful figure is 50 N·m for s0 s1 e0 e1 and 15 N·m for w0 w1 w2. Holding the
  stretched arm (q = 0) needs 52.9 N·m at s1, more than 50 N·m, so with the faithful limit a torque-level
  controller could not hold every pose of the workspace. DECISION: s1 gets 100 N·m, the figure other open
  simulators of this arm allow (BAXTER.md); every other joint keeps its faithful limit. The composed model's
  actuator ctrlrange is ±effort, so controllers see and count saturation against these figures.

  Damping 0.7 N·m·s/rad and friction 0 on every joint, as published. The rotor armature (0.01 kg·m²) that
  the published joint-space inertia assumes is not a URDF quantity: the composer adds it.
-->
<robot name="baxter_arm">
  <material name="baxter_red"><color rgba="0.62 0.12 0.12 1"/></material>
  <material name="baxter_dark"><color rgba="0.15 0.15 0.15 1"/></material>

  <link name="arm_mount"/>

  <link name="upper_shoulder">
    <inertial>
      <origin xyz="0.01783 0.00086 0.19127" rpy="0 0 0"/>
      <mass value="5.70044"/>
      <inertia ixx="0.04709102262" ixy="0.00012787556" ixz="0.00614870039"
               iyy="0.03766976455" iyz="0.00078086899" izz="0.03595988478"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.1361" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.2722"/></geometry>
      <material name="baxter_red"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.1361" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.2722"/></geometry>
    </collision>
  </link>

  <link name="lower_shoulder">
    <inertial>
      <origin xyz="0.06845 0.00269 -0.00529" rpy="0 0 0"/>
      <mass value="3.22698"/>
      <inertia ixx="0.01175209419" ixy="-0.00030096398" ixz="0.00207675762"
               iyy="0.0278859752" iyz="-0.00018821993" izz="0.02078749298"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.12"/></geometry>
      <material name="baxter_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.12"/></geometry>
    </collision>
  </link>

  <link name="upper_elbow">
    <inertial>
      <origin xyz="-0.00276 0.00132 0.18086" rpy="0 0 0"/>
      <mass value="4.31272"/>
      <inertia ixx="0.02661733557" ixy="0.00029270634" ixz="0.00392189887"
               iyy="0.02844355207" iyz="0.0010838933" izz="0.01248008322"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.0535" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.107"/></geometry>
      <material name="baxter_dark"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.1365" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.273"/></geometry>
      <material name="baxter_red"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.0535" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.107"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.1365" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.273"/></geometry>
    </collision>
  </link>

  <link name="lower_elbow">
    <inertial>
      <origin xyz="0.02611 0.00159 -0.01117" rpy="0 0 0"/>
      <mass value="2.07206"/>
      <inertia ixx="0.00711582686" ixy="0.00036036173" ixz="0.0007459496"
               iyy="0.01318227876" iyz="-0.00019663418" izz="0.00926852064"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.10"/></geometry>
      <material name="baxter_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.10"/></geometry>
    </collision>
  </link>

  <link name="upper_forearm">
    <inertial>
      <origin xyz="-0.00168 0.0046 0.13952" rpy="0 0 0"/>
      <mass value="2.24665"/>
      <inertia ixx="0.01667742825" ixy="0.00018403705" ixz="0.00018657629"
               iyy="0.01675457264" iyz="-0.00064732352" izz="0.0037463115"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.044" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.088"/></geometry>
      <material name="baxter_dark"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.136" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.272"/></geometry>
      <material name="baxter_red"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.044" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.088"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.136" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.272"/></geometry>
    </collision>
  </link>

  <link name="lower_forearm">
    <inertial>
      <origin xyz="0.06041 0.00697 0.006" rpy="0 0 0"/>
      <mass value="1.60979"/>
      <inertia ixx="0.00387607152" ixy="-0.00044384784" ixz="-0.00021115038"
               iyy="0.00700537914" iyz="0.00015348067" izz="0.0055275524"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.10"/></geometry>
      <material name="baxter_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.10"/></geometry>
    </collision>
  </link>

  <link name="wrist">
    <inertial>
      <origin xyz="0.00198 0.00125 0.01855" rpy="0 0 0"/>
      <mass value="0.35093"/>
      <inertia ixx="0.00025289155" ixy="0.00000575311" ixz="-0.00000159345"
               iyy="0.0002688601" iyz="-0.00000519818" izz="0.0003074118"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.165"/></geometry>
      <material name="baxter_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.165"/></geometry>
    </collision>
  </link>

  <link name="hand">
    <inertial>
      <origin xyz="0.01093 0.00042 -0.01532" rpy="0 0 0"/>
      <mass value="0.19125"/>
      <inertia ixx="0.00017588" ixy="0.00000147073" ixz="0.0000243633"
               iyy="0.00021166377" iyz="0.00000172689" izz="0.00023745397"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.0232" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.0464"/></geometry>
      <material name="baxter_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.0232" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.0464"/></geometry>
    </collision>
  </link>

  <!-- shoulder twist -->
  <joint name="s0" type="revolute">
    <parent link="arm_mount"/>
    <child link="upper_shoulder"/>
    <origin xyz="0.055695 0 0.011038" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.70167993878" upper="1.70167993878" velocity="1.5" effort="50"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <!-- shoulder bend: effort 100 N·m instead of the faithful 50 (see the header comment) -->
  <joint name="s1" type="revolute">
    <parent link="upper_shoulder"/>
    <child link="lower_shoulder"/>
    <origin xyz="0.069 0 0.27035" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.147" upper="1.047" velocity="1.5" effort="100"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <!-- elbow twist -->
  <joint name="e0" type="revolute">
    <parent link="lower_shoulder"/>
    <child link="upper_elbow"/>
    <origin xyz="0.102 0 0" rpy="1.5707963267948966 0 1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.05417993878" upper="3.05417993878" velocity="1.5" effort="50"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <!-- elbow bend -->
  <joint name="e1" type="revolute">
    <parent link="upper_elbow"/>
    <child link="lower_elbow"/>
    <origin xyz="0.069 0 0.26242" rpy="-1.5707963267948966 -1.5707963267948966 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.05" upper="2.618" velocity="1.5" effort="50"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <!-- wrist twist -->
  <joint name="w0" type="revolute">
    <parent link="lower_elbow"/>
    <child link="upper_forearm"/>
    <origin xyz="0.10359 0 0" rpy="1.5707963267948966 0 1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.059" upper="3.059" velocity="4.0" effort="15"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <!-- wrist bend -->
  <joint name="w1" type="revolute">
    <parent link="upper_forearm"/>
    <child link="lower_forearm"/>
    <origin xyz="0.01 0 0.2707" rpy="-1.5707963267948966 -1.5707963267948966 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.57079632679" upper="2.094" velocity="4.0" effort="15"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <!-- wrist twist -->
  <joint name="w2" type="revolute">
    <parent link="lower_forearm"/>
    <child link="wrist"/>
    <origin xyz="0.115975 0 0" rpy="1.5707963267948966 0 1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.059" upper="3.059" velocity="4.0" effort="15"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <!-- end-effector frame: the hand (tool flange), z along the hand axis -->
  <joint name="hand_joint" type="fixed">
    <parent link="wrist"/>
    <child link="hand"/>
    <origin xyz="0 0 0.11355" rpy="0 0 0"/>
  </joint>
</robot>
