<!--
  One hind leg of the kangaroo robot: hip mount (rigidly part of the torso), thigh, shank, foot with a
  protruding heel, and its four wires. Attached twice by the torso with the prefixes "left_" and "right_"
  (MJCF <attach>), so both legs are one definition.

  Frames (zero pose): the leg hangs straight down the torso's -z axis, the foot points along +x.
  Every leg joint turns about +/-y so that a POSITIVE angle is EXTENSION:
    hip   axis +y : + swings the thigh back          (range PROPOSED, envs_assets/README.md)
    knee  axis -y : + straightens the forward knee   (0 = straight)
    ankle axis +y : + plantarflexes (toe down, heel up)
  Lengths: thigh 0.18, shank 0.30, foot (ankle to toe) 0.20 m: 0.68 m in all ([P] table "Physical parameters of
  the kangaroo robot": leg 0.68 m; split PROPOSED: the shank longest as in the kangaroo, [P] §III-A).
  Masses 0.30 / 0.45 / 0.35 kg = 1.1 kg ([P] table: leg 1.1 kg; split PROPOSED, scaled from the analysis table
  0.3 / 0.5 / 0.4 kg).

  Wires: spatial tendons through sites. A site is a relay point (a grooved pulley on a needle bearing, [P] §V-A),
  i.e. a fixed pulley: the wire runs straight from site to site. All four wires start at a module origin site in
  the torso ([P] §III-C: "all four muscles extend from the torso"). The joint a wire crosses is spanned by the
  straight segment between its last site before the joint and its first site after it; the perpendicular distance
  of that segment from the joint axis is the moment arm. Site coordinates come from
  envs_assets/tools/route_wires.py (derivation step 4 of envs_assets/README.md).
-->
<mujoco model="kangaroo_leg">
  <compiler angle="radian" autolimits="true" inertiafromgeom="true"/>
  <include file="defaults.xml"/>

  <worldbody>
    <body name="hip_mount" childclass="kangaroo">
      <!-- Wire-module spools: in the torso, ahead of and above the hip (the modules sit in the torso, [P] §V). -->
      <site name="gluteal_vastus_spool" class="spool" pos="0.26 0 0.06"/>
      <site name="rectus_femoris_spool" class="spool" pos="0.30 0 0.06"/>
      <site name="gastrocnemius_spool" class="spool" pos="0.34 0 0.06"/>
      <site name="iliopsoas_tibialis_spool" class="spool" pos="0.38 0 0.06"/>
      <!-- Torso-side relay pulleys around the hip. -->
      <site name="gluteal_vastus_hip_relay" class="relay" pos="-0.103 0 -0.021"/>
      <site name="rectus_femoris_hip_relay" class="relay" pos="0.020 0 -0.003"/>
      <site name="gastrocnemius_hip_relay" class="relay" pos="-0.048 0 -0.016"/>
      <site name="iliopsoas_tibialis_hip_relay" class="relay" pos="0.049 0 0.044"/>

      <body name="thigh">
        <joint name="hip" class="hip"/>
        <geom name="thigh" class="leg_link" fromto="0 0 0 0 0 -0.18" size="0.03" mass="0.30"/>
        <site name="gluteal_vastus_thigh_proximal" class="relay" pos="-0.063 0 -0.047"/>
        <site name="gluteal_vastus_thigh_distal" class="relay" pos="-0.097 0 -0.224"/>
        <site name="rectus_femoris_thigh_proximal" class="relay" pos="-0.099 0 -0.170"/>
        <site name="rectus_femoris_thigh_distal" class="relay" pos="0.040 0 -0.229"/>
        <site name="gastrocnemius_thigh_proximal" class="relay" pos="-0.056 0 -0.060"/>
        <site name="gastrocnemius_thigh_distal" class="relay" pos="0.011 0 -0.202"/>
        <site name="iliopsoas_tibialis_thigh_proximal" class="relay" pos="0.100 0 -0.169"/>
        <site name="iliopsoas_tibialis_thigh_distal" class="relay" pos="-0.052 0 -0.129"/>

        <body name="shank" pos="0 0 -0.18">
          <joint name="knee" class="knee"/>
          <!-- The shank's mass and look span knee to ankle; its collision capsule stops 4 cm above the ankle, so
               that a firm flat-foot landing (the soles sink ~2.5 cm into the soft contact at ~650 N per foot) is not
               taken for the shank hitting the floor (PROPOSED: the real shank's lower end is the ankle pulley
               housing, narrower than the sole). -->
          <geom name="shank" class="leg_link" fromto="0 0 0 0 0 -0.30" size="0.025" mass="0.45" contype="0"
                conaffinity="0"/>
          <geom name="shank_collision" class="leg_link" fromto="0 0 0 0 0 -0.26" size="0.025" mass="0" group="3"/>
          <site name="gluteal_vastus_shank_insertion" class="relay" pos="-0.061 0 -0.052"/>
          <site name="rectus_femoris_shank_insertion" class="relay" pos="0.074 0 -0.058"/>
          <site name="gastrocnemius_shank_proximal" class="relay" pos="0.036 0 -0.050"/>
          <site name="gastrocnemius_shank_distal" class="relay" pos="-0.001 0 -0.243"/>
          <site name="iliopsoas_tibialis_shank_proximal" class="relay" pos="0.010 0 -0.102"/>
          <site name="iliopsoas_tibialis_shank_distal" class="relay" pos="-0.075 0 -0.020"/>

          <body name="foot" pos="0 0 -0.30">
            <joint name="ankle" class="ankle"/>
            <!-- Heel (calcaneus) protruding 0.05 m behind the ankle ([P] §III-A: "at the heel, the bone protrudes
                 from the joint"; length PROPOSED, envs_assets/README.md). -->
            <geom name="heel" class="leg_link" fromto="0 0 0 -0.05 0 -0.005" size="0.015" mass="0.05"/>
            <geom name="sole" class="foot_contact" fromto="-0.05 0 -0.02 0.185 0 -0.02" size="0.015" mass="0.25"/>
            <geom name="toe" class="foot_contact" type="sphere" pos="0.20 0 -0.02" size="0.015" mass="0.05"/>
            <site name="gastrocnemius_heel_insertion" class="relay" pos="-0.050 0 0.010"/>
            <site name="iliopsoas_tibialis_foot_insertion" class="relay" pos="0.039 0 0.015"/>
            <site name="toe" class="sensor_zone" pos="0.20 0 -0.02"/>
            <site name="sole_touch" class="touch_zone" fromto="-0.05 0 -0.02 0.20 0 -0.02"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <tendon>
    <!-- W1, hip + knee extensor: behind the hip, in front of the knee (gluteal / vastus path). -->
    <spatial name="gluteal_vastus" class="wire">
      <site site="gluteal_vastus_spool"/>
      <site site="gluteal_vastus_hip_relay"/>
      <site site="gluteal_vastus_thigh_proximal"/>
      <site site="gluteal_vastus_thigh_distal"/>
      <site site="gluteal_vastus_shank_insertion"/>
    </spatial>
    <!-- W2, hip flexor + knee extensor: in front of the hip and the knee (rectus femoris). -->
    <spatial name="rectus_femoris" class="wire">
      <site site="rectus_femoris_spool"/>
      <site site="rectus_femoris_hip_relay"/>
      <site site="rectus_femoris_thigh_proximal"/>
      <site site="rectus_femoris_thigh_distal"/>
      <site site="rectus_femoris_shank_insertion"/>
    </spatial>
    <!-- W3, three-joint extensor: behind the hip, over the knee, down the back of the shank to the heel
         (gastrocnemius / Achilles tendon, [P] §III-A). -->
    <spatial name="gastrocnemius" class="wire">
      <site site="gastrocnemius_spool"/>
      <site site="gastrocnemius_hip_relay"/>
      <site site="gastrocnemius_thigh_proximal"/>
      <site site="gastrocnemius_thigh_distal"/>
      <site site="gastrocnemius_shank_proximal"/>
      <site site="gastrocnemius_shank_distal"/>
      <site site="gastrocnemius_heel_insertion"/>
    </spatial>
    <!-- W4, three-joint flexor: in front of the hip, behind the knee, in front of the ankle
         (iliopsoas / tibialis anterior path). -->
    <spatial name="iliopsoas_tibialis" class="wire">
      <site site="iliopsoas_tibialis_spool"/>
      <site site="iliopsoas_tibialis_hip_relay"/>
      <site site="iliopsoas_tibialis_thigh_proximal"/>
      <site site="iliopsoas_tibialis_thigh_distal"/>
      <site site="iliopsoas_tibialis_shank_proximal"/>
      <site site="iliopsoas_tibialis_shank_distal"/>
      <site site="iliopsoas_tibialis_foot_insertion"/>
    </spatial>
  </tendon>

  <actuator>
    <dcmotor name="gluteal_vastus_module" class="wire_module" tendon="gluteal_vastus"/>
    <dcmotor name="rectus_femoris_module" class="wire_module" tendon="rectus_femoris"/>
    <dcmotor name="gastrocnemius_module" class="wire_module" tendon="gastrocnemius"/>
    <dcmotor name="iliopsoas_tibialis_module" class="wire_module" tendon="iliopsoas_tibialis"/>
  </actuator>

  <sensor>
    <touch name="foot_touch" site="sole_touch"/>
  </sensor>
</mujoco>
