<!-- Broken on purpose (tests/robot): angles in degrees (MuJoCo 2.2's default); the composer refuses it. -->
<mujoco model="degrees">
  <worldbody>
    <geom name="floor" type="plane" size="1 1 0.1"/>
    <body name="valve"/>
  </worldbody>
</mujoco>
