<!-- A minimal stage (tests/robot): floor only, radians, no task objects. -->
<mujoco model="empty">
  <compiler angle="radian"/>
  <option timestep="0.002" integrator="Euler"/>
  <worldbody>
    <geom name="floor" type="plane" pos="0 0 -0.93" size="2 2 0.1"/>
  </worldbody>
</mujoco>
