<!-- lingo's dexterous manipulator, written for this project: a 7-DoF arm
     with the Franka Emika Panda's segment lengths (0.333, 0.316, 0.0825,
     0.384, 0.088 and 0.107 m flange), joint limits and torque limits
     (87 N·m on joints 1-4, 12 N·m on 5-7), and a five-fingered hand of 20
     joints (four per finger: abduction and three flexions; four for the
     thumb) with human-hand proportions. The arm and hand are gravity
     compensated, as the Panda's controller and a Shadow-style hand are.
     The table top is 0.25 m above the floor; heights in tasks are above the
     floor. Objects: apple, banana, box, bowl; a drawer on a slide joint and
     a faucet valve on a hinge, each with a handle. -->
<mujoco model="lingo-manipulator">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" integrator="implicitfast" cone="elliptic" impratio="5"/>

  <default>
    <geom condim="4" friction="1 0.02 0.002" solref="0.005 1"/>
    <joint damping="2" armature="0.1"/>
    <default class="arm">
      <position kp="400" kv="40"/>
    </default>
    <default class="finger">
      <joint damping="0.05" armature="0.001"/>
      <!-- inheritrange: each finger's control range is its joint's range,
           which is also the range the planner samples in -->
      <position kp="3" forcerange="-2 2" inheritrange="1"/>
    </default>
    <!-- Arm and hand geoms are contype 2 and collide only with conaffinity-1
         geoms: the table, the objects and the furniture, never each other.
         Self-contacts (the base against link 1, link 5 against link 7,
         neighbouring fingers) cost collision checks and constraint rows at
         every step and do nothing a reward asks for. -->
    <default class="phalanx">
      <geom contype="2" conaffinity="1" type="capsule" mass="0.02" condim="6" friction="1.2 0.02 0.002"/>
    </default>
    <default class="link">
      <geom contype="2" conaffinity="1" type="capsule" mass="1"/>
    </default>
  </default>

  <worldbody>
    <light pos="0.5 0 2" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="5 5 0.1" rgba="0.8 0.8 0.8 1"/>
    <geom name="table" type="box" pos="0.45 0 0.125" size="0.45 0.6 0.125" rgba="0.6 0.45 0.3 1"/>
    <site name="rest_position" pos="0.35 0 0.65" size="0.01"/>

    <body name="base" pos="0 0 0.25">
      <geom class="link" fromto="0 0 0 0 0 0.2" size="0.06" mass="4"/>
      <body name="link1" pos="0 0 0.333" gravcomp="1">
        <joint name="joint1" axis="0 0 1"/>
        <geom class="link" fromto="0 0 -0.12 0 0 0" size="0.06" mass="4.97"/>
        <body name="link2" gravcomp="1">
          <joint name="joint2" axis="0 1 0"/>
          <geom class="link" fromto="0 0 0 0 0 0.2" size="0.06" mass="0.65"/>
          <body name="link3" pos="0 0 0.316" gravcomp="1">
            <joint name="joint3" axis="0 0 1"/>
            <geom class="link" fromto="0 0 -0.1 0 0 0" size="0.055" mass="3.23"/>
            <body name="link4" pos="0.0825 0 0" gravcomp="1">
              <joint name="joint4" axis="0 -1 0"/>
              <geom class="link" fromto="0 0 0 -0.0825 0 0.2" size="0.055" mass="3.59"/>
              <body name="link5" pos="-0.0825 0 0.384" gravcomp="1">
                <joint name="joint5" axis="0 0 1"/>
                <geom class="link" fromto="0 0 -0.2 0 0 0" size="0.05" mass="1.23"/>
                <body name="link6" gravcomp="1">
                  <joint name="joint6" axis="0 -1 0"/>
                  <geom class="link" fromto="0 0 0 0.088 0 0" size="0.045" mass="1.67"/>
                  <body name="link7" pos="0.088 0 0" gravcomp="1">
                    <joint name="joint7" axis="0 0 -1"/>
                    <geom class="link" fromto="0 0 0 0 0 -0.06" size="0.04" mass="0.74"/>
                    <body name="hand" pos="0 0 -0.107" gravcomp="1">
                      <geom name="palm" contype="2" conaffinity="1" type="box" pos="0 0 -0.045" size="0.015 0.048 0.045" mass="0.4"/>
                      <site name="palm" pos="0.03 0 -0.07" size="0.01"/>
                <body name="index_proximal" pos="0 0.033 -0.085">
                  <joint name="index_abduction" axis="1 0 0" range="-0.3 0.3" class="finger"/>
                  <joint name="index_mcp" axis="0 -1 0" range="-0.2 1.6" class="finger"/>
                  <geom class="phalanx" fromto="0 0 0 0 0 -0.045" size="0.0095"/>
                  <body name="index_middle" pos="0 0 -0.045">
                    <joint name="index_pip" axis="0 -1 0" range="0 1.7" class="finger"/>
                    <geom class="phalanx" fromto="0 0 0 0 0 -0.028" size="0.009"/>
                    <body name="index_distal" pos="0 0 -0.028">
                      <joint name="index_dip" axis="0 -1 0" range="0 1.4" class="finger"/>
                      <geom class="phalanx" fromto="0 0 0 0 0 -0.02" size="0.0085"/>
                      <site name="index_tip" pos="0 0 -0.026000000000000002" size="0.006"/>
                    </body>
                  </body>
                </body>
                <body name="middle_proximal" pos="0 0.011 -0.085">
                  <joint name="middle_abduction" axis="1 0 0" range="-0.3 0.3" class="finger"/>
                  <joint name="middle_mcp" axis="0 -1 0" range="-0.2 1.6" class="finger"/>
                  <geom class="phalanx" fromto="0 0 0 0 0 -0.048" size="0.0095"/>
                  <body name="middle_middle" pos="0 0 -0.048">
                    <joint name="middle_pip" axis="0 -1 0" range="0 1.7" class="finger"/>
                    <geom class="phalanx" fromto="0 0 0 0 0 -0.03" size="0.009"/>
                    <body name="middle_distal" pos="0 0 -0.03">
                      <joint name="middle_dip" axis="0 -1 0" range="0 1.4" class="finger"/>
                      <geom class="phalanx" fromto="0 0 0 0 0 -0.021" size="0.0085"/>
                      <site name="middle_tip" pos="0 0 -0.027000000000000003" size="0.006"/>
                    </body>
                  </body>
                </body>
                <body name="ring_proximal" pos="0 -0.011 -0.085">
                  <joint name="ring_abduction" axis="1 0 0" range="-0.3 0.3" class="finger"/>
                  <joint name="ring_mcp" axis="0 -1 0" range="-0.2 1.6" class="finger"/>
                  <geom class="phalanx" fromto="0 0 0 0 0 -0.045" size="0.0095"/>
                  <body name="ring_middle" pos="0 0 -0.045">
                    <joint name="ring_pip" axis="0 -1 0" range="0 1.7" class="finger"/>
                    <geom class="phalanx" fromto="0 0 0 0 0 -0.028" size="0.009"/>
                    <body name="ring_distal" pos="0 0 -0.028">
                      <joint name="ring_dip" axis="0 -1 0" range="0 1.4" class="finger"/>
                      <geom class="phalanx" fromto="0 0 0 0 0 -0.02" size="0.0085"/>
                      <site name="ring_tip" pos="0 0 -0.026000000000000002" size="0.006"/>
                    </body>
                  </body>
                </body>
                <body name="little_proximal" pos="0 -0.033 -0.085">
                  <joint name="little_abduction" axis="1 0 0" range="-0.3 0.3" class="finger"/>
                  <joint name="little_mcp" axis="0 -1 0" range="-0.2 1.6" class="finger"/>
                  <geom class="phalanx" fromto="0 0 0 0 0 -0.038" size="0.0095"/>
                  <body name="little_middle" pos="0 0 -0.038">
                    <joint name="little_pip" axis="0 -1 0" range="0 1.7" class="finger"/>
                    <geom class="phalanx" fromto="0 0 0 0 0 -0.022" size="0.009"/>
                    <body name="little_distal" pos="0 0 -0.022">
                      <joint name="little_dip" axis="0 -1 0" range="0 1.4" class="finger"/>
                      <geom class="phalanx" fromto="0 0 0 0 0 -0.018" size="0.0085"/>
                      <site name="little_tip" pos="0 0 -0.024" size="0.006"/>
                    </body>
                  </body>
                </body>
                <body name="thumb_metacarpal" pos="0.02 0.04 -0.03" euler="0.6 0 0">
                  <joint name="thumb_rotation" axis="0 0 1" range="-0.5 1.2" class="finger"/>
                  <joint name="thumb_abduction" axis="1 0 0" range="-0.7 0.7" class="finger"/>
                  <geom class="phalanx" fromto="0 0 0 0 0 -0.04" size="0.011"/>
                  <body name="thumb_proximal" pos="0 0 -0.04">
                    <joint name="thumb_mcp" axis="0 -1 0" range="-0.2 1.2" class="finger"/>
                    <geom class="phalanx" fromto="0 0 0 0 0 -0.032" size="0.0095"/>
                    <body name="thumb_distal" pos="0 0 -0.032">
                      <joint name="thumb_ip" axis="0 -1 0" range="-0.2 1.4" class="finger"/>
                      <geom class="phalanx" fromto="0 0 0 0 0 -0.025" size="0.009"/>
                      <site name="thumb_tip" pos="0 0 -0.031" size="0.006"/>
                    </body>
                  </body>
                </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>

    <body name="apple" pos="0.5 0.2 0.29">
      <freejoint/>
      <geom type="sphere" size="0.04" mass="0.15" rgba="0.8 0.1 0.1 1"/>
      <site name="apple" size="0.005"/>
    </body>
    <body name="banana" pos="0.55 -0.05 0.27" euler="0 0 0.4">
      <freejoint/>
      <geom type="capsule" fromto="0 -0.08 0 0 0.08 0" size="0.02" mass="0.12" rgba="0.9 0.8 0.1 1"/>
      <site name="banana" size="0.005"/>
    </body>
    <body name="box" pos="0.42 -0.22 0.29">
      <freejoint/>
      <geom type="box" size="0.035 0.035 0.04" mass="0.2" rgba="0.2 0.4 0.8 1"/>
      <site name="box" size="0.005"/>
    </body>
    <body name="bowl" pos="0.35 0.35 0.26">
      <freejoint/>
      <geom type="cylinder" size="0.08 0.006" mass="0.1" rgba="0.9 0.9 0.9 1"/>
      <geom type="box" pos="0.075 0 0.03" size="0.006 0.08 0.03" mass="0.05" rgba="0.9 0.9 0.9 1"/>
      <geom type="box" pos="-0.075 0 0.03" size="0.006 0.08 0.03" mass="0.05" rgba="0.9 0.9 0.9 1"/>
      <geom type="box" pos="0 0.075 0.03" size="0.08 0.006 0.03" mass="0.05" rgba="0.9 0.9 0.9 1"/>
      <geom type="box" pos="0 -0.075 0.03" size="0.08 0.006 0.03" mass="0.05" rgba="0.9 0.9 0.9 1"/>
      <site name="bowl" pos="0 0 0.02" size="0.005"/>
    </body>

    <!-- a cabinet at the table's far right corner; the drawer slides
         towards the robot (−x) by up to 0.2 m -->
    <body name="cabinet" pos="0.78 -0.4 0.37">
      <geom type="box" pos="0 0 0.125" size="0.12 0.12 0.005" rgba="0.5 0.5 0.5 1"/>
      <geom type="box" pos="0 0.115 0" size="0.12 0.005 0.12" rgba="0.5 0.5 0.5 1"/>
      <geom type="box" pos="0 -0.115 0" size="0.12 0.005 0.12" rgba="0.5 0.5 0.5 1"/>
      <geom type="box" pos="0.115 0 0" size="0.005 0.12 0.12" rgba="0.5 0.5 0.5 1"/>
      <body name="drawer" pos="0 0 -0.05">
        <joint name="drawer" type="slide" axis="-1 0 0" range="0 0.2" damping="5"/>
        <geom type="box" pos="0 0 -0.06" size="0.11 0.105 0.005" mass="0.3"/>
        <geom type="box" pos="-0.11 0 -0.02" size="0.005 0.105 0.045" mass="0.1"/>
        <geom type="box" pos="0.105 0 -0.02" size="0.005 0.105 0.045" mass="0.1"/>
        <geom type="box" pos="0 0.1 -0.02" size="0.11 0.005 0.045" mass="0.1"/>
        <geom type="box" pos="0 -0.1 -0.02" size="0.11 0.005 0.045" mass="0.1"/>
        <geom name="drawer_handle" type="capsule" fromto="-0.15 -0.05 0 -0.15 0.05 0" size="0.012" mass="0.05" rgba="0.2 0.2 0.2 1"/>
        <geom type="box" pos="-0.13 0 0" size="0.02 0.006 0.006" mass="0.01"/>
        <site name="drawer_handle" pos="-0.15 0 0" size="0.008"/>
        <site name="drawer_center" pos="0 0 -0.04" size="0.008"/>
      </body>
    </body>

    <!-- a faucet at the table's far left; its lever turns the valve about
         the vertical axis by up to 90 degrees, opening as it is pushed
         outwards (+y), the way a hand arriving from the robot meets it -->
    <body name="faucet" pos="0.75 0.4 0.25">
      <geom type="cylinder" fromto="0 0 0 0 0 0.25" size="0.025" rgba="0.7 0.7 0.75 1"/>
      <!-- the spout points away from the arm: under a lever that points
           towards it, a hand pushing the lever would jam against it -->
      <geom type="capsule" fromto="0 0 0.22 0.12 0 0.22" size="0.015" rgba="0.7 0.7 0.75 1"/>
      <body name="faucet_valve" pos="0 0 0.27">
        <joint name="faucet" type="hinge" axis="0 0 -1" range="0 1.5708" damping="0.2" frictionloss="0.05"/>
        <geom type="cylinder" size="0.03 0.015" mass="0.05" rgba="0.7 0.7 0.75 1"/>
        <geom name="faucet_handle" type="capsule" fromto="0 0 0.02 -0.1 0 0.02" size="0.012" mass="0.03" rgba="0.2 0.2 0.2 1"/>
        <site name="faucet_handle" pos="-0.09 0 0.02" size="0.008"/>
      </body>
    </body>
  </worldbody>

  <actuator>
    <position name="joint1" joint="joint1" class="arm" ctrlrange="-2.8973 2.8973" forcerange="-87 87"/>
    <position name="joint2" joint="joint2" class="arm" ctrlrange="-1.7628 1.7628" forcerange="-87 87"/>
    <position name="joint3" joint="joint3" class="arm" ctrlrange="-2.8973 2.8973" forcerange="-87 87"/>
    <position name="joint4" joint="joint4" class="arm" ctrlrange="-3.0718 -0.0698" forcerange="-87 87"/>
    <position name="joint5" joint="joint5" class="arm" ctrlrange="-2.8973 2.8973" forcerange="-12 12"/>
    <position name="joint6" joint="joint6" class="arm" ctrlrange="-0.0175 3.7525" forcerange="-12 12"/>
    <position name="joint7" joint="joint7" class="arm" ctrlrange="-2.8973 2.8973" forcerange="-12 12"/>
    <position name="index_abduction" joint="index_abduction" class="finger"/>
    <position name="index_mcp" joint="index_mcp" class="finger"/>
    <position name="index_pip" joint="index_pip" class="finger"/>
    <position name="index_dip" joint="index_dip" class="finger"/>
    <position name="middle_abduction" joint="middle_abduction" class="finger"/>
    <position name="middle_mcp" joint="middle_mcp" class="finger"/>
    <position name="middle_pip" joint="middle_pip" class="finger"/>
    <position name="middle_dip" joint="middle_dip" class="finger"/>
    <position name="ring_abduction" joint="ring_abduction" class="finger"/>
    <position name="ring_mcp" joint="ring_mcp" class="finger"/>
    <position name="ring_pip" joint="ring_pip" class="finger"/>
    <position name="ring_dip" joint="ring_dip" class="finger"/>
    <position name="little_abduction" joint="little_abduction" class="finger"/>
    <position name="little_mcp" joint="little_mcp" class="finger"/>
    <position name="little_pip" joint="little_pip" class="finger"/>
    <position name="little_dip" joint="little_dip" class="finger"/>
    <position name="thumb_rotation" joint="thumb_rotation" class="finger"/>
    <position name="thumb_abduction" joint="thumb_abduction" class="finger"/>
    <position name="thumb_mcp" joint="thumb_mcp" class="finger"/>
    <position name="thumb_ip" joint="thumb_ip" class="finger"/>
  </actuator>

  <keyframe>
    <!-- the arm raised above the table, palm down, hand open -->
    <key name="ready" qpos="0 -0.3 0 -2.2 0 2.0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0.5 0.2 0.29 1 0 0 0 0.55 -0.05 0.27 0.98007 0 0 0.19867 0.42 -0.22 0.29 1 0 0 0 0.35 0.35 0.26 1 0 0 0 0 0"
         ctrl="0 -0.3 0 -2.2 0 2.0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0"/>
  </keyframe>
</mujoco>
