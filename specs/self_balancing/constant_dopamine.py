# Control TF2: dopamine at a constant rate, the mean rate of the real rule (dopamine.py) over
# 300 s runs of self_balancing.yaml, seeds 0-9 (496.2 Hz per neuron), printed by
#   bibikit sweep self_balancing.yaml --seeds 0-9 --jobs 1 --out sweep
#   python -m bibikit.report.dopamine_trains sweep
# It knows nothing of the robot: whatever it teaches, it teaches without a reward.
RATE_HZ = 496.2


@nrp.MapSpikeSource("dopamine", nrp.map_neurons(range(2), lambda i: nrp.brain.dopamine[i]),
                    nrp.poisson, weight=1.0, delay=1.0)
@nrp.Robot2Neuron()
def constant_dopamine(t, dopamine):
    dopamine.rate = RATE_HZ
