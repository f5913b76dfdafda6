<!--
  Samsung SM7 4-axis SCARA, after Son, Jang, Shim and Sung (docs/paper.md).

  Frames are exact, geoms are plausible: the body frames realise the corrected equation (1),
      Fx = a1 cos θ1 + a2 cos(θ1+θ2),  Fy = a1 sin θ1 + a2 sin(θ1+θ2),  Fz = Pz + d1 − d3 − d4,
  with a1 = 400 mm, a2 = 250 mm, d1 = 387 mm, d4 = 67.05 mm and P = (0, 0, −46.6) mm in the last
  joint's frame. MuJoCo's world frame is equation (1)'s base frame. Units here are metres and
  radians (MuJoCo's); the project converts to mm and degrees at the sim boundary.

  This file is the robot and its cell. sim/scene_builder.cpp includes it into a scene that adds the
  cameras, the obstacle bodies, the target marker and the tag textures (made from libapriltag's
  tag36h11 at load time; the files tag_tool.png and tag_target.png are written by the project).

  Joint limits (the SM7's working ranges as modelled; controller/sm7_kinematics.cpp agrees):
      θ1 ±110°, θ2 ±145°, d3 0…200 mm (down), θ4 ±360°.
  Masses are those of a mid-size SCARA: link 1 12 kg, link 2 7 kg, quill 1.5 kg, tool and tag 0.4 kg.
  Actuators are position servos (kp, with joint damping for kv); sim/robot.cpp adds the drive's
  integral action that removes the gravity droop of the vertical axis.
-->
<mujoco model="samsung_sm7">
  <compiler angle="radian" autolimits="true"/>
  <!-- Nothing in the cell makes contact: every geom is visual (contype = conaffinity = 0) and the
       obstacles and markers are contact-free mocap bodies. Disabling contacts skips MuJoCo's
       collision broadphase, which otherwise costs ~40 % of a physics step for no contact. -->
  <option timestep="0.001" gravity="0 0 -9.81">
    <flag contact="disable"/>
  </option>

  <visual>
    <global offwidth="640" offheight="480"/>
    <!-- Software rendering: no shadow maps, no multisampling, see sim/renderer.cpp. -->
    <quality shadowsize="0" offsamples="0"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.45 0.45 0.45" specular="0 0 0"/>
    <map znear="0.01" zfar="8"/>
  </visual>
  <statistic extent="1.5" center="0.4 0 0.3"/>

  <default>
    <geom contype="0" conaffinity="0" material="painted"/>
    <joint armature="0.05"/>
    <default class="visual">
      <geom group="1"/>
    </default>
  </default>

  <asset>
    <material name="floor" rgba="0.42 0.42 0.44 1" specular="0" shininess="0" reflectance="0"/>
    <material name="painted" rgba="0.80 0.80 0.78 1" specular="0.1" shininess="0.1"/>
    <material name="dark" rgba="0.18 0.18 0.20 1" specular="0.1" shininess="0.1"/>
    <material name="steel" rgba="0.55 0.56 0.58 1" specular="0.3" shininess="0.4"/>
    <!-- Made by the project from libapriltag (sim/tag_texture.cpp), never downloaded. -->
    <texture name="tag_tool" type="2d" file="tag_tool.png"/>
    <material name="tag_tool" texture="tag_tool" specular="0" shininess="0" reflectance="0"
              rgba="1 1 1 1"/>
  </asset>

  <worldbody>
    <light name="key" directional="true" pos="2.5 0 3" dir="-0.6 0 -0.8" diffuse="0.35 0.35 0.35"
           specular="0 0 0" castshadow="false"/>
    <geom name="floor" type="plane" size="3 3 0.05" material="floor"/>
    <geom name="pedestal" type="cylinder" pos="0 0 0.15" size="0.16 0.15" material="dark"/>
    <geom name="column" type="cylinder" pos="0 0 0.33" size="0.11 0.04" material="painted"/>

    <body name="link1" pos="0 0 0.387">
      <joint name="theta1" type="hinge" axis="0 0 1" range="-1.9198621771937625 1.9198621771937625"
             damping="300"/>
      <inertial pos="0.2 0 0" mass="12" diaginertia="0.06 0.20 0.22"/>
      <geom name="link1_hub" type="cylinder" pos="0 0 -0.01" size="0.10 0.035"/>
      <geom name="link1_arm" type="capsule" fromto="0 0 -0.01 0.4 0 -0.01" size="0.065"/>

      <body name="link2" pos="0.4 0 0">
        <joint name="theta2" type="hinge" axis="0 0 1" range="-2.530727415391778 2.530727415391778"
               damping="100"/>
        <inertial pos="0.12 0 0.06" mass="7" diaginertia="0.02 0.05 0.06"/>
        <geom name="link2_hub" type="cylinder" pos="0 0 0.06" size="0.08 0.04"/>
        <geom name="link2_arm" type="capsule" fromto="0 0 0.065 0.25 0 0.065" size="0.055"/>
        <geom name="link2_head" type="cylinder" pos="0.25 0 0.07" size="0.05 0.05" material="dark"/>

        <body name="quill" pos="0.25 0 -0.06705">
          <joint name="d3" type="slide" axis="0 0 -1" range="0 0.2" damping="400"/>
          <inertial pos="0 0 0.2" mass="1.5" diaginertia="0.02 0.02 0.0002"/>
          <geom name="quill_shaft" type="cylinder" fromto="0 0 0.004 0 0 0.42" size="0.012"
                material="steel"/>

          <body name="tool" pos="0 0 0">
            <joint name="theta4" type="hinge" axis="0 0 1" range="-6.283185307179586 6.283185307179586"
                   damping="6"/>
            <inertial pos="0 0 -0.03" mass="0.4" diaginertia="0.0006 0.0006 0.0003"/>
            <geom name="tool_flange" type="cylinder" pos="0 0 0" size="0.014 0.004" material="dark"/>
            <geom name="tool_bracket" type="box" pos="-0.008 0 -0.03" size="0.004 0.006 0.028"
                  material="dark"/>
            <!-- The point P of equation (2). The tool tag's centre is exactly here. -->
            <site name="P" pos="0 0 -0.0466" size="0.002" rgba="1 0 0 1" group="4"/>
            <!-- The tool tag: tag36h11 id 0, its front face (x = 0 of this body) centred on P and facing
                 +x of the tool frame. The texture spans the whole face (10 x 10 cells, white border
                 included); the tag's black square is the inner 8 x 8 cells, 60 mm wide. -->
            <body name="tool_tag" pos="0 0 -0.0466">
              <!-- MuJoCo maps a 2-D texture onto a box's local x-y plane, so the plate is turned
                   (euler y 90°, then z 90°) to make its local +z the tool's +x (the textured face),
                   local +x the tool's +y (the tag's right) and local +y the tool's +z (its top):
                   seen from the front the tag is upright and not mirrored (sim/tag_geometry.hpp). -->
              <geom name="tool_tag" type="box" pos="-0.0015 0 0" euler="0 1.5707963267948966 1.5707963267948966"
                    size="0.0375 0.0375 0.0015" material="tag_tool"/>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <position name="theta1_servo" joint="theta1" kp="8000"/>
    <position name="theta2_servo" joint="theta2" kp="4000"/>
    <position name="d3_servo" joint="d3" kp="40000"/>
    <position name="theta4_servo" joint="theta4" kp="100"/>
  </actuator>
</mujoco>
