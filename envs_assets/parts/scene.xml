<!-- The world around the robot: floor, light, sky (MuJoCo Menagerie habit: the robot files have no floor). -->
<mujoco>
  <visual>
    <global offwidth="640" offheight="480"/>
    <headlight ambient="0.4 0.4 0.4" diffuse="0.6 0.6 0.6"/>
    <quality shadowsize="2048"/>
  </visual>
  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.4 0.6 0.8" rgb2="0 0 0" width="256" height="256"/>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.25 0.3 0.35" rgb2="0.35 0.4 0.45" width="300"
             height="300" mark="edge" markrgb="0.8 0.8 0.8"/>
    <material name="grid" texture="grid" texrepeat="1 1" texuniform="true" reflectance="0.1"/>
  </asset>
  <worldbody>
    <light name="sun" pos="0 0 4" dir="0 0 -1" directional="true"/>
    <!-- Touches the robot through the explicit pairs of parts/contacts.xml only (contype / conaffinity 0). A geom
         added to the scene (an obstacle, terrain) touches the robot only once it has pairs of its own with the
         robot's geoms, listed there. -->
    <geom name="floor" type="plane" size="0 0 0.05" material="grid" contype="0" conaffinity="0" condim="3"
          friction="1.0 0.005 0.0001" solref="0.0005 1"/>
  </worldbody>
</mujoco>
