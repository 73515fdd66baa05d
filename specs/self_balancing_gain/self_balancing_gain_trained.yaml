# Beyond the paper: weights learned in training, loaded into a fresh run with plasticity off,
# started tilted by 0.1 rad and pushed (2 N for 0.1 s at the top mass) every 10 s, as the PD
# baseline is. It balances from the first second. trained_weights.json was made by training
# self_balancing_gain.exc (seed 1, 300 s) with the same pushes from 60 s on, then saving the weights:
#   bibikit run self_balancing_gain.exc --out train.mcap --set "experiment.events.pushes=[{at: 60.0,
#     duration: 0.1, force: [2.0, 0.0, 0.0], link: top_mass, repeat: 10.0}]"
#   bibikit weights train.mcap --out trained_weights.json
bibikit: 2               # spec format (docs/spec.md)
experiment:
  name: Self-balancing robot, learning a gain, trained weights, pushed
  description: >-
    The learning experiment's network with weights saved from a training run and plasticity
    off, started tilted and pushed every 10 s: it balances from the first second.
  timeout: 60
  seed: 1
  environment:
    world:
      physics_step: 4
      walls: {half_extent: 2.0, height: 0.3}
    robot_poses:
      - {robot_id: robot, x: 0, y: 0, z: 0.04, pitch: 0.1}
  events:
    fall: {robot_id: robot, angle: pitch, threshold: 0.5, reset: true, reset_tilt: 0.08}
    pushes:
      - {at: 5.0, duration: 0.1, force: [2.0, 0.0, 0.0], link: top_mass, repeat: 10.0}
  success:                # trained weights balance from the start, through the pushes
    conditions:
      - {metric: falls, max: 0}
      - {metric: pitch_rms, max: 0.0524}
bibi:
  timestep: 20
  brain:
    resolution: 0.1
    populations:
      - {name: sensory_main, model: parrot_neuron, size: 18}
      - name: motor_main
        model: iaf_psc_alpha
        size: 1
        params: {C_m: 250.0, tau_m: 10.0, V_th: -55.0, t_ref: 2.0, I_e: 300.0}
      - {name: dopamine_main, model: parrot_neuron, size: 1}
      - {name: sensory_mult, model: parrot_neuron, size: 6}
      - name: motor_mult
        model: iaf_psc_alpha
        size: 1
        params: {C_m: 250.0, tau_m: 10.0, V_th: -55.0, t_ref: 2.0, I_e: 300.0}
      - {name: dopamine_mult, model: parrot_neuron, size: 1}
    volume_transmitters:
      - {name: vt_main, source: dopamine_main}
      - {name: vt_mult, source: dopamine_mult}
    projections:
      - name: main_plastic
        source: sensory_main
        target: motor_main
        connector: {rule: all_to_all}
        synapse:
          model: stdp_dopamine_synapse
          volume_transmitter: vt_main
          params: {A_plus: 0.0, A_minus: 0.0, tau_plus: 20.0, tau_c: 300.0, tau_n: 100.0,
                   b: 0.1, Wmin: 0.0, Wmax: 300.0}
        weight: {from_file: {src: trained_weights.json}}
        delay: 1.0
      - name: mult_plastic
        source: sensory_mult
        target: motor_mult
        connector: {rule: all_to_all}
        synapse:
          model: stdp_dopamine_synapse
          volume_transmitter: vt_mult
          params: {A_plus: 0.0, A_minus: 0.0, tau_plus: 20.0, tau_c: 300.0, tau_n: 100.0,
                   b: 0.1, Wmin: 0.0, Wmax: 200.0}
        weight: {from_file: {src: trained_weights.json}}
        delay: 1.0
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
    - {kind: python, src: encode_error.py, priority: 2}
    - {kind: python, src: dopamine.py, priority: 1}
    - {kind: python, src: drive.py, priority: 0}
  recording:
    voltages: [motor_main, motor_mult]
    weights: [main_plastic, mult_plastic]
    every: 5
