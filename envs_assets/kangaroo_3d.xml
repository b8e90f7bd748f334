<!--
  kangaroo_gym: the wire-driven kangaroo robot, 3D variant (free-floating torso).
  Shares every part with kangaroo_planar.xml through includes; requires MuJoCo >= 4.1 (pull-only cables).
-->
<mujoco model="kangaroo_3d">
  <include file="parts/common.xml"/>
  <include file="parts/scene.xml"/>
  <!-- Sub-models attached by the torso (parts/torso.xml). Declared here, relative to this file, so that the model
       loads from any working directory with a relative path. -->
  <asset>
    <model name="leg" file="parts/leg.xml"/>
    <model name="tail" file="parts/tail.xml"/>
  </asset>

  <worldbody>
    <body name="torso" pos="0 0 0" childclass="kangaroo">
      <freejoint name="root"/>
      <include file="parts/torso.xml"/>
      <include file="parts/modules.xml"/>
    </body>
  </worldbody>

  <include file="parts/wires.xml"/>
  <include file="parts/sensors.xml"/>
  <include file="parts/contacts.xml"/>

  <!-- Standing on flat feet, torso 20 deg nose-up, tail at rest: envs_assets/tools/make_keyframes.py. -->
  <keyframe>
    <key name="home" qpos="0 0 0.555987 0.984808 0 -0.173648 0 -0.650934 -1.4 -0.4 -0.650934 -1.4 -0.4 -0.235523 -0.162969 -0.112425 -0.0743711 -0.0460077 -0.0253431 -0.0111453 -0.0027769 0 0 0 0 0 0 0 0 0 0"/>
  </keyframe>
</mujoco>
