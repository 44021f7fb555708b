<!-- lingo's quadruped, written for this project from published figures of
     mid-size quadrupeds (Unitree A1 / Go1 class): a 0.5 m torso of 9 kg,
     0.2 m thighs and calves, 3 position-controlled joints per leg with
     33 N·m torque limits (A1's hip and knee motors are rated 33.5 N·m).
     Standing, the torso is about 0.3 m above the ground; with the hind legs
     straight and the torso upright its centre is about 0.65 m up. -->
<mujoco model="lingo-quadruped">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" integrator="implicitfast"/>
  <!-- For `lingo mpc --video` only: the light's shadow map covers the
       scene around the robot, at a resolution that keeps the floor clean. -->
  <statistic extent="2"/>
  <visual><quality shadowsize="4096"/></visual>
  <size nconmax="100"/>

  <default>
    <joint damping="0.3" armature="0.01"/>
    <geom condim="3" friction="0.9 0.02 0.01" contype="0" conaffinity="0"/>
    <position kp="60" forcerange="-33 33"/>
    <default class="foot">
      <geom type="sphere" size="0.022" contype="1" conaffinity="1" condim="3"/>
    </default>
    <default class="body">
      <geom contype="1" conaffinity="1"/>
    </default>
  </default>

  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="30 30 0.1" contype="1" conaffinity="1" rgba="0.8 0.8 0.8 1"/>
    <body name="torso" pos="0 0 0.32">
      <freejoint name="root"/>
      <geom name="torso" class="body" type="box" size="0.25 0.09 0.05" mass="9"/>
      <site name="torso" pos="0 0 0"/>
      <!-- front_left -->
      <body name="front_left_hip" pos="0.2 0.09 0">
        <joint name="front_left_abduction" axis="1 0 0" range="-0.8 0.8"/>
        <geom type="capsule" fromto="0 0 0 0 0.05 0" size="0.035" mass="0.6"/>
        <body name="front_left_thigh" pos="0 0.06 0">
          <joint name="front_left_hip" axis="0 1 0" range="-1.2 3.1"/>
          <geom type="capsule" fromto="0 0 0 0 0 -0.2" size="0.022" mass="1.0"/>
          <body name="front_left_calf" pos="0 0 -0.2">
            <joint name="front_left_knee" axis="0 1 0" range="-2.7 -0.3"/>
            <geom type="capsule" fromto="0 0 0 0 0 -0.2" size="0.016" mass="0.2"/>
            <geom name="front_left_foot" class="foot" pos="0 0 -0.2" mass="0.05"/>
            <site name="front_left_foot" pos="0 0 -0.2"/>
          </body>
        </body>
      </body>
      <!-- front_right -->
      <body name="front_right_hip" pos="0.2 -0.09 0">
        <joint name="front_right_abduction" axis="1 0 0" range="-0.8 0.8"/>
        <geom type="capsule" fromto="0 0 0 0 -0.05 0" size="0.035" mass="0.6"/>
        <body name="front_right_thigh" pos="0 -0.06 0">
          <joint name="front_right_hip" axis="0 1 0" range="-1.2 3.1"/>
          <geom type="capsule" fromto="0 0 0 0 0 -0.2" size="0.022" mass="1.0"/>
          <body name="front_right_calf" pos="0 0 -0.2">
            <joint name="front_right_knee" axis="0 1 0" range="-2.7 -0.3"/>
            <geom type="capsule" fromto="0 0 0 0 0 -0.2" size="0.016" mass="0.2"/>
            <geom name="front_right_foot" class="foot" pos="0 0 -0.2" mass="0.05"/>
            <site name="front_right_foot" pos="0 0 -0.2"/>
          </body>
        </body>
      </body>
      <!-- back_left -->
      <body name="back_left_hip" pos="-0.2 0.09 0">
        <joint name="back_left_abduction" axis="1 0 0" range="-0.8 0.8"/>
        <geom type="capsule" fromto="0 0 0 0 0.05 0" size="0.035" mass="0.6"/>
        <body name="back_left_thigh" pos="0 0.06 0">
          <joint name="back_left_hip" axis="0 1 0" range="-1.2 3.1"/>
          <geom type="capsule" fromto="0 0 0 0 0 -0.2" size="0.022" mass="1.0"/>
          <body name="back_left_calf" pos="0 0 -0.2">
            <joint name="back_left_knee" axis="0 1 0" range="-2.7 -0.3"/>
            <geom type="capsule" fromto="0 0 0 0 0 -0.2" size="0.016" mass="0.2"/>
            <geom name="back_left_foot" class="foot" pos="0 0 -0.2" mass="0.05"/>
            <site name="back_left_foot" pos="0 0 -0.2"/>
          </body>
        </body>
      </body>
      <!-- back_right -->
      <body name="back_right_hip" pos="-0.2 -0.09 0">
        <joint name="back_right_abduction" axis="1 0 0" range="-0.8 0.8"/>
        <geom type="capsule" fromto="0 0 0 0 -0.05 0" size="0.035" mass="0.6"/>
        <body name="back_right_thigh" pos="0 -0.06 0">
          <joint name="back_right_hip" axis="0 1 0" range="-1.2 3.1"/>
          <geom type="capsule" fromto="0 0 0 0 0 -0.2" size="0.022" mass="1.0"/>
          <body name="back_right_calf" pos="0 0 -0.2">
            <joint name="back_right_knee" axis="0 1 0" range="-2.7 -0.3"/>
            <geom type="capsule" fromto="0 0 0 0 0 -0.2" size="0.016" mass="0.2"/>
            <geom name="back_right_foot" class="foot" pos="0 0 -0.2" mass="0.05"/>
            <site name="back_right_foot" pos="0 0 -0.2"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <position name="front_left_abduction" joint="front_left_abduction" ctrlrange="-0.8 0.8"/>
    <position name="front_left_hip" joint="front_left_hip" ctrlrange="-1.2 3.1"/>
    <position name="front_left_knee" joint="front_left_knee" ctrlrange="-2.7 -0.3"/>
    <position name="back_left_abduction" joint="back_left_abduction" ctrlrange="-0.8 0.8"/>
    <position name="back_left_hip" joint="back_left_hip" ctrlrange="-1.2 3.1"/>
    <position name="back_left_knee" joint="back_left_knee" ctrlrange="-2.7 -0.3"/>
    <position name="front_right_abduction" joint="front_right_abduction" ctrlrange="-0.8 0.8"/>
    <position name="front_right_hip" joint="front_right_hip" ctrlrange="-1.2 3.1"/>
    <position name="front_right_knee" joint="front_right_knee" ctrlrange="-2.7 -0.3"/>
    <position name="back_right_abduction" joint="back_right_abduction" ctrlrange="-0.8 0.8"/>
    <position name="back_right_hip" joint="back_right_hip" ctrlrange="-1.2 3.1"/>
    <position name="back_right_knee" joint="back_right_knee" ctrlrange="-2.7 -0.3"/>
  </actuator>

  <keyframe>
    <!-- standing: hips 0.8 rad, knees -1.6 rad puts each foot under its hip -->
    <key name="stand" qpos="0 0 0.30 1 0 0 0
                             0 0.8 -1.6  0 0.8 -1.6  0 0.8 -1.6  0 0.8 -1.6"
         ctrl="0 0.8 -1.6  0 0.8 -1.6  0 0.8 -1.6  0 0.8 -1.6"/>
  </keyframe>
</mujoco>
