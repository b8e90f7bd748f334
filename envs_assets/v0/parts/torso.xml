<!--
  Contents of the torso body, shared by the planar and the 3D model (included inside <body name="torso">,
  after each model's own root joint).
  Torso: sheet-metal monocoque 0.65 x 0.19 x 0.39 m (L x H x W), [P] table "Physical parameters of the kangaroo
  robot". Its mass is the rest of the robot: 18.5 - 2 x 1.1 (legs) - 1.6 (tail) = 14.7 kg ([P] same table), of which
  0.3 kg is the two undriven front legs ([P] §V: the 11th motor is "for future use"; front-leg mass PROPOSED) and
  14.4 kg the box with its 11 modules, batteries and drivers (uniform density: PROPOSED, no mass distribution given).
  Frame: x forward (head), z up (back), y to the robot's left; the torso centre is the frame origin.
-->
<mujoco>
  <geom name="torso" class="kangaroo" type="box" size="0.325 0.195 0.095" mass="14.4" rgba="0.80 0.78 0.72 1"/>
  <geom name="head" class="visual" type="sphere" size="0.07" pos="0.39 0 0.06" rgba="0.80 0.78 0.72 1"/>
  <!-- Front legs: not driven in the paper's experiments, modelled as mass on the torso with contact (they touch
       the ground in a fall, which the tasks detect). -->
  <geom name="front_leg_left" class="kangaroo" type="capsule" fromto="0.25 0.08 -0.09 0.30 0.08 -0.20" size="0.015"
        mass="0.15"/>
  <geom name="front_leg_right" class="kangaroo" type="capsule" fromto="0.25 -0.08 -0.09 0.30 -0.08 -0.20" size="0.015"
        mass="0.15"/>
  <site name="imu" class="sensor_zone" pos="0 0 0"/>
  <!-- Belt anchors for the hung experiments ([P] §VI: "hung by belts at the waist and the upper body"). -->
  <site name="belt_waist" class="sensor_zone" pos="-0.20 0 0.095"/>
  <site name="belt_chest" class="sensor_zone" pos="0.20 0 0.095"/>
  <camera name="track" mode="trackcom" pos="0.1 -2.2 0.15" xyaxes="1 0 0 0 0 1"/>

  <!-- Hips at (-0.17, +-0.12, -0.095) in the torso frame, below the rear of the torso: PROPOSED (envs_assets/README.md)
       proposed x = -0.20; 3 cm further forward the standing robot can hold itself (at -0.20 its COM stood 13.5 cm
       ahead of the ankles and no tensions within 500 N gave the standing ankle torque; envs_assets/README.md). -->
  <frame pos="-0.17 0.12 -0.095">
    <attach model="leg" body="hip_mount" prefix="left_"/>
  </frame>
  <frame pos="-0.17 -0.12 -0.095">
    <attach model="leg" body="hip_mount" prefix="right_"/>
  </frame>
  <!-- Tail base at the rear face of the torso, 2 cm below its mid-height (PROPOSED). -->
  <frame pos="-0.325 0 -0.02">
    <attach model="tail" body="mount" prefix="tail_"/>
  </frame>
</mujoco>
