<!-- Broken on purpose (tests/integration): well-formed XML that MuJoCo rejects (unknown attribute). -->
<mujoco model="bad_attribute">
  <compiler angle="radian"/>
  <worldbody>
    <geom name="floor" type="plane" size="1 1 0.1" colour="red"/>
    <body name="valve" pos="0.6 -0.9 0.2"/>
    <geom name="table_top" type="box" pos="0.7 -0.8 -0.22" size="0.3 0.3 0.02"/>
  </worldbody>
</mujoco>
