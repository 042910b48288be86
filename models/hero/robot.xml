<mujoco model="hero2000">
  <!--
    HERO 2000-scale mobile manipulator for CS-HERO (robot only; see scene.xml).
    Dimensions and their sources: README.md beside this file.
    Frame: the base frame sits at the footprint centre on the floor, +x forward, z up.
  -->
  <compiler angle="radian" autolimits="true" meshdir="assets" texturedir="assets"/>

  <!-- Grasp physics after MuJoCo's "Preventing slip" advice (elliptic cones, impratio,
       implicitfast) and the Menagerie Franka hand; noslip stops slow creep and twist of
       light objects held by friction alone. Sleeping: a body at rest (the object on the
       floor before the hand reaches it) is not integrated until something touches it, which
       wakes it; 20-25 % less stepping time per attempt, the same grasp outcomes. -->
  <option timestep="0.002" integrator="implicitfast" cone="elliptic" impratio="10"
    noslip_iterations="2">
    <flag sleep="enable"/>
  </option>

  <default>
    <default class="hero">
      <joint armature="0.02" damping="0.5"/>
      <default class="visual">
        <geom type="box" contype="0" conaffinity="0" group="2" density="0"/>
      </default>
      <!-- Robot collision geoms touch the world and objects (contype 1) but never each
           other: contype 2 does not match conaffinity 1 of another robot geom. -->
      <!-- Bare robot parts (painted metal) are the least grippy surface: against an
           object MuJoCo takes the larger friction of the two geoms, so the object's
           own (hard-surface) coefficient applies. -->
      <default class="collision">
        <geom contype="2" conaffinity="1" group="3" density="0" friction="0.2 0.005 0.0001"/>
        <default class="pad">
          <!-- Stiff rubber finger pads. Their contacts with an object are explicit
               <pair>s added with the object (hero_sim.world.objects), which carry the
               rubber-against-material friction and condim 4 (resists twist about the
               pinch axis); the values here are the fallback for anything else. The
               contact time constant stays at twice the timestep. -->
          <geom type="box" friction="1 0.005 0.0001" condim="4"
            solref="0.004 1" solimp="0.95 0.99 0.001"/>
        </default>
      </default>
      <default class="base_slide">
        <joint type="slide" armature="0" damping="0"/>
        <position kp="20000" kv="2000" ctrlrange="-3 3"/>
      </default>
      <!-- Arm servos. Their torque limits come from HERO 2000's rated payload of about
           1 lb (4.45 N) at the pinch site: 1.5 x the payload's moment about each joint
           at full reach (README.md). The arm's own weight is carried by gravity
           compensation, so the limits bound what a payload may weigh: an overload
           sags the arm instead of lifting. -->
      <default class="arm">
        <joint type="hinge" axis="0 1 0"/>
        <position kp="600" kv="40" forcerange="-5.1 5.1"/>
        <default class="wrist">
          <joint armature="0.01" damping="0.1"/>
          <position kp="200" kv="6" forcerange="-0.9 0.9"/>
        </default>
      </default>
      <default class="finger">
        <joint type="slide" range="0 0.0445" armature="0.002" damping="1"
          solreflimit="0.004 1" solimplimit="0.95 0.99 0.001"/>
      </default>
      <site group="4" rgba="1 0.2 0.2 0.4"/>
    </default>
  </default>

  <asset>
    <material name="body_white" rgba="0.88 0.88 0.85 1"/>
    <material name="panel_black" rgba="0.12 0.12 0.13 1"/>
    <material name="wheel_grey" rgba="0.25 0.25 0.25 1"/>
    <material name="arm_grey" rgba="0.62 0.63 0.66 1"/>
    <material name="pad_rubber" rgba="0.15 0.15 0.15 1"/>
    <material name="sonar_gold" rgba="0.85 0.7 0.35 1"/>
    <mesh name="head_dome" file="head_dome.obj"/>
  </asset>

  <worldbody>
    <body name="base" childclass="hero">
      <joint name="base_x" class="base_slide" axis="1 0 0"/>
      <joint name="base_y" class="base_slide" axis="0 1 0"/>
      <joint name="base_yaw" type="hinge" axis="0 0 1" armature="0" damping="0"/>
      <!-- 22.5 x 16.5 in footprint; chassis bottom 3 cm above the floor so the
           kinematically placed base never rubs it. -->
      <inertial pos="-0.02 0 0.25" mass="33" diaginertia="1.6 2.1 1.5"/>
      <geom name="chassis" class="visual" size="0.2858 0.2096 0.13" pos="0 0 0.16"
        material="body_white"/>
      <geom name="chassis_col" class="collision" type="box" size="0.2858 0.2096 0.13"
        pos="0 0 0.16"/>
      <geom name="front_panel" class="visual" size="0.004 0.15 0.08" pos="0.2858 0 0.17"
        material="panel_black"/>
      <geom name="wheel_left" class="visual" type="cylinder" size="0.06 0.02"
        pos="0 0.185 0.06" zaxis="0 1 0" material="wheel_grey"/>
      <geom name="wheel_right" class="visual" type="cylinder" size="0.06 0.02"
        pos="0 -0.185 0.06" zaxis="0 1 0" material="wheel_grey"/>
      <geom name="torso" class="visual" type="cylinder" size="0.19 0.205" pos="-0.04 0 0.495"
        material="body_white"/>
      <geom name="torso_col" class="collision" type="cylinder" size="0.19 0.205"
        pos="-0.04 0 0.495"/>
      <!-- The head dome tops out at 0.823 m (32.4 in), HERO 2000's height. -->
      <geom name="head" class="visual" type="mesh" mesh="head_dome" pos="-0.04 0 0.70"
        material="body_white"/>
      <geom name="head_band" class="visual" type="cylinder" size="0.192 0.012"
        pos="-0.04 0 0.70" material="panel_black"/>

      <!-- Five-joint arm on the torso front, 0.45 m up: shoulder yaw and pitch, elbow,
           wrist pitch, wrist roll. The pitch joints turn about +y, so a positive angle
           tips the link downward. -->
      <body name="shoulder" pos="0.16 0 0.45" gravcomp="1">
        <inertial pos="0 0 0" mass="0.5" diaginertia="0.001 0.001 0.001"/>
        <joint name="shoulder_yaw" class="arm" axis="0 0 1" range="-1.75 1.75"/>
        <geom class="visual" type="cylinder" size="0.045 0.04" material="arm_grey"/>
        <body name="upper_arm" gravcomp="1">
          <inertial pos="0.16 0 0" mass="1.0" diaginertia="0.001 0.009 0.009"/>
          <joint name="shoulder_pitch" class="arm" range="-1.75 1.75"/>
          <geom class="visual" type="capsule" fromto="0 0 0 0.32 0 0" size="0.03"
            material="arm_grey"/>
          <geom class="collision" type="capsule" fromto="0.05 0 0 0.32 0 0" size="0.03"/>
          <body name="forearm" pos="0.32 0 0" gravcomp="1">
            <inertial pos="0.16 0 0" mass="0.8" diaginertia="0.001 0.007 0.007"/>
            <joint name="elbow" class="arm" range="-0.2 2.8"/>
            <geom class="visual" type="capsule" fromto="0 0 0 0.32 0 0" size="0.025"
              material="arm_grey"/>
            <geom class="collision" type="capsule" fromto="0.03 0 0 0.3 0 0" size="0.025"/>
            <body name="wrist" pos="0.32 0 0" gravcomp="1">
              <inertial pos="0.015 0 0" mass="0.3" diaginertia="0.0003 0.0003 0.0003"/>
              <joint name="wrist_pitch" class="wrist" range="-2.9 2.9"/>
              <geom class="visual" type="cylinder" size="0.028 0.03" zaxis="0 1 0"
                material="arm_grey"/>
              <body name="hand" pos="0.03 0 0" gravcomp="1">
                <inertial pos="0.025 0 0" mass="0.4" diaginertia="0.0006 0.0004 0.0006"/>
                <joint name="wrist_roll" class="wrist" axis="1 0 0" range="-3.2 3.2"/>
                <geom name="palm" class="visual" size="0.025 0.065 0.018" pos="0.025 0 0"
                  material="arm_grey"/>
                <geom name="palm_col" class="collision" type="box" size="0.025 0.065 0.018"
                  pos="0.025 0 0"/>
                <geom name="sonar_disc" class="visual" type="cylinder" size="0.018 0.003"
                  pos="0.051 0 0" zaxis="1 0 0" material="sonar_gold"/>
                <!-- Wrist sonar on the palm face, on the tool axis: its +z is the beam. -->
                <site name="sonar" pos="0.054 0 0" zaxis="1 0 0" size="0.008"/>
                <site name="pinch_site" pos="0.1 0 0" size="0.008"/>
                <!-- Parallel fingers: 0 to 44.5 mm each, 89 mm (3.5 in) fully open. -->
                <body name="left_finger" pos="0.05 0 0" gravcomp="1">
                  <inertial pos="0.04 0.01 0" mass="0.05" diaginertia="1e-5 4e-5 4e-5"/>
                  <joint name="finger_left" class="finger" axis="0 1 0"/>
                  <geom class="visual" size="0.04 0.005 0.012" pos="0.04 0.011 0"
                    material="arm_grey"/>
                  <geom class="collision" type="box" size="0.04 0.005 0.012"
                    pos="0.04 0.011 0"/>
                  <geom name="left_pad" class="pad" size="0.03 0.003 0.011" pos="0.05 0.003 0"
                    material="pad_rubber" group="3"/>
                  <geom class="visual" size="0.03 0.003 0.011" pos="0.05 0.003 0"
                    material="pad_rubber"/>
                  <!-- The finger's touch sensor covers the whole finger, pad and body. -->
                  <site name="left_pad_touch" type="box" size="0.042 0.0095 0.0135"
                    pos="0.04 0.008 0"/>
                </body>
                <body name="right_finger" pos="0.05 0 0" gravcomp="1">
                  <inertial pos="0.04 -0.01 0" mass="0.05" diaginertia="1e-5 4e-5 4e-5"/>
                  <joint name="finger_right" class="finger" axis="0 -1 0"/>
                  <geom class="visual" size="0.04 0.005 0.012" pos="0.04 -0.011 0"
                    material="arm_grey"/>
                  <geom class="collision" type="box" size="0.04 0.005 0.012"
                    pos="0.04 -0.011 0"/>
                  <geom name="right_pad" class="pad" size="0.03 0.003 0.011"
                    pos="0.05 -0.003 0" material="pad_rubber" group="3"/>
                  <geom class="visual" size="0.03 0.003 0.011" pos="0.05 -0.003 0"
                    material="pad_rubber"/>
                  <site name="right_pad_touch" type="box" size="0.042 0.0095 0.0135"
                    pos="0.04 -0.008 0"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <tendon>
    <!-- Length = mean finger opening, so the gripper command is metres per finger. -->
    <fixed name="grip">
      <joint joint="finger_left" coef="0.5"/>
      <joint joint="finger_right" coef="0.5"/>
    </fixed>
  </tendon>

  <equality>
    <joint name="finger_coupling" joint1="finger_left" joint2="finger_right"
      solref="0.004 1" solimp="0.95 0.99 0.001"/>
  </equality>

  <actuator>
    <!-- The base is held where it was placed (it moves kinematically between
         procedures, or physically by moving these set points). -->
    <position name="base_x" class="base_slide" joint="base_x"/>
    <position name="base_y" class="base_slide" joint="base_y"/>
    <position name="base_yaw" joint="base_yaw" kp="5000" kv="300" ctrlrange="-100 100"/>
    <position name="shoulder_yaw" class="arm" joint="shoulder_yaw" ctrlrange="-1.75 1.75"/>
    <position name="shoulder_pitch" class="arm" joint="shoulder_pitch" ctrlrange="-1.75 1.75"/>
    <position name="elbow" class="arm" joint="elbow" kp="500" forcerange="-3 3"
      ctrlrange="-0.2 2.8"/>
    <position name="wrist_pitch" class="wrist" joint="wrist_pitch" ctrlrange="-2.9 2.9"/>
    <position name="wrist_roll" class="wrist" joint="wrist_roll" kp="50" kv="1.5"
      ctrlrange="-3.2 3.2"/>
    <!-- One stiff, force-limited servo on the tendon (per-finger opening, m). The grasp
         controller ramps the command at a finite closing speed to 10 mm past closed
         and lowers the force limit to twice the commanded grip force per pad (the
         tendon's 0.5 coefficients halve it onto each finger), like a current-limited
         gripper motor: once the pads touch, the servo saturates and the squeeze is the
         commanded force whatever the object's width. +-40 N (20 N per pad) is the
         motor's maximum. biastype affine makes it a servo, not a motor. -->
    <general name="gripper" tendon="grip" ctrlrange="-0.01 0.0445" forcerange="-40 40"
      gaintype="fixed" biastype="affine" gainprm="4000 0 0" biasprm="0 -4000 -40"/>
  </actuator>

  <sensor>
    <touch name="left_pad_touch" site="left_pad_touch"/>
    <touch name="right_pad_touch" site="right_pad_touch"/>
  </sensor>

  <keyframe>
    <!-- Parked 1 m behind the origin facing +x, arm folded up, fingers half open. -->
    <key name="home"
      qpos="-1 0 0  0 -0.6 2.2 0.9 0  0.02 0.02"
      ctrl="-1 0 0  0 -0.6 2.2 0.9 0  0.02"/>
  </keyframe>
</mujoco>
