<!--
  teleassist workcell stage: a complete MJCF world without the robot. `teleassist scene compose` inserts
  the Baxter torso (at the world origin: world coordinates are robot-base coordinates) and both arms
  (master_ = left mount, remote_ = right mount) into the worldbody, and adds their actuators, contact
  exclusions and the inactive weld `grasp_weld` (remote_hand <-> valve).

  Units: m, kg, s, radians. Floor 0.93 m below the torso frame.

  Valve: placed like the valve of the real demonstrations (../shared/data/baxter_valve/frames.csv: grasp
  frames on a circle of radius ~0.177 m centred near (0.591, -1.085, 0.261) in the robot base frame,
  valve axis along -y, frame orientation ~R_x(90 deg) tilted by ~3.5 deg). Here: axis at x 0.59, z 0.26,
  wheel face at y -1.137, grasp site `valve_handle` on the handle knob at radius 0.175 m and y -1.085,
  so it sweeps x 0.415..0.765, z 0.085..0.26 for angles 0..pi like the demonstrations. The torso frame
  is taken as the real robot's base frame (no offset). valve_base frame: origin on the valve axis, z
  along -y (away from the robot), x towards +x, y up; exactly R_x(90 deg). The hinge turns about -z of that frame, so that the hinge angle equals the valve angle
  of the paper: 0 = open (handle at +x of the axis), pi/2 = handle below the axis, pi = handle at -x.
  The hinge `ref` is the initial angle: the valve body below is written rotated by that angle and the
  simulation starts there (qpos0 = ref); the composer's WorkcellOptions rotate it to another angle.
  Contacts: the composed model checks only the pairs the tasks need, as explicit <pair>s under
  <option collision="predefined"> (robot/workcell.hpp; MuJoCo's broadphase over every geom was half of
  a bare mj_step while nothing touched). In both tasks the arms touch nothing: the valve turns only
  through the weld grasp_weld, the target's success is geometric. Kept: the arms' distal links (from
  lower_elbow on, and the screwdriver) against `table_top`, the one obstacle
  (ComposeOptions::obstacle_geoms), so an arm driven low stops on the table. Not checked: the floor,
  the table legs, the valve and its post (the hand or tool reaches the handle through the wheel), the
  screw block (it stays here when the target moves), self-collision, the torso, arm against arm
  (ComposeOptions::arm_contacts turns that on). The contype/conaffinity bits below (valve geoms 2: never
  the robot) and the composer's exclusions serve the full-contact model (ComposeOptions::all_contacts).

  Screwdriver target: mocap body `target`, site z pointing down (the tool's approach direction).
-->
<mujoco model="teleassist_workcell">
  <compiler angle="radian" autolimits="false" inertiafromgeom="auto"/>
  <option timestep="0.001" integrator="Euler" gravity="0 0 -9.81"/>
  <visual>
    <global offwidth="1280" offheight="720"/>
    <quality shadowsize="1024" offsamples="0"/>
  </visual>

  <asset>
    <texture name="floor_tex" type="2d" builtin="checker" rgb1="0.32 0.34 0.36" rgb2="0.26 0.28 0.3"
             width="512" height="512"/>
    <material name="floor_mat" texture="floor_tex" texrepeat="6 6" reflectance="0"/>
    <material name="table_mat" rgba="0.55 0.42 0.3 1"/>
    <material name="steel" rgba="0.6 0.62 0.66 1"/>
    <material name="valve_mat" rgba="0.15 0.35 0.75 1"/>
  </asset>

  <worldbody>
    <light name="key" directional="true" pos="1 -1 3" dir="-0.3 0.3 -1" diffuse="0.7 0.7 0.7"
           specular="0.2 0.2 0.2" castshadow="true"/>
    <light name="fill" directional="true" pos="-1 1 3" dir="0.3 -0.3 -1" diffuse="0.35 0.35 0.35"
           specular="0 0 0" castshadow="false"/>
    <camera name="overview" pos="2.3 -1.7 1.3"
            xyaxes="0.569210 0.822192 0 -0.395193 0.273595 0.876908" fovy="50"/>
    <camera name="behind_remote" pos="-0.4 -0.55 1.3"
            xyaxes="-0.324561 -0.945865 0.000000 0.716183 -0.245749 0.653215" fovy="55"/>

    <geom name="floor" type="plane" pos="0 0 -0.93" size="4 4 0.05" material="floor_mat"/>

    <!-- table in front of the remote (right) arm; top surface at z = -0.20 -->
    <body name="table" pos="0.75 -0.85 -0.2">
      <geom name="table_top" type="box" pos="0 0 -0.02" size="0.4 0.5 0.02" material="table_mat"/>
      <geom name="table_leg_1" type="box" pos="0.36 0.46 -0.385" size="0.025 0.025 0.345"
            material="table_mat"/>
      <geom name="table_leg_2" type="box" pos="-0.36 0.46 -0.385" size="0.025 0.025 0.345"
            material="table_mat"/>
      <geom name="table_leg_3" type="box" pos="0.36 -0.46 -0.385" size="0.025 0.025 0.345"
            material="table_mat"/>
      <geom name="table_leg_4" type="box" pos="-0.36 -0.46 -0.385" size="0.025 0.025 0.345"
            material="table_mat"/>
    </body>

    <!-- valve: base fixed on the table, wheel on a horizontal axis along -y -->
    <body name="valve_base" pos="0.59 -1.145 0.26" quat="0.7071067811865476 0.7071067811865475 0 0">
      <!-- post from the table top (0.46 m below the axis) to the bearing housing, behind the wheel -->
      <geom name="valve_post" type="box" pos="0 -0.23 0.06" size="0.03 0.23 0.03" material="steel"/>
      <geom name="valve_housing" type="cylinder" pos="0 0 0.045" size="0.035 0.03" material="steel"/>
      <geom name="valve_foot" type="box" pos="0 -0.45 0.06" size="0.12 0.01 0.1" material="steel"/>
      <body name="valve" quat="0.7071067811865476 0 0 -0.7071067811865475">
        <joint name="valve_hinge" type="hinge" axis="0 0 -1" ref="1.5707963267948966" damping="0.5"
               frictionloss="0.3" armature="0.001"/>
        <geom name="valve_wheel" type="cylinder" size="0.19 0.008" contype="2" conaffinity="2"
              mass="1.0" material="valve_mat"/>
        <geom name="valve_spoke" type="box" size="0.18 0.012 0.01" pos="0 0 -0.006" contype="2"
              conaffinity="2" mass="0.1" material="steel"/>
        <geom name="valve_handle_geom" type="capsule" fromto="0.175 0 -0.008 0.175 0 -0.09"
              size="0.014" contype="2" conaffinity="2" mass="0.08" material="steel"/>
        <site name="valve_handle" pos="0.175 0 -0.06" size="0.012" rgba="0 1 0 1"/>
        <site name="valve_frame" pos="0 0 0" size="0.01" rgba="1 1 0 1"/>
      </body>
    </body>

    <!-- screwdriver target: a screw head on a block on the table; mocap so experiments can move it -->
    <geom name="screw_block" type="box" pos="0.72 -0.62 -0.15" size="0.05 0.05 0.05"
          rgba="0.35 0.35 0.38 1"/>
    <body name="target" mocap="true" pos="0.72 -0.62 -0.1" quat="0 1 0 0">
      <geom name="target_marker" type="cylinder" size="0.012 0.002" contype="0" conaffinity="0"
            rgba="1 0.2 0.2 0.8"/>
      <site name="target_site" pos="0 0 0" size="0.008" rgba="1 0 0 1"/>
    </body>
  </worldbody>
</mujoco>
