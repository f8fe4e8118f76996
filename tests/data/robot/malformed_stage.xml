<!-- Broken on purpose (tests/integration): the worldbody is never closed. -->
<mujoco model="broken">
  <compiler angle="radian"/>
  <worldbody>
    <geom name="floor" type="plane" size="1 1 0.1"/>
</mujoco>
