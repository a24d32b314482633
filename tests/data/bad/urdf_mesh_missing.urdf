<?xml version="1.0"?>
<robot name="bad">
  <link name="base_link">
    <inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
    <collision><geometry><mesh filename="meshes/no_such_chassis.stl"/></geometry></collision>
  </link>
</robot>
