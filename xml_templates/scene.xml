<!-- Scene for the rolling-disk robots: floor, lights, named cameras and the mount the robot
     hangs from. The generator adds the robot under body "mount" (tip pointing down). -->
<mujoco model="secr_scene">
  <compiler angle="radian"/>
  <statistic center="0 0 0.25" extent="0.5"/>
  <visual>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.5 0.5 0.5" specular="0.1 0.1 0.1"/>
    <global offwidth="1280" offheight="960" azimuth="120" elevation="-20"/>
    <quality shadowsize="2048"/>
  </visual>
  <asset>
    <texture name="floor_texture" type="2d" builtin="checker" width="512" height="512"
             rgb1="0.82 0.84 0.86" rgb2="0.72 0.74 0.77"/>
    <material name="floor_material" texture="floor_texture" texrepeat="8 8" reflectance="0.05"/>
    <material name="frame_material" rgba="0.25 0.27 0.3 1"/>
  </asset>
  <worldbody>
    <light name="key_light" pos="0.4 -0.6 1.2" dir="-0.3 0.5 -1" diffuse="0.7 0.7 0.7"
           castshadow="true"/>
    <light name="fill_light" pos="-0.6 0.4 1.0" dir="0.5 -0.3 -1" diffuse="0.3 0.3 0.3"
           castshadow="false"/>
    <geom name="floor" type="plane" size="1 1 0.05" material="floor_material"/>
    <!-- Gantry that carries the servo box; the robot's base face is at the mount origin. -->
    <geom name="gantry_post" type="box" pos="-0.22 0 0.25" size="0.015 0.015 0.25"
          material="frame_material" contype="0" conaffinity="0"/>
    <geom name="gantry_beam" type="box" pos="-0.11 0 0.5" size="0.125 0.015 0.012"
          material="frame_material" contype="0" conaffinity="0"/>
    <body name="mount" pos="0 0 0.46">
      <geom name="servo_box" type="box" pos="0 0 0.02" size="0.035 0.035 0.02"
            material="frame_material" contype="0" conaffinity="0"/>
      <site name="mount_origin" size="0.003"/>
    </body>
    <camera name="side_view" pos="0 -0.9 0.3" xyaxes="1 0 0 0 0 1" fovy="35"/>
    <camera name="front_view" pos="0.9 0 0.3" xyaxes="0 1 0 0 0 1" fovy="35"/>
    <camera name="perspective_view" pos="0.6 -0.6 0.5" xyaxes="0.707 0.707 0 -0.25 0.25 0.935"
            fovy="40"/>
  </worldbody>
</mujoco>
