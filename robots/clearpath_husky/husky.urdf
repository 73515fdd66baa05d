<?xml version="1.0"?>
<!-- bibikit's Husky: Clearpath Robotics' Husky A200 as pybullet_data ships it
     (pybullet_data/husky/husky.urdf, BSD, Clearpath Robotics 2015), rewritten as one rigid
     chassis (with its top plate) and four wheels. The meshes are pybullet_data's own files, named by
     pybullet_data:// and resolved against the installed pybullet_data when the world loads
     this file; nothing of pybullet_data is copied here. See README.md for every change. -->
<robot name="husky">
  <material name="Black"><color rgba="0.1 0.1 0.1 1.0"/></material>
  <material name="DarkGrey"><color rgba="0.3 0.3 0.3 1.0"/></material>
  <material name="Yellow"><color rgba="0.8 0.8 0.0 1.0"/></material>

  <link name="base_link">
    <inertial>
      <origin xyz="-0.08748 -0.00085 0.09947"/>
      <mass value="33.455"/>
      <inertia ixx="0.6022" ixy="-0.02364" ixz="-0.1197" iyy="1.7386" iyz="-0.001544"
               izz="2.0296"/>
    </inertial>
    <visual>
      <geometry><mesh filename="pybullet_data://husky/meshes/base_link.stl"/></geometry>
      <material name="Black"/>
    </visual>
    <visual>
      <origin xyz="0.272 0 0.245"/>
      <geometry><mesh filename="pybullet_data://husky/meshes/user_rail.stl"/></geometry>
      <material name="Black"/>
    </visual>
    <visual>
      <origin xyz="0.48 0 0.091"/>
      <geometry><mesh filename="pybullet_data://husky/meshes/bumper.stl"/></geometry>
      <material name="Black"/>
    </visual>
    <visual>
      <origin xyz="-0.48 0 0.091" rpy="0 0 3.14159"/>
      <geometry><mesh filename="pybullet_data://husky/meshes/bumper.stl"/></geometry>
      <material name="Black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.12498"/>
      <geometry><box size="1.0074 0.5709 0.2675"/></geometry>
    </collision>
  </link>

  <link name="top_plate_link">
    <inertial>
      <mass value="0.001"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/>
    </inertial>
    <visual>
      <geometry><mesh filename="pybullet_data://husky/meshes/top_plate.stl"/></geometry>
      <material name="Yellow"/>
    </visual>
  </link>
  <joint name="top_plate" type="fixed">
    <parent link="base_link"/>
    <child link="top_plate_link"/>
  </joint>

  <link name="front_left_wheel_link">
    <contact>
      <lateral_friction value="1.0"/>
      <rolling_friction value="0.0"/>
      <stiffness value="30000"/>
      <damping value="1000"/>
    </contact>
    <inertial>
      <mass value="2.637"/>
      <inertia ixx="0.02467" ixy="0" ixz="0" iyy="0.04411" iyz="0" izz="0.02467"/>
    </inertial>
    <visual>
      <geometry><mesh filename="pybullet_data://husky/meshes/wheel.stl"/></geometry>
      <material name="DarkGrey"/>
    </visual>
    <collision>
      <origin rpy="1.570795 0 0"/>
      <geometry><cylinder length="0.1143" radius="0.17775"/></geometry>
    </collision>
  </link>
  <joint name="front_left_wheel" type="continuous">
    <parent link="base_link"/>
    <child link="front_left_wheel_link"/>
    <origin xyz="0.256 0.2854 0.03282"/>
    <axis xyz="0 1 0"/>
  </joint>

  <link name="front_right_wheel_link">
    <contact>
      <lateral_friction value="1.0"/>
      <rolling_friction value="0.0"/>
      <stiffness value="30000"/>
      <damping value="1000"/>
    </contact>
    <inertial>
      <mass value="2.637"/>
      <inertia ixx="0.02467" ixy="0" ixz="0" iyy="0.04411" iyz="0" izz="0.02467"/>
    </inertial>
    <visual>
      <geometry><mesh filename="pybullet_data://husky/meshes/wheel.stl"/></geometry>
      <material name="DarkGrey"/>
    </visual>
    <collision>
      <origin rpy="1.570795 0 0"/>
      <geometry><cylinder length="0.1143" radius="0.17775"/></geometry>
    </collision>
  </link>
  <joint name="front_right_wheel" type="continuous">
    <parent link="base_link"/>
    <child link="front_right_wheel_link"/>
    <origin xyz="0.256 -0.2854 0.03282"/>
    <axis xyz="0 1 0"/>
  </joint>

  <link name="rear_left_wheel_link">
    <contact>
      <lateral_friction value="1.0"/>
      <rolling_friction value="0.0"/>
      <stiffness value="30000"/>
      <damping value="1000"/>
    </contact>
    <inertial>
      <mass value="2.637"/>
      <inertia ixx="0.02467" ixy="0" ixz="0" iyy="0.04411" iyz="0" izz="0.02467"/>
    </inertial>
    <visual>
      <geometry><mesh filename="pybullet_data://husky/meshes/wheel.stl"/></geometry>
      <material name="DarkGrey"/>
    </visual>
    <collision>
      <origin rpy="1.570795 0 0"/>
      <geometry><cylinder length="0.1143" radius="0.17775"/></geometry>
    </collision>
  </link>
  <joint name="rear_left_wheel" type="continuous">
    <parent link="base_link"/>
    <child link="rear_left_wheel_link"/>
    <origin xyz="-0.256 0.2854 0.03282"/>
    <axis xyz="0 1 0"/>
  </joint>

  <link name="rear_right_wheel_link">
    <contact>
      <lateral_friction value="1.0"/>
      <rolling_friction value="0.0"/>
      <stiffness value="30000"/>
      <damping value="1000"/>
    </contact>
    <inertial>
      <mass value="2.637"/>
      <inertia ixx="0.02467" ixy="0" ixz="0" iyy="0.04411" iyz="0" izz="0.02467"/>
    </inertial>
    <visual>
      <geometry><mesh filename="pybullet_data://husky/meshes/wheel.stl"/></geometry>
      <material name="DarkGrey"/>
    </visual>
    <collision>
      <origin rpy="1.570795 0 0"/>
      <geometry><cylinder length="0.1143" radius="0.17775"/></geometry>
    </collision>
  </link>
  <joint name="rear_right_wheel" type="continuous">
    <parent link="base_link"/>
    <child link="rear_right_wheel_link"/>
    <origin xyz="-0.256 -0.2854 0.03282"/>
    <axis xyz="0 1 0"/>
  </joint>
</robot>
