<!--
  kangaroo_gym: the wire-driven kangaroo robot, PLANAR variant (sagittal plane).
  Root: slide x, slide z, pitch hinge (+ = nose up). Both hind legs and the tail are simulated, the legs side by
  side at y = +-0.12 m; the root keeps the body in the x-z plane.
  Shares every part with kangaroo_3d.xml through includes; requires MuJoCo >= 4.1 (pull-only cables).
-->
<mujoco model="kangaroo_planar">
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
      <joint name="root_x" type="slide" axis="1 0 0" damping="0" armature="0" limited="false"/>
      <joint name="root_z" type="slide" axis="0 0 1" damping="0" armature="0" limited="false"/>
      <joint name="root_pitch" type="hinge" axis="0 -1 0" damping="0" armature="0" limited="false"/>
      <include file="parts/torso.xml"/>
      <include file="parts/modules.xml"/>
    </body>
  </worldbody>

  <include file="parts/wires.xml"/>
  <include file="parts/sensors.xml"/>
  <include file="parts/contacts.xml"/>

  <!-- Standing on flat feet, torso 20 deg nose-up, tail at rest: envs_assets/tools/make_keyframes.py. -->
  <keyframe>
    <key name="home" qpos="0 0.555987 0.349066 -0.650934 -1.4 -0.4 -0.650934 -1.4 -0.4 -0.235523 -0.162969 -0.112425 -0.0743711 -0.0460077 -0.0253431 -0.0111453 -0.0027769 0 0 0 0 0 0 0 0 0 0"/>
  </keyframe>
</mujoco>
