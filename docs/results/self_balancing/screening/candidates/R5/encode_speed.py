# Robot2Neuron: the commanded speed (the robot's own odometry estimate, not a ground-truth
# pose) as a push-pull pair: speed[0] fires for forward speed, speed[1] for backward speed,
# PEAK_HZ at LIMIT m/s. The pitch and pitch-rate populations have declarative Gaussian
# encoders (self_balancing.yaml).
PEAK_HZ = 1000.0
LIMIT = 1.5


@nrp.MapVariable("speed_command", scope=nrp.GLOBAL, initial_value=0.0)
@nrp.MapSpikeSource("speed", nrp.map_neurons(range(2), lambda i: nrp.brain.speed[i]),
                    nrp.poisson, weight=1.0, delay=1.0)
@nrp.Robot2Neuron()
def encode_speed(t, speed_command, speed):
    v = max(-LIMIT, min(LIMIT, speed_command.value)) / LIMIT
    speed.rate = [PEAK_HZ * max(0.0, v), PEAK_HZ * max(0.0, -v)]
