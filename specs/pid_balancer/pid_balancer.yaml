# The classical baseline the seed paper contrasts with: the same world and robot as
# specs/self_balancing, balanced by a PD transfer function and no brain, through pushes.
bibikit: 2               # spec format (docs/spec.md)
experiment:
  name: PD balancer baseline
  description: >-
    The self-balancing robot under a hand-tuned PD law (acceleration integrated into the
    speed command) at the brain's 20 ms control period, pushed every 10 s at its top mass.
  timeout: 60
  seed: 1
  environment:
    world:
      physics_step: 4
      walls: {half_extent: 2.0, height: 0.3}
    robot_poses:
      - {robot_id: robot, x: 0, y: 0, z: 0.04}
  events:
    fall: {robot_id: robot, angle: pitch, threshold: 0.5, reset: true, reset_tilt: 0.08}
    pushes:
      - {at: 5.0, duration: 0.1, force: [2.0, 0.0, 0.0], link: top_mass, repeat: 10.0}
  success:                # the baseline never falls through the pushes
    conditions:
      - {metric: falls, max: 0}
      - {metric: pitch_rms, max: 0.0524}
bibi:
  timestep: 20
  bodies:
    - robot_id: robot
      robot:
        model: bibikit_balancer
        base_link: chassis
        sensors:
          imu: {link: chassis, topic: /robot/imu,
                noise: {orientation: 0.002, angular_velocity: 0.02}}
          base_pose: {topic: /robot/pose}
        actuators:
          diff_drive: {topic: /robot/cmd_vel, left_joint: left_wheel_joint,
                       right_joint: right_wheel_joint, wheel_radius: 0.04,
                       wheel_separation: 0.18, max_torque: 0.1}
  transfer_functions:
    - {kind: python, src: pd_balance.py}
