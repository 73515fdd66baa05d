# bibikit's stand-in for the NRP's husky_model/model.sdf (see README.md): pybullet's Husky with
# the NRP Husky's topics. The spec's YAML spelling of a bk:robot; `model` is relative to this
# folder. A spec changes any field with a model-less bk:robot on the NRP body, e.g.
#   --set bibi.bodies.0.robot.sensors.camera.width=80
robot:
  model: husky.urdf
  base_link: base_link
  sensors:
    camera:
      name: camera
      topic: /husky/husky/camera
      link: base_link
      xyz: [0.35, 0, 0.4]
      width: 160
      height: 120
      horizontal_fov: 1.0472
      rate: 10
    joint_states: {topic: /husky/joint_states}
    base_pose: {topic: /husky/husky/pose}
  actuators:
    diff_drive:
      topic: /husky/husky/cmd_vel
      left_joint: front_left_wheel
      right_joint: front_right_wheel
      left_followers: [rear_left_wheel]
      right_followers: [rear_right_wheel]
      wheel_radius: 0.17775
      wheel_separation: 1.0406
      max_torque: 30
      max_wheel_speed: 5.626
