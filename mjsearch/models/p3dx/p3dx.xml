<!--
  Pioneer 3-DX-style differential-drive robot with a pan-tilt camera head.

  Frames: base_link's origin is on the floor under the midpoint of the drive axle (the
  robot's rotation centre); +x forward, +y left, +z up. Lengths in metres, angles in radians,
  masses in kilograms. Dimensions and their sources: README.md next to this file.

  Attach into a world with MjSpec.attach (mjsearch.world.attach.attach_robot); every name
  then gains the prefix (robot_0/base_link, ...). The option block below applies when this
  file (or scene.xml) is compiled on its own. A world that attaches the robot keeps its own
  <option>: attach_robot gives the robot copy the world's timestep and integrator (MuJoCo 4
  warns about differing authored options on attach), and adopt_robot_option sets a world to
  the values below.

  Geom groups: 2 visual (rendered, never collide), 3 collision (hidden, collide).
  Site group 4: sensor and semantic sites (laser, sonar ring, imu), never rendered by cameras.
-->
<mujoco model="p3dx">
  <compiler angle="radian" autolimits="true"/>

  <option timestep="0.004" integrator="implicitfast"/>

  <default>
    <default class="p3dx">
      <geom contype="0" conaffinity="0" group="2"/>
      <site group="4" size="0.01" rgba="0.5 0.5 0.5 1"/>

      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" density="0"/>
        <default class="body_dark">
          <geom rgba="0.22 0.22 0.24 1"/>
        </default>
        <default class="body_black">
          <geom rgba="0.06 0.06 0.06 1"/>
        </default>
        <default class="silver">
          <geom rgba="0.68 0.68 0.70 1"/>
        </default>
        <default class="tyre">
          <geom type="cylinder" size="0.0975 0.02375" rgba="0.08 0.08 0.08 1"/>
        </default>
        <default class="hub">
          <geom type="cylinder" size="0.05 0.025" rgba="0.68 0.68 0.70 1"/>
        </default>
      </default>

      <default class="collision">
        <geom contype="1" conaffinity="1" group="3" condim="3" density="0" solref="0.01 1"
              rgba="0.5 0.5 0.5 0.5"/>
        <default class="wheel_collision">
          <!-- An ellipsoid as wide as the tyre: one contact point on the tread centre line. A
               cylinder touches the floor at both rims (two contacts), scrubs when turning and
               lost 10 % of the commanded yaw rate. priority 1: the wheel's own friction and
               solref decide, whatever the floor says. -->
          <geom type="ellipsoid" size="0.0975 0.0975 0.02375" priority="1"
                friction="1.0 0.005 0.0001"/>
        </default>
        <default class="caster_collision">
          <!-- frictionless normal-only contact (condim 1) wins over the floor's condim 3 -->
          <geom type="sphere" size="0.04" priority="1" condim="1"/>
        </default>
      </default>

      <default class="wheel">
        <joint type="hinge" axis="0 1 0" armature="0.01" damping="0"/>
      </default>
      <default class="pan">
        <joint type="hinge" axis="0 0 1" range="-1.745329 1.745329" armature="0.005"
               damping="0.02"/>
        <position kp="2" dampratio="1" ctrlrange="-1.745329 1.745329" forcerange="-1 1"/>
      </default>
      <default class="tilt">
        <joint type="hinge" axis="0 1 0" range="-0.523599 0.523599" armature="0.005"
               damping="0.02"/>
        <position kp="2" dampratio="1" ctrlrange="-0.523599 0.523599" forcerange="-1 1"/>
      </default>
      <default class="wheel_drive">
        <!-- ctrl in rad/s: top speed 1.2 m/s / wheel radius 0.0975 m = 12.31 rad/s. Torque
             kv * (ctrl - qvel) N m, saturating at 2 N m per wheel (about 3.5 m/s^2 with 9 kg). -->
        <velocity kv="10" ctrlrange="-12.31 12.31" forcerange="-2 2"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="base_link" childclass="p3dx">
      <freejoint name="base_free"/>
      <!-- 7.6 kg chassis, centre of mass behind the axle (batteries at the rear); principal
           inertia of a uniform 0.455 x 0.27 x 0.177 m box -->
      <inertial pos="-0.08 0 0.12" mass="7.6" diaginertia="0.066 0.151 0.177"/>

      <geom name="chassis_collision" class="collision" type="box" pos="-0.04 0 0.1485"
            size="0.2275 0.135 0.0885"/>
      <geom name="caster_collision" class="caster_collision" pos="-0.2 0 0.04"/>

      <geom name="chassis_visual" class="body_dark" type="box" pos="-0.04 0 0.1455"
            size="0.2275 0.135 0.0855"/>
      <geom name="deck_visual" class="body_black" type="box" pos="-0.04 0 0.234"
            size="0.23 0.14 0.003"/>
      <geom name="sonar_front_visual" class="silver" type="box" pos="0.1675 0 0.18"
            size="0.022 0.137 0.025"/>
      <geom name="sonar_rear_visual" class="silver" type="box" pos="-0.2475 0 0.18"
            size="0.022 0.137 0.025"/>
      <geom name="laser_visual" class="body_black" type="box" pos="0.175 0 0.219"
            size="0.015 0.05 0.011"/>
      <geom name="caster_visual" class="body_dark" type="sphere" size="0.04" pos="-0.2 0 0.04"/>
      <geom name="caster_fork_visual" class="silver" type="box" pos="-0.2 0 0.075"
            size="0.025 0.02 0.015"/>

      <site name="imu" pos="0 0 0.13"/>
      <!-- SICK LMS200: scan plane is the site's xy plane, fan from -pi/2 to +pi/2 about +x -->
      <site name="laser" pos="0.1925 0 0.22"/>
      <!-- Sonar ring: ARIA p3dx sonar poses, pushed along each beam to 5 mm outside the
           chassis box; each site's +x axis points along its beam -->
      <site name="sonar_0" pos="0.0690 0.1410 0.18" euler="0 0 1.570796"/>
      <site name="sonar_1" pos="0.1306 0.1388 0.18" euler="0 0 0.872665"/>
      <site name="sonar_2" pos="0.1918 0.1033 0.18" euler="0 0 0.523599"/>
      <site name="sonar_3" pos="0.1924 0.0317 0.18" euler="0 0 0.174533"/>
      <site name="sonar_4" pos="0.1924 -0.0317 0.18" euler="0 0 -0.174533"/>
      <site name="sonar_5" pos="0.1918 -0.1033 0.18" euler="0 0 -0.523599"/>
      <site name="sonar_6" pos="0.1306 -0.1388 0.18" euler="0 0 -0.872665"/>
      <site name="sonar_7" pos="0.0690 -0.1410 0.18" euler="0 0 -1.570796"/>
      <site name="sonar_8" pos="-0.1570 -0.1410 0.18" euler="0 0 -1.570796"/>
      <site name="sonar_9" pos="-0.2196 -0.1388 0.18" euler="0 0 -2.268928"/>
      <site name="sonar_10" pos="-0.2718 -0.0981 0.18" euler="0 0 -2.617994"/>
      <site name="sonar_11" pos="-0.2724 -0.0301 0.18" euler="0 0 -2.967060"/>
      <site name="sonar_12" pos="-0.2724 0.0301 0.18" euler="0 0 2.967060"/>
      <site name="sonar_13" pos="-0.2718 0.0981 0.18" euler="0 0 2.617994"/>
      <site name="sonar_14" pos="-0.2196 0.1388 0.18" euler="0 0 2.268928"/>
      <site name="sonar_15" pos="-0.1570 0.1410 0.18" euler="0 0 1.570796"/>

      <body name="wheel_left_link" pos="0 0.165 0.0975">
        <inertial pos="0 0 0" mass="0.5" diaginertia="0.00128 0.00238 0.00128"/>
        <joint name="wheel_left_joint" class="wheel"/>
        <geom name="wheel_left_collision" class="wheel_collision" zaxis="0 1 0"/>
        <geom name="wheel_left_tyre_visual" class="tyre" zaxis="0 1 0"/>
        <geom name="wheel_left_hub_visual" class="hub" zaxis="0 1 0"/>
      </body>

      <body name="wheel_right_link" pos="0 -0.165 0.0975">
        <inertial pos="0 0 0" mass="0.5" diaginertia="0.00128 0.00238 0.00128"/>
        <joint name="wheel_right_joint" class="wheel"/>
        <geom name="wheel_right_collision" class="wheel_collision" zaxis="0 1 0"/>
        <geom name="wheel_right_tyre_visual" class="tyre" zaxis="0 1 0"/>
        <geom name="wheel_right_hub_visual" class="hub" zaxis="0 1 0"/>
      </body>

      <!-- Canon VC-C4-style pan-tilt head on the front of the top deck -->
      <body name="pan_link" pos="0.1 0 0.237">
        <inertial pos="0 0 0.03" mass="0.15" diaginertia="0.0002 0.0002 0.0002"/>
        <joint name="pan_joint" class="pan"/>
        <geom name="pan_base_visual" class="body_black" type="cylinder" pos="0 0 0.02"
              size="0.045 0.02"/>
        <geom name="pan_yoke_visual" class="body_black" type="box" pos="0 0 0.06"
              size="0.02 0.045 0.02"/>

        <body name="tilt_link" pos="0 0 0.093">
          <inertial pos="0 0 0" mass="0.25" diaginertia="0.0003 0.0003 0.0003"/>
          <joint name="tilt_joint" class="tilt"/>
          <geom name="camera_body_visual" class="silver" type="box" pos="0.005 0 0"
                size="0.04 0.036 0.03"/>
          <geom name="camera_lens_visual" class="body_black" type="cylinder" pos="0.05 0 0"
                size="0.018 0.008" zaxis="1 0 0"/>
          <!-- MuJoCo cameras look along their -z with +y up: -z_cam = +x_body, +y_cam = +z_body -->
          <camera name="head_camera" pos="0.059 0 0" xyaxes="0 -1 0 0 0 1" fovy="45"/>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <velocity name="wheel_left_drive" class="wheel_drive" joint="wheel_left_joint"/>
    <velocity name="wheel_right_drive" class="wheel_drive" joint="wheel_right_joint"/>
    <position name="pan_drive" class="pan" joint="pan_joint"/>
    <position name="tilt_drive" class="tilt" joint="tilt_joint"/>
  </actuator>

  <sensor>
    <framepos name="base_pos" objtype="xbody" objname="base_link"/>
    <framequat name="base_quat" objtype="xbody" objname="base_link"/>
    <gyro name="base_gyro" site="imu"/>
    <jointvel name="wheel_left_vel" joint="wheel_left_joint"/>
    <jointvel name="wheel_right_vel" joint="wheel_right_joint"/>
  </sensor>
</mujoco>
