# diagnostic: regular (fixed-frequency) dopamine at b, no reward
RATE_HZ = 500.0
@nrp.MapSpikeSource("dopamine", nrp.map_neurons(range(2), lambda i: nrp.brain.dopamine[i]),
                    nrp.fixed_frequency, weight=1.0, delay=1.0)
@nrp.Robot2Neuron()
def regular_dopamine(t, dopamine):
    dopamine.rate = RATE_HZ
