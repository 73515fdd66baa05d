# Control TF2: dopamine at a constant rate, the mean of the real rule (dopamine.py) over
# 300 s runs of self_balancing_gain.exc, seeds 0-9 (125.1 Hz main, 7.7 Hz multiplier), printed by
#   bibikit sweep self_balancing_gain.exc --seeds 0-9 --jobs 1 --out sweep_gain
#   python -m bibikit.report.dopamine_trains sweep_gain
# It knows nothing of the robot: whatever it teaches, it teaches without a reward.
MAIN_HZ = 125.1
MULT_HZ = 7.7


@nrp.MapSpikeSource("dopamine_main", nrp.brain.dopamine_main, nrp.poisson, weight=1.0, delay=1.0)
@nrp.MapSpikeSource("dopamine_mult", nrp.brain.dopamine_mult, nrp.poisson, weight=1.0, delay=1.0)
@nrp.Robot2Neuron()
def constant_dopamine(t, dopamine_main, dopamine_mult):
    dopamine_main.rate = MAIN_HZ
    dopamine_mult.rate = MULT_HZ
