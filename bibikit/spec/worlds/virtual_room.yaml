# bibikit's stand-in for the NRP's virtual room (virtual_room/virtual_room.sdf, and
# virtual_room_lausanne/virtual_room.sdf): what a Husky and its camera meet there, as boxes.
# Poses and sizes are the NRP world's (NRP Experiments 2.3.2, braitenberg_husky_icub/
# virtual_room.sdf); README.md lists what was simplified and what was left out.
world:
  physics_step: 4
  model_states: {}
  ground: {visual: false}  # the floor is a model
  models:
    - name: ground
      shapes:
        - {name: floor, geometry: box, size: [22.938, 22.954, 0.016], xyz: [0, 0, -0.007],
           material: Gazebo/DarkGrey, collide: false}
    - name: walls
      shapes:
        - {name: west_wall, geometry: box, size: [0.4, 12.311, 4], xyz: [-5.47636, -1.5775, 2]}
        - {name: east_wall, geometry: box, size: [0.4, 12.311, 4], xyz: [6.748, -1.5775, 2]}
        - {name: south_wall, geometry: box, size: [12.624, 0.4, 4], xyz: [0.636, -7.533, 2]}
        - {name: north_wall, geometry: box, size: [12.624, 0.4, 4], xyz: [0.636, 4.378, 2]}
    - name: right_vr_screen
      xyz: [0, 2.44, 0.65]
      shapes:
        - {name: screen, geometry: box, size: [2, 0.18, 1.4], xyz: [0, 0.13, 0.7],
           material: Gazebo/DarkGrey}
        - {name: screen_glass, geometry: box, size: [1.96, 0.015, 1.1], xyz: [0, 0.02, 0.75],
           material: Gazebo/BlueGlow, collide: false}
    - name: left_vr_screen
      xyz: [0, -2.44, 0.65]
      rpy: [0, 0, 3.14159]
      shapes:
        - {name: screen, geometry: box, size: [2, 0.18, 1.4], xyz: [0, 0.13, 0.7],
           material: Gazebo/DarkGrey}
        - {name: screen_glass, geometry: box, size: [1.96, 0.015, 1.1], xyz: [0, 0.02, 0.75],
           material: Gazebo/BlueGlow, collide: false}
    - name: screensupport_0
      xyz: [0.036109, 2.58592, 0.031598]
      shapes:
        - {name: support, geometry: box, size: [0.8, 0.2, 0.62], xyz: [0, 0, 0.31],
           material: Gazebo/DarkGrey}
    - name: screensupport_1
      xyz: [0.036109, -2.75095, 0.031598]
      shapes:
        - {name: support, geometry: box, size: [0.8, 0.2, 0.62], xyz: [0, 0, 0.31],
           material: Gazebo/DarkGrey}
