<?xml version="1.0"?>
<!--
  Baxter torso with its two arm mounts, authored for teleassist from BAXTER.md (mass and inertia of the
  published torso link; mount poses of the published description). The torso frame is the robot base
  frame: the composer places it at the world origin, so world coordinates are robot-base coordinates
  (those of the real demonstrations in ../shared/data/baxter_valve, whose base frame coincides with the
  torso frame of the published description).

  The torso collision box is a simplification of the original mesh (shoulders to waist); the pedestal is a
  visual-only cylinder down to the floor at z = -0.93 m. The mounts are massless frames without geometry.
  Inertia in URDF order ixx ixy ixz iyy iyz izz.
-->
<robot name="baxter_torso">
  <material name="baxter_dark"><color rgba="0.15 0.15 0.15 1"/></material>
  <material name="baxter_grey"><color rgba="0.45 0.45 0.47 1"/></material>

  <link name="torso">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="35.336455"/>
      <inertia ixx="1.849155" ixy="-0.000354" ixz="-0.154188" iyy="1.662671" iyz="0.003292"
               izz="0.802239"/>
    </inertial>
    <visual>
      <origin xyz="-0.04 0 -0.22" rpy="0 0 0"/>
      <geometry><box size="0.2 0.26 0.64"/></geometry>
      <material name="baxter_dark"/>
    </visual>
    <visual>
      <origin xyz="-0.04 0 -0.735" rpy="0 0 0"/>
      <geometry><cylinder radius="0.16" length="0.39"/></geometry>
      <material name="baxter_grey"/>
    </visual>
    <collision>
      <origin xyz="-0.04 0 -0.22" rpy="0 0 0"/>
      <geometry><box size="0.2 0.26 0.64"/></geometry>
    </collision>
  </link>

  <link name="left_arm_mount"/>
  <link name="right_arm_mount"/>

  <joint name="left_arm_mount_joint" type="fixed">
    <parent link="torso"/>
    <child link="left_arm_mount"/>
    <origin xyz="0.024645 0.219645 0.118588" rpy="0 0 0.7854"/>
  </joint>
  <joint name="right_arm_mount_joint" type="fixed">
    <parent link="torso"/>
    <child link="right_arm_mount"/>
    <origin xyz="0.024645 -0.219645 0.118588" rpy="0 0 -0.7854"/>
  </joint>
</robot>
