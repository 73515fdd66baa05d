# CANDIDATE R5 (not shipped): R4 with learning that fades with the fall level g (explore.py:
# recent falls / 5, capped at 1; 0 once the robot has stood ~46 s). A share g of the dopamine
# is Poisson and carries the rule's rate (G6), the rest, (1 - g) D0, is a regular train
# (fixed_frequency) at the baseline: the learning signal scales with g and the shot-noise random
# walk of the weights with sqrt(g); g = 0: dopamine exactly at b, the weights frozen.
# TF2 (Robot2Neuron): dopamine = baseline + the reward prediction error.
#
# Reward: the error s = pitch + TAU_S * pitch rate + K_V * speed shrank since the last period,
# R = |s_prev| - |s| (rad). It says nothing of which way to push: it is the same for a robot
# tilted forward and one tilted back. Its prediction V is an online (normalised least-mean-
# squares) linear fit on the features of the state R started from (bias, the 16 pitch, 6 pitch-
# rate and 2 speed tuning curves, the 96 pitch x rate products) and of the state now (the
# tuning curves the synapses see during this period), so the prediction error delta = R - V
# has mean zero in every state and is left with what the last pushes changed. No dopamine
# change where the push cannot tell (a reset, |pitch| beyond HOPELESS, the speed at its limit).
#
# Dopamine neurons fire at D0 (1 + z / CLIP) - cost, z = delta / SCALE clipped to +-CLIP, with
# b = 2 D0 / 1000 in the synapses (two neurons into one volume transmitter). The cost, COST_HZ
# times the exploration level squared, keeps the mean a little below b: an activity-
# proportional decay of the common mode of the weights, which no push explores. Every
# period's rate goes to dopamine_rates.csv (the constant- and shuffled-dopamine controls are
# made from it).
import math
TAU_S = 0.1  # s
K_V = 0.1  # rad per m/s: the robot should lean against its speed to slow down
D0 = 500.0  # Hz per dopamine neuron at zero prediction error
SCALE = 0.015  # rad of prediction error per unit of z
CLIP = 3.0
COST_HZ = 7.5
ETA = 0.02  # critic learning rate
RESET_JUMP = 0.15  # rad
HOPELESS = 0.3  # rad
SATURATED = 1.45  # m/s
CRITIC = []  # module state: the fit survives robot resets


def tuning(value, size, span):
    clipped = max(-span, min(span, value))
    centre = (clipped + span) / (2.0 * span) * (size - 1)
    return [math.exp(-((i - centre) ** 2) / 2.0) for i in range(size)]


def curves(pitch, rate, speed):
    v = max(-1.0, min(1.0, speed / 1.5))
    return tuning(pitch, 16, 0.6), tuning(rate, 6, 3.0), [max(0.0, v), max(0.0, -v)]


def state_features(pitch, rate, speed):
    p, r, v = curves(pitch, rate, speed)
    return [1.0] + p + r + v + [a * b for a in p for b in r]


def predict_and_learn(features, reward):
    if not CRITIC:
        CRITIC.extend([0.0] * len(features))
    delta = reward - sum(w * f for w, f in zip(CRITIC, features))
    step = ETA * delta / (sum(f * f for f in features) + 1e-6)
    for i, f in enumerate(features):
        CRITIC[i] += step * f
    return delta


def regular(want):
    """(rate fired, rate to ask) of a fixed_frequency source for about want Hz: its spikes
    fall on the 0.1 ms grid, so it fires at 1000 / (k 0.1 ms); ask half a step early."""
    if want < 1.0:
        return 0.0, 0.0
    k = math.ceil(10000.0 / want - 1e-9)
    return 10000.0 / k, 10000.0 / (k - 0.5)


@nrp.MapRobotSubscriber("imu", Topic("/robot/imu", sensor_msgs.msg.Imu))
@nrp.MapVariable("speed_command", scope=nrp.GLOBAL, initial_value=0.0)
@nrp.MapVariable("exploration", scope=nrp.GLOBAL, initial_value=1.0)
@nrp.MapVariable("fall_level", scope=nrp.GLOBAL, initial_value=1.0)
@nrp.MapVariable("previous", initial_value=None)
@nrp.MapSpikeSource("dopamine", nrp.map_neurons(range(2), lambda i: nrp.brain.dopamine[i]),
                    nrp.poisson, weight=1.0, delay=1.0)
@nrp.MapSpikeSource("hold", nrp.map_neurons(range(2), lambda i: nrp.brain.dopamine[i]),
                    nrp.fixed_frequency, weight=1.0, delay=1.0)
@nrp.MapCSVRecorder("rates", filename="dopamine_rates.csv", headers=["t", "rate"])
@nrp.Robot2Neuron()
def dopamine(t, imu, speed_command, exploration, fall_level, previous, dopamine, hold, rates):
    z = 0.0
    reading = imu.value
    if reading is not None:
        pitch, rate, speed = reading.pitch, reading.angular_velocity.y, speed_command.value
        s = pitch + TAU_S * rate + K_V * speed
        last = previous.value
        if (last is not None and abs(pitch - last[0]) < RESET_JUMP and abs(pitch) < HOPELESS
                and abs(speed) < SATURATED):
            now = sum(curves(pitch, rate, speed), [])
            delta = predict_and_learn(last[2] + now, abs(last[1]) - abs(s))
            z = max(-CLIP, min(CLIP, delta / SCALE))
        previous.value = (pitch, s, state_features(pitch, rate, speed))
    level = max(0.0, D0 * (1.0 + z / CLIP) - COST_HZ * exploration.value**2)
    g = fall_level.value
    held, request = regular(D0 * (1.0 - g))
    hold.rate = request
    dopamine.rate = g * level + (D0 * (1.0 - g) - held)
    level = g * level + (1.0 - g) * D0
    rates.record_entry(t, level)
