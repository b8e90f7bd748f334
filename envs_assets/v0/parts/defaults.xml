<!--
  Default classes shared by every part of the kangaroo robot (included by leg.xml, tail.xml and common.xml).
  One class per joint family, a visual and a collision class, the relay-site and wire classes, and the wire module.
-->
<mujoco>
  <default>
    <default class="kangaroo">
      <!-- Robot geoms collide with the floor only (contype 2 & floor conaffinity 1 = 0, floor contype 1 &
           robot conaffinity 1 = 1): no self-collision between legs, tail and torso. -->
      <geom contype="2" conaffinity="1" condim="3" friction="1.0 0.005 0.0001" rgba="0.75 0.72 0.66 1"/>
      <joint damping="0.1" armature="0.0005"/>
      <site group="4" size="0.006" rgba="1 0.5 0 1"/>

      <default class="hip">
        <!-- [PROPOSED, envs_assets/README.md] kangaroo-like Z leg; + = extension (thigh back). -->
        <joint type="hinge" axis="0 1 0" range="-2.0 0.6"/>
      </default>
      <default class="knee">
        <!-- 0 = straight, flexion negative; axis -y so that + is extension of a forward-pointing knee. -->
        <joint type="hinge" axis="0 -1 0" range="-2.6 0"/>
      </default>
      <default class="ankle">
        <!-- + = plantarflexion (heel up, toe down). -->
        <joint type="hinge" axis="0 1 0" range="-1.2 1.5"/>
      </default>
      <default class="tail_joint">
        <!-- [P] table "Physical parameters used in tail simulation": 10 Nm/rad springs, +-30 deg limits.
             damping 0.05 N m s/rad PROPOSED: the hardware's tension springs and bearings are lightly damped. -->
        <joint type="hinge" axis="0 1 0" stiffness="10" springref="0" range="-0.5235988 0.5235988"
               damping="0.05" armature="0"/>
      </default>

      <default class="leg_link">
        <geom type="capsule" rgba="0.30 0.32 0.36 1"/>
      </default>
      <default class="foot_contact">
        <!-- Sole capsule + toe sphere; friction 1.0 (rubber sole on a floor, PROPOSED, envs_assets/README.md). -->
        <geom type="capsule" friction="1.0 0.005 0.0001" rgba="0.15 0.15 0.15 1" priority="1"/>
      </default>
      <default class="tail_link">
        <geom type="capsule" size="0.02" rgba="0.55 0.42 0.30 1"/>
      </default>
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" density="0" mass="0"/>
      </default>

      <default class="spool">
        <site type="sphere" size="0.012" rgba="0.1 0.6 0.9 1" group="3"/>
      </default>
      <default class="relay">
        <site type="sphere" size="0.006" rgba="0.9 0.6 0.1 1" group="3"/>
      </default>
      <default class="sensor_zone">
        <site type="sphere" size="0.005" group="4"/>
      </default>
      <default class="touch_zone">
        <!-- A little larger than the contact geom, so that the touch sensor sees its contacts. -->
        <site type="capsule" size="0.022" group="4" rgba="0 1 0 0.2"/>
      </default>

      <default class="wire">
        <!-- Wire tendon. actuatorfrcrange 0..500 N makes the wire unilateral: the module can pull, never push
             (without it the back-EMF term pushes above the no-load speed; envs_assets/README.md).
             frictionloss: relay-pulley friction, 3.5 N per wire: CALIBRATED within the PROPOSED 2-5 N range
             (needle-bearing pulleys, [P] §V-A; envs_assets/README.md) on the single-jump replica
             (envs_assets/README.md step 7, envs_assets/tools/calibrate_single_jump.py). -->
        <tendon width="0.002" rgba="0.85 0.15 0.15 1" actuatorfrcrange="0 500" frictionloss="3.5"/>
      </default>
      <default class="wire_module">
        <!-- Direct-drive wire module ([P] §V-A: T-Motor U8Lite L KV95, 40 A peak, 50 V), all in the motor's own
             units: ctrl = commanded motor torque (N m) = commanded tension x spool radius.
               motorconst Kt = Ke = 60/(2 pi 95) = 0.1005 N m/A
               resistance 0.15 ohm            PROPOSED (KV95 not published; siblings 0.13-0.23 ohm)
               saturation: 40 A               [P] §V-A driver peak current
               controller Vmax = 50 V         [P] §V-A supply; the current-controlled driver (input ff)
               gear -124.4 = -1/r, r = 8.04 mm: 40 A x Kt / r = 500 N, [P] §V-A maximum tension;
                            negative so that positive torque SHORTENS the wire
               armature 2.6e-4 kg m^2         rotor inertia, CALIBRATED on the single-jump replica within the
                                              PROPOSED 1.6-2.6e-4 range of an 87 mm outrunner (envs_assets/README.md);
                                              felt along the wire as J / r^2 = 4.0 kg (envs_assets/README.md step 7)
             ctrlrange 0..4.02 N m = 0..500 N: the module pulls only. -->
        <dcmotor gear="-124.4" input="ff" motorconst="0.1005 0.1005" resistance="0.15" saturation="0 40 0"
                 controller="0 0 0 0 0 50" armature="2.6e-4" ctrlrange="0 4.02"/>
      </default>
    </default>
  </default>
</mujoco>
