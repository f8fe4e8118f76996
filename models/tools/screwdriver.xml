<!--
  Screwdriver carried by the remote arm: an MJCF fragment, not a complete model. The composer copies the
  single <body> below into the hand body of the arm that carries the tool (the end-effector link of the
  arm URDF) and prefixes every name (body, geom, site) with the arm prefix, giving `remote_screwdriver`
  and the tool-tip site `remote_tool_tip`. Poses are in the hand frame (z along the hand axis, origin on
  the tool flange); angles in radians.

  Handle: plastic cylinder r 18 mm, 110 mm long, 0.20 kg, starting on the flange.
  Shaft: steel cylinder r 4 mm, 140 mm long, 0.05 kg, beyond the handle.
  Total 0.25 kg; the body inertia follows from the geom masses (MuJoCo computes the compound inertia
  of the two solid cylinders, so it is exact for this geometry). Tip 0.25 m from the flange on the hand
  axis, site z along the shaft.
-->
<mujoco>
  <worldbody>
    <body name="screwdriver" pos="0 0 0" quat="1 0 0 0">
      <geom name="screwdriver_handle" type="cylinder" size="0.018 0.055" pos="0 0 0.055" mass="0.2"
            rgba="0.9 0.7 0.1 1"/>
      <geom name="screwdriver_shaft" type="cylinder" size="0.004 0.07" pos="0 0 0.18" mass="0.05"
            rgba="0.75 0.75 0.78 1"/>
      <site name="tool_tip" pos="0 0 0.25" size="0.006" rgba="1 0 0 1"/>
    </body>
  </worldbody>
</mujoco>
