# bibikit's stand-in for the NRP's empty world (empty_world/empty_world.sdf): a ground plane.
world:
  physics_step: 4
  model_states: {}
  ground: {visual: false}  # the floor is a model
  models:
    - name: ground_plane
      shapes:
        - {name: visual, geometry: box, size: [100, 100, 0.01], xyz: [0, 0, -0.004],
           material: Gazebo/Grey, collide: false}
