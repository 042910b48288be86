<mujoco model="hero2000 scene">
  <!-- The CS-HERO laboratory: a 6 x 6 m room with a floor, walls, light, a waste box
       and the ceiling camera. The object under study is added at the origin by
       hero_sim.world.scene.World. -->
  <include file="robot.xml"/>

  <statistic center="0 0 0.4" extent="2.5"/>

  <visual>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3" specular="0 0 0"/>
    <rgba haze="0.15 0.25 0.35 1"/>
    <global azimuth="150" elevation="-25"/>
  </visual>

  <default>
    <default class="static">
      <!-- Static world: group 0, seen by the sonar, collides with robot and objects.
           priority 1 makes its stiff contacts win against any object's, so a falling
           object does not sink into the floor (time constant 2x the timestep). -->
      <geom group="0" contype="1" conaffinity="1" priority="1" friction="1 0.005 0.0001"
        solref="0.004 1" solimp="0.95 0.99 0.001"/>
      <default class="room">
        <geom type="box" rgba="0.8 0.78 0.72 1"/>
      </default>
    </default>
  </default>

  <asset>
    <!-- Menagerie's gradient skybox at 1/8 of its 512 x 3072: MuJoCo builds the texture at
         every compile, and at full size that took 14 of 15 ms of each object's compile. -->
    <texture type="skybox" builtin="gradient" rgb1="0.3 0.5 0.7" rgb2="0 0 0" width="64"
      height="384"/>
    <texture type="2d" name="groundplane" builtin="checker" mark="edge" rgb1="0.2 0.3 0.4"
      rgb2="0.1 0.2 0.3" markrgb="0.8 0.8 0.8" width="300" height="300"/>
    <material name="groundplane" texture="groundplane" texuniform="true" texrepeat="5 5"
      reflectance="0.2"/>
    <material name="cardboard_dark" rgba="0.55 0.42 0.28 1"/>
  </asset>

  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" directional="true"/>
    <!-- The floor is a thick box, not a plane: with stiff contacts MuJoCo 4.0.1's
         plane-cylinder collider makes upright cylinders hop at some yaw angles. -->
    <geom name="floor" class="static" type="box" size="3 3 0.05" pos="0 0 -0.05"
      material="groundplane"/>

    <!-- Room walls 3 m from the centre, 1.2 m high, 5 cm thick. -->
    <geom name="wall_east" class="room" size="0.025 3.05 0.6" pos="3.025 0 0.6"/>
    <geom name="wall_west" class="room" size="0.025 3.05 0.6" pos="-3.025 0 0.6"/>
    <geom name="wall_north" class="room" size="3.0 0.025 0.6" pos="0 3.025 0.6"/>
    <geom name="wall_south" class="room" size="3.0 0.025 0.6" pos="0 -3.025 0.6"/>

    <!-- Waste box: an open 16 x 16 x 14 in bin in the north-west corner. -->
    <body name="waste_box" pos="-2.2 2.2 0">
      <geom name="waste_box_bottom" class="room" size="0.2 0.2 0.005" pos="0 0 0.005"
        material="cardboard_dark"/>
      <geom name="waste_box_wall_e" class="room" size="0.005 0.2 0.175" pos="0.195 0 0.175"
        material="cardboard_dark"/>
      <geom name="waste_box_wall_w" class="room" size="0.005 0.2 0.175" pos="-0.195 0 0.175"
        material="cardboard_dark"/>
      <geom name="waste_box_wall_n" class="room" size="0.19 0.005 0.175" pos="0 0.195 0.175"
        material="cardboard_dark"/>
      <geom name="waste_box_wall_s" class="room" size="0.19 0.005 0.175" pos="0 -0.195 0.175"
        material="cardboard_dark"/>
      <site name="waste_drop" pos="0 0 0.5" size="0.02" group="4"/>
    </body>

    <!-- Ceiling camera: looks straight down over the whole room (the paper's fish-eye
         camera; vision here is a ray grid, so the camera is for viewing and rendering). -->
    <camera name="overhead" pos="0 0 3.2" xyaxes="1 0 0 0 1 0" fovy="90"/>
  </worldbody>
</mujoco>
