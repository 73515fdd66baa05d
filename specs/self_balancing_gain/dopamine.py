# TF2 (Robot2Neuron): dopamine from reward and punishment.
#
# Main network: the error must shrink at the demanded rate (|e_k| <= 0.867 |e_k-1|, a decay
# time of 0.15 s at 20 ms periods); when it does not, the push was too weak and dopamine rises
# above its 100 Hz baseline, strengthening the synapses that drove the motor neuron.
# Multiplier network: dopamine grows with |e| beyond 0.1 rad (respond harder to large errors).
# Every period's rates go to dopamine_rates.csv (an attachment of the recording): the
# constant- and shuffled-dopamine controls are made from them (docs/self_balancing.md).
@nrp.MapVariable("error", scope=nrp.GLOBAL, initial_value=0.0)
@nrp.MapVariable("previous", initial_value=None)
@nrp.MapSpikeSource("dopamine_main", nrp.brain.dopamine_main, nrp.poisson, weight=1.0, delay=1.0)
@nrp.MapSpikeSource("dopamine_mult", nrp.brain.dopamine_mult, nrp.poisson, weight=1.0, delay=1.0)
@nrp.MapCSVRecorder("rates", filename="dopamine_rates.csv", headers=["t", "main", "mult"])
@nrp.Robot2Neuron()
def dopamine(t, error, previous, dopamine_main, dopamine_mult, rates):
    magnitude = abs(error.value)
    last = magnitude if previous.value is None else previous.value
    previous.value = magnitude
    dopamine_main.rate = min(600.0, max(0.0, 100.0 + 10000.0 * (magnitude - 0.867 * last)))
    dopamine_mult.rate = min(600.0, max(0.0, 100.0 + 1500.0 * (magnitude - 0.1)))
    rates.record_entry(t, dopamine_main.rate, dopamine_mult.rate)
