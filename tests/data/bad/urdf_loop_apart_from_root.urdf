<?xml version="1.0"?>
<robot name="bad">
  <link name="base_link">
    <inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
    <collision><geometry><box size="0.4 0.3 0.2"/></geometry></collision>
  </link>
  <link name="left"/>
  <link name="right"/>
  <joint name="left_to_right" type="fixed"><parent link="left"/><child link="right"/></joint>
  <joint name="right_to_left" type="fixed"><parent link="right"/><child link="left"/></joint>
</robot>
