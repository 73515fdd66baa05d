# The first reading of the seed paper (docs/self_balancing.md, "Learning a gain"): 28 neurons,
# Gaussian-tuned sensory populations feeding motor neurons through dopamine-modulated STDP.
# The direction of the push (the sign of the error) is wired into drive.py: what is learned is
# the push strength. Its controls sit beside it (_frozen, _constant_dopamine, _shuffled_dopamine);
# they balance too (docs/self_balancing.md). NRP-style Python transfer functions (encode_error.py,
# dopamine.py, drive.py); self_balancing_gain.exc is the same experiment in NRP XML and
# self_balancing_gain_declarative.yaml the same rules without Python.
bibikit: 2               # spec format (docs/spec.md)
experiment:
  name: Self-balancing robot, learning a gain (direction wired in)
  description: >-
    A two-wheeled robot learns how hard to push, with the direction wired in: the error e =
    pitch + 0.08 s pitch rate + 0.015 s/m speed + 0.01 /m distance is encoded by Gaussian-tuned
    Poisson sensory neurons (18 main, 6 multiplier) feeding one motor neuron each through
    dopamine-modulated STDP; the drive transfer function pushes in the direction of the sign of
    e, so the synapses learn the push strength per error bin, not its direction. Dopamine rises
    when the error does not shrink fast enough. A fall resets the robot; the weights persist.
  timeout: 300
  seed: 1
  environment:
    world:
      physics_step: 4
      walls: {half_extent: 2.0, height: 0.3}
    robot_poses:
      - {robot_id: robot, x: 0, y: 0, z: 0.04}
  events:
    fall: {robot_id: robot, angle: pitch, threshold: 0.5, reset: true, reset_tilt: 0.08}
  success:                # the 300 s criterion (docs/self_balancing.md), per seed
    conditions:
      - {metric: falls, first: 20, min: 2}           # it starts untrained
      - {metric: falls, last: 60, max: 0}            # it ends balancing
      - {metric: pitch_rms, last: 60, max: 0.00475}  # within 2x the PD baseline (0.136 deg)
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
          params: {A_plus: 0.002, A_minus: 0.001, tau_plus: 20.0, tau_c: 300.0, tau_n: 100.0,
                   b: 0.1, Wmin: 0.0, Wmax: 300.0}
        weight: {uniform: {low: 8.0, high: 20.0}}
        delay: 1.0
      - name: mult_plastic
        source: sensory_mult
        target: motor_mult
        connector: {rule: all_to_all}
        synapse:
          model: stdp_dopamine_synapse
          volume_transmitter: vt_mult
          params: {A_plus: 0.002, A_minus: 0.001, tau_plus: 20.0, tau_c: 300.0, tau_n: 100.0,
                   b: 0.1, Wmin: 0.0, Wmax: 200.0}
        weight: {uniform: {low: 5.0, high: 25.0}}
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
