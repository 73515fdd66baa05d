# CANDIDATE R8 (not shipped): R5 (dopamine.py, explore.py: graded freeze at exactly b) with the
# speed pair encoding the commanded speed plus the odometry's distance from the start over 20 s
# (encode_speed.py): integral action on the speed loop, which a frozen controller lacks.
# The seed experiment (docs/self_balancing.md): a 28-neuron network learns to balance a
# two-wheeled robot, the direction of each push included. Gaussian-tuned pitch and pitch-rate
# neurons and a speed pair feed two motor neurons that push in opposite directions through
# dopamine-modulated STDP; every initial weight is equal, so the untrained network has no
# preferred direction. Dopamine carries a reward prediction error: above its baseline when
# the pitch error shrank more than expected, below when less. Controls beside it:
# self_balancing_frozen.yaml, _constant_dopamine.yaml, _shuffled_dopamine.yaml;
# self_balancing.exc is the same experiment in NRP XML.
bibikit: 2               # spec format (docs/spec.md)
experiment:
  name: Self-balancing robot
  description: >-
    A two-wheeled robot, pushed every 10 s, learns to balance with 28 neurons: Gaussian-tuned
    pitch (16) and pitch-rate (6) neurons and a commanded-speed pair feed a forward and a
    backward motor neuron through dopamine-modulated STDP, all initial weights equal;
    dopamine carries the prediction error of a reward for a shrinking pitch error, and an
    exploration current pushes the motor neurons apart. A fall resets the robot; the weights
    persist.
  timeout: 300
  seed: 0
  environment:
    world:
      physics_step: 4
    robot_poses:
      - {robot_id: robot, x: 0, y: 0, z: 0.04}
  events:
    fall: {robot_id: robot, angle: pitch, threshold: 0.5, reset: true, reset_tilt: 0.08}
    pushes:
      - {at: 5.0, duration: 0.1, force: [2.0, 0.0, 0.0], link: top_mass, repeat: 10.0}
  success:                # issue 11's criterion (docs/self_balancing.md), per seed
    conditions:
      - {metric: falls, first: 20, min: 2}           # it starts untrained
      - {metric: falls, last: 60, max: 0}            # it ends balancing, through the pushes
      - {metric: pitch_rms, last: 60, max: 0.019}    # 2x the PD baseline under these pushes (0.544 deg)
bibi:
  timestep: 20
  brain:
    resolution: 0.1
    populations:
      - {name: pitch, model: parrot_neuron, size: 16}
      - {name: pitch_rate, model: parrot_neuron, size: 6}
      - {name: speed, model: parrot_neuron, size: 2}
      - name: motor             # [0] pushes forward, [1] backward (drive.py)
        model: iaf_psc_alpha
        size: 2
        params: {C_m: 250.0, tau_m: 10.0, V_th: -55.0, t_ref: 2.0, I_e: 250.0}
      - {name: dopamine, model: parrot_neuron, size: 2}
    volume_transmitters:
      - {name: vt, source: dopamine}
    projections:
      - name: pitch_motor
        source: pitch
        target: motor
        connector: {rule: all_to_all}
        synapse:
          model: stdp_dopamine_synapse
          volume_transmitter: vt
          params: {A_plus: 0.001, A_minus: 0.0005, tau_plus: 20.0, tau_c: 60.0, tau_n: 20.0,
                   b: 1.0, Wmin: 0.0, Wmax: 300.0}
        weight: 10.0
        delay: 1.0
      - name: rate_motor
        source: pitch_rate
        target: motor
        connector: {rule: all_to_all}
        synapse:
          model: stdp_dopamine_synapse
          volume_transmitter: vt
          params: {A_plus: 0.001, A_minus: 0.0005, tau_plus: 20.0, tau_c: 60.0, tau_n: 20.0,
                   b: 1.0, Wmin: 0.0, Wmax: 300.0}
        weight: 10.0
        delay: 1.0
      - name: speed_motor
        source: speed
        target: motor
        connector: {rule: all_to_all}
        synapse:
          model: stdp_dopamine_synapse
          volume_transmitter: vt
          params: {A_plus: 0.001, A_minus: 0.0005, tau_plus: 20.0, tau_c: 60.0, tau_n: 20.0,
                   b: 1.0, Wmin: 0.0, Wmax: 300.0}
        weight: 10.0
        delay: 1.0
      - name: reciprocal        # each motor neuron inhibits the other
        source: motor
        target: motor
        connector: {rule: all_to_all, allow_autapses: false}
        weight: -200.0
        delay: 1.0
  bodies:
    - robot_id: robot
      robot:
        model: bibikit_balancer
        base_link: chassis
        sensors:
          imu: {link: chassis, topic: /robot/imu,
                noise: {orientation: 0.002, angular_velocity: 0.02}}
        actuators:
          diff_drive: {topic: /robot/cmd_vel, left_joint: left_wheel_joint,
                       right_joint: right_wheel_joint, wheel_radius: 0.04,
                       wheel_separation: 0.18, max_torque: 0.1}
  transfer_functions:
    - kind: signal
      name: pitch_signal
      terms: [{topic: /robot/imu, field: pitch, gain: 1.0}]
    - kind: signal
      name: pitch_rate_signal
      terms: [{topic: /robot/imu, field: angular_velocity.y, gain: 1.0}]
    - {kind: gaussian_encoder, name: encode_pitch, signal: pitch_signal, population: pitch,
       range: [-0.6, 0.6], width: 1.0, peak_rate: 1000.0}
    - {kind: gaussian_encoder, name: encode_pitch_rate, signal: pitch_rate_signal,
       population: pitch_rate, range: [-3.0, 3.0], width: 1.0, peak_rate: 1000.0}
    - {kind: python, src: encode_speed.py, priority: 3}
    - {kind: python, src: dopamine.py, priority: 2}
    - {kind: python, src: explore.py, priority: 1}
    - {kind: python, src: drive.py, priority: 0}
  recording:
    weights: [pitch_motor, rate_motor, speed_motor]
    every: 50
