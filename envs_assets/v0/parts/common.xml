<!-- Compiler, physics options, assets and visual settings shared by the planar and the 3D model. -->
<mujoco>
  <compiler angle="radian" autolimits="true" inertiafromgeom="true"/>
  <!-- 1 ms implicitfast with an elliptic cone: stable with the tail springs and the wire modules
       (envs_assets/README.md: RK4 was unstable at 1 ms and 3-4x slower). -->
  <option timestep="0.001" integrator="implicitfast" cone="elliptic"/>
  <include file="defaults.xml"/>
  <asset>
    <model name="leg" file="leg.xml"/>
    <model name="tail" file="tail.xml"/>
  </asset>
</mujoco>
