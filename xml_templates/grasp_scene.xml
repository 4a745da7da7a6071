<!-- Grasp scene: the robot scene plus the four graspable objects of the paper's Fig. 8(c) and a
     removable support. Sizes and masses (documented in secr_env/tasks/grasp.py):
       box      100 x 60 x 50 mm, 40 g   (light cardboard box)
       mouse    110 x 62 x 38 mm, 80 g   (computer mouse, mesh assets/computer_mouse.obj)
       duster   120 x 50 x 35 mm, 60 g   (whiteboard duster: felt on a wooden block)
       cylinder radius 30 mm, length 100 mm, 60 g
     Every object's long axis lies along world y, across the bending plane (x-z), so the robot
     wraps it the way a trunk wraps a log. The four objects are the child bodies of one free
     body, "object": the episode's object sits at its origin with its mass, the three others
     are parked 2 m above it (in its frame) with zero mass (secr_env.tasks.grasp sets both at
     reset), so they touch nothing and add no degrees of freedom (nv = robot + 6, not + 24;
     the solver's cost grows with nv). No collision filter changes between episodes: MuJoCo
     Warp, which shares filters between worlds, can then give each world its own object. -->
<mujoco model="secr_grasp_scene">
  <include file="scene.xml"/>
  <compiler angle="radian" meshdir="../assets"/>
  <!-- MuJoCo's multi-contact convex collision: several contact points per convex pair (arm
       disk on object). The environments' multiccd=False turns it off (one point per pair);
       the README compares the two. -->
  <option>
    <flag multiccd="enable"/>
  </option>
  <asset>
    <mesh name="computer_mouse_mesh" file="computer_mouse.obj"/>
    <material name="object_material" rgba="0.3 0.55 0.85 1"/>
    <material name="support_material" rgba="0.55 0.55 0.55 1"/>
  </asset>
  <worldbody>
    <!-- The support: a clamp that holds the active object (weld "support_hold_*") during the
         grasp phase; its posts are drawn but do not collide, so the arm can wrap freely. -->
    <body name="support" mocap="true" pos="0 0 0.3">
      <geom name="support_post_left" type="capsule" fromto="0 -0.07 0 0 -0.07 -0.3"
            size="0.005" material="support_material" contype="0" conaffinity="0"/>
      <geom name="support_post_right" type="capsule" fromto="0 0.07 0 0 0.07 -0.3"
            size="0.005" material="support_material" contype="0" conaffinity="0"/>
      <geom name="support_bar" type="capsule" fromto="0 -0.07 0 0 0.07 0" size="0.003"
            material="support_material" contype="0" conaffinity="0"/>
    </body>
    <body name="object" pos="1.0 0.6 0.05">
      <freejoint name="object_free"/>
      <body name="object_box" pos="0 0 2">
        <geom name="object_box_geom" type="box" size="0.03 0.05 0.025" mass="0.04"
              material="object_material" friction="0.8 0.01 0.001" condim="4"/>
      </body>
      <body name="object_mouse" pos="0 0 2" quat="0 0.7071068 0.7071068 0">
        <geom name="object_mouse_geom" type="mesh" mesh="computer_mouse_mesh" mass="0.08"
              material="object_material" friction="0.8 0.01 0.001" condim="4"/>
      </body>
      <body name="object_duster" pos="0 0 2">
        <geom name="object_duster_geom" type="box" size="0.025 0.06 0.0175" mass="0.06"
              material="object_material" friction="0.8 0.01 0.001" condim="4"/>
      </body>
      <body name="object_cylinder" pos="0 0 2" quat="0.7071068 0.7071068 0 0">
        <geom name="object_cylinder_geom" type="cylinder" size="0.03 0.05" mass="0.06"
              material="object_material" friction="0.8 0.01 0.001" condim="4"/>
      </body>
    </body>
  </worldbody>
  <equality>
    <weld name="support_hold_box" body1="object_box" body2="support" relpose="0 0 0 1 0 0 0"
          active="false" solref="0.01 1"/>
    <weld name="support_hold_mouse" body1="object_mouse" body2="support"
          relpose="0 0 0 1 0 0 0" active="false" solref="0.01 1"/>
    <weld name="support_hold_duster" body1="object_duster" body2="support"
          relpose="0 0 0 1 0 0 0" active="false" solref="0.01 1"/>
    <weld name="support_hold_cylinder" body1="object_cylinder" body2="support"
          relpose="0 0 0 1 0 0 0" active="false" solref="0.01 1"/>
  </equality>
</mujoco>
