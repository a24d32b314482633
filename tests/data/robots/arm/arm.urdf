<?xml version="1.0"?>
<!-- A test robot that is not the Pioneer: a fixed base, a revolute shoulder about z, a prismatic slide
     along the arm, a continuous wrist, a mesh collision (convex hull) and a sphere. -->
<robot name="test_arm">
  <link name="base">
    <inertial><origin xyz="0 0 0.05"/><mass value="10"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
    <collision><origin xyz="0 0 0.05"/><geometry><box size="0.4 0.4 0.1"/></geometry></collision>
  </link>
  <link name="upper">
    <inertial><origin xyz="0.25 0 0"/><mass value="2"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.0425" iyz="0" izz="0.0425"/></inertial>
    <visual><origin xyz="0.25 0 0"/><geometry><mesh filename="package://arm/meshes/cube.obj" scale="0.5 0.1 0.1"/></geometry></visual>
    <collision><origin xyz="0.25 0 0"/><geometry><mesh filename="meshes/cube.obj" scale="0.5 0.1 0.1"/></geometry></collision>
  </link>
  <link name="slider">
    <inertial><mass value="0.5"/><inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0005"/></inertial>
    <collision><geometry><cylinder radius="0.04" length="0.1"/></geometry></collision>
  </link>
  <link name="hand">
    <inertial><mass value="0.2"/><inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0002"/></inertial>
    <collision><geometry><sphere radius="0.05"/></geometry></collision>
  </link>
  <link name="tool_frame"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="50" velocity="2"/>
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="upper"/><child link="slider"/>
    <origin xyz="0.5 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.1" upper="0.2" effort="100" velocity="1"/>
  </joint>
  <joint name="wrist" type="continuous">
    <parent link="slider"/><child link="hand"/>
    <origin xyz="0.1 0 0"/><axis xyz="1 0 0"/>
  </joint>
  <joint name="tool" type="fixed">
    <parent link="hand"/><child link="tool_frame"/>
    <origin xyz="0.05 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
</robot>
