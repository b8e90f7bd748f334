<!--
  Default classes shared by every part of the kangaroo robot (included by leg.xml, tail.xml and common.xml).
  One class per joint family, a visual and a collision class, the relay and module-exit sites, the spool, the
  wire and the wire module.
-->
<mujoco>
  <default>
    <default class="kangaroo">
      <!-- Robot geoms collide with the floor only, through the explicit pairs of parts/contacts.xml (contype and
           conaffinity 0: no self-collision between legs, tail and torso, and no broad phase, which the dynamic
           filter cost on every step: 3-6 % of mj_step, envs_assets/README.md step 9). The pairs' contact
           parameters are the <pair> default below; a geom's own friction and solref are not used for its contacts. -->
      <!-- Hard contacts and stops: solref time constant 0.5 ms = the physics step, the stiffest the step resolves
           (with the option's refsafe flag off, parts/common.xml). MuJoCo's default 20 ms let a joint run 0.7 rad
           past its stop and a toe sink 50 mm into the floor (envs_assets/README.md, step 8). -->
      <geom contype="0" conaffinity="0" condim="3" friction="1.0 0.005 0.0001" rgba="0.75 0.72 0.66 1"
            solref="0.0005 1"/>
      <joint damping="0.1" armature="0.0005" solreflimit="0.0005 1"/>
      <!-- Robot-floor contact (parts/contacts.xml): what the dynamic contacts of geoms with friction "1.0 0.005
           0.0001" and solref 0.5 ms gave (MuJoCo mixes two geoms' friction by their maximum), written out. -->
      <pair condim="3" friction="1.0 1.0 0.005 0.0001 0.0001" solref="0.0005 1"/>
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
             damping 0.2 N m s/rad PROPOSED: the whole tail's bending mode stays lightly damped (damping ratio ~0.1 at
             ~1.8 Hz), while a light tip link, which 500 N whips at 150 rad/s into its stop, is slowed enough for the
             0.5 ms step to hold the stop within about 0.05 rad under adversarial actions (0.05 N m s/rad, -v0's guess,
             let it pass further; envs_assets/README.md step 8). -->
        <joint type="hinge" axis="0 1 0" stiffness="10" springref="0" range="-0.5235988 0.5235988"
               damping="0.2" armature="0"/>
      </default>

      <default class="leg_link">
        <geom type="capsule" rgba="0.30 0.32 0.36 1"/>
      </default>
      <default class="foot_contact">
        <!-- Sole capsule + toe sphere; friction 1.0 (a rubber sole on a floor, PROPOSED). As hard as the rest
             (solref 0.5 ms): the sole's rubber is a few mm thick and its compliance is not modelled; a softer
             contact (1-1.5 ms, a rubber pad's ~4e6 N/m under a 9 kg foot load) let a toe whipped into the floor at
             16 m/s by adversarial tensions sink 10-13 mm (envs_assets/README.md step 8). priority 1: the sole's
             friction, not an average with the floor's, sets the foot contact. -->
        <geom type="capsule" friction="1.0 0.005 0.0001" rgba="0.15 0.15 0.15 1" priority="1"/>
      </default>
      <default class="tail_link">
        <geom type="capsule" size="0.02" rgba="0.55 0.42 0.30 1"/>
      </default>
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" density="0" mass="0"/>
      </default>

      <default class="module_exit">
        <!-- Where a wire leaves its module: the module's exit pulley, a fixed point of the torso. -->
        <site type="sphere" size="0.010" rgba="0.1 0.6 0.9 1" group="3"/>
      </default>
      <default class="wire_spool">
        <!-- The spool of a wire module (parts/modules.xml): a drum of the spool radius on a hinge along the torso's
             lateral axis, angle + = winding in. Its inertia is the rotor's (the module's dcmotor armature, 2.5 kg
             along the wire); frictionloss is the relay pulleys' friction along the wire, 2.0 N x the 8.04 mm radius:
             CALIBRATED within the PROPOSED 2-5 N (needle-bearing pulleys, [P] §V-A) on the single-jump replica
             (envs_assets/README.md step 7). actuatorfrcrange: the motor pulls, never pushes (its back-EMF term would
             push above the no-load speed). -->
        <joint type="hinge" axis="0 1 0" damping="0" armature="0" limited="false" frictionloss="0.016077"
               actuatorfrcrange="0 4.021"/>
        <geom type="cylinder" zaxis="0 1 0" contype="0" conaffinity="0" group="3" mass="1e-4"
              rgba="0.1 0.6 0.9 1"/>
        <site type="sphere" size="0.002" rgba="0.1 0.6 0.9 1" group="3"/>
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
        <!-- A wire: a cable from its spool through the relay pulleys to its insertion (parts/wires.xml gives each
             its springlength "0 L", stiffness EA / length and damping: pull-only, zero when slack, MuJoCo >= 4.1). -->
        <tendon width="0.002" rgba="0.85 0.15 0.15 1"/>
      </default>
      <default class="wire_module">
        <!-- Direct-drive wire module ([P] §V-A: T-Motor U8Lite L KV95, 40 A peak, 50 V) on its spool joint, in the
             motor's own units: ctrl = commanded motor torque (N m) = commanded tension x spool radius.
               motorconst Kt = Ke = 60/(2 pi 95) = 0.1005 N m/A
               resistance 0.15 ohm            PROPOSED (KV95 not published; siblings 0.13-0.23 ohm)
               saturation: 40 A               [P] §V-A driver peak current
               controller Vmax = 50 V         [P] §V-A supply; the current-controlled driver (input ff)
               on the drum's hinge (gear 1, parts/modules.xml) of radius r = 8.04 mm: 40 A x Kt / r = 500 N,
                            [P] §V-A maximum tension; positive torque winds the wire in
               armature 1.6e-4 kg m^2         rotor inertia, CALIBRATED on the single-jump replica within the
                                              PROPOSED 1.6-2.6e-4 range of an 87 mm outrunner; felt along the wire as
                                              J / r^2 = 2.5 kg (envs_assets/README.md step 7)
             ctrlrange 0..4.02 N m = 0..500 N: the module pulls only. -->
        <dcmotor gear="1" input="ff" motorconst="0.1005 0.1005" resistance="0.15" saturation="0 40 0"
                 controller="0 0 0 0 0 50" armature="1.6e-4" ctrlrange="0 4.02"/>
      </default>
    </default>
  </default>
</mujoco>
