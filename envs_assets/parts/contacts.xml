<!--
  Every contact the robot can make: its collision geoms against the floor, as explicit pairs (the contact
  parameters are the "kangaroo" class's <pair> default, parts/defaults.xml). The robot has no self-collision.
  Explicit pairs rather than contype/conaffinity filtering: MuJoCo then skips the broad phase, 3-6 % of an mj_step
  with the same contacts (envs_assets/README.md step 9). A new collision geom of the robot, or an obstacle added
  to the scene, needs its pairs here.
-->
<mujoco>
  <contact>
    <pair class="kangaroo" geom1="floor" geom2="torso"/>
    <pair class="kangaroo" geom1="floor" geom2="front_leg_left"/>
    <pair class="kangaroo" geom1="floor" geom2="front_leg_right"/>
    <pair class="kangaroo" geom1="floor" geom2="left_thigh"/>
    <pair class="kangaroo" geom1="floor" geom2="left_shank_collision"/>
    <pair class="kangaroo" geom1="floor" geom2="left_heel"/>
    <pair class="kangaroo" geom1="floor" geom2="left_sole"/>
    <pair class="kangaroo" geom1="floor" geom2="left_toe"/>
    <pair class="kangaroo" geom1="floor" geom2="right_thigh"/>
    <pair class="kangaroo" geom1="floor" geom2="right_shank_collision"/>
    <pair class="kangaroo" geom1="floor" geom2="right_heel"/>
    <pair class="kangaroo" geom1="floor" geom2="right_sole"/>
    <pair class="kangaroo" geom1="floor" geom2="right_toe"/>
    <pair class="kangaroo" geom1="floor" geom2="tail_link1"/>
    <pair class="kangaroo" geom1="floor" geom2="tail_link2"/>
    <pair class="kangaroo" geom1="floor" geom2="tail_link3"/>
    <pair class="kangaroo" geom1="floor" geom2="tail_link4"/>
    <pair class="kangaroo" geom1="floor" geom2="tail_link5"/>
    <pair class="kangaroo" geom1="floor" geom2="tail_link6"/>
    <pair class="kangaroo" geom1="floor" geom2="tail_link7"/>
    <pair class="kangaroo" geom1="floor" geom2="tail_link8"/>
  </contact>
</mujoco>
