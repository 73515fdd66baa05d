<?xml version="1.0"?>
<!-- Minimal two-wheeled robot for spec tests (only its file references matter here). -->
<robot name="mini_balancer">
  <link name="chassis">
    <inertial><mass value="1.0"/><inertia ixx="0.005" iyy="0.005" izz="0.002" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><geometry><mesh filename="meshes/chassis.stl"/></geometry></visual>
    <collision><geometry><box size="0.06 0.14 0.2"/></geometry></collision>
  </link>
  <link name="left_wheel">
    <inertial><mass value="0.05"/><inertia ixx="0.00002" iyy="0.00004" izz="0.00002" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><cylinder radius="0.04" length="0.02"/></geometry></collision>
  </link>
  <link name="right_wheel">
    <inertial><mass value="0.05"/><inertia ixx="0.00002" iyy="0.00004" izz="0.00002" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><cylinder radius="0.04" length="0.02"/></geometry></collision>
  </link>
  <joint name="left_wheel_joint" type="continuous">
    <parent link="chassis"/><child link="left_wheel"/><origin xyz="0 0.09 -0.1" rpy="1.5708 0 0"/><axis xyz="0 0 -1"/>
  </joint>
  <joint name="right_wheel_joint" type="continuous">
    <parent link="chassis"/><child link="right_wheel"/><origin xyz="0 -0.09 -0.1" rpy="1.5708 0 0"/><axis xyz="0 0 -1"/>
  </joint>
</robot>
