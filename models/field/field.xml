<!-- The fixed field every scene includes (as a MuJoCo Menagerie scene.xml adds floor and light to
     a robot): the table, its checker texture, the materials of the background blocks and the drop
     box, and the overhead light. The composed scene (world_model/scene_model.h) adds the seed's
     background blocks, the box walls, the rig's cameras and the round's objects. -->
<mujoco model="vgrasp_field">
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.72 0.72 0.70" rgb2="0.62 0.62 0.60"
             width="256" height="256"/>
    <material name="table" texture="grid" texrepeat="12 12"/>
    <material name="wood" rgba="0.76 0.60 0.38 1"/>
    <material name="box" rgba="0.25 0.45 0.70 1"/>
  </asset>
  <worldbody>
    <light directional="true" pos="0 0 2" dir="0 0 -1" diffuse="0.6 0.6 0.6"/>
    <!-- A plane, not a box: MuJoCo's plane colliders give cylinders several contacts, where the
         generic convex collider gives one and lets them rock. 0.7 m half side. -->
    <geom name="table" type="plane" size="0.7 0.7 0.05" material="table"/>
  </worldbody>
</mujoco>
