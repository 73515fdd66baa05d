# CANDIDATE R2 (not shipped): R1 (the shipped rule with a regular dopamine train) with the
# learning gain equal to the exploration level, which (explore.py, floor 0 pA) goes to 0 once
# the robot stays up: standing, dopamine sits exactly at b and the weights freeze.
# R1:
# Dopamine neurons are driven by nrp.fixed_frequency (regular spikes) instead of nrp.poisson:
# with Poisson dopamine at b, the always-on eligibility times the dopamine's shot noise is a
# random walk of the weights (a robust frozen controller relapses in ~140 s with plasticity
# on and zero-mean Poisson dopamine; with a regular train at b it stays up, weights frozen).
# fixed_frequency tops out at 500 Hz a neuron, so D0 = 250 Hz and b = 0.5, A_plus/A_minus
# doubled (self_balancing.yaml): the same expected weight change per unit z as the shipped rule.
# The critic as numpy vectors (same features, same NLMS fit).
import numpy as np
TAU_S = 0.1  # s
K_V = 0.1  # rad per m/s
D0 = 250.0  # Hz per dopamine neuron at zero prediction error
SCALE = 0.015  # rad of prediction error per unit of z
CLIP = 3.0
COST_HZ = 3.75
ETA = 0.02  # critic learning rate
RESET_JUMP = 0.15  # rad
HOPELESS = 0.3  # rad
SATURATED = 1.45  # m/s
P_CENTRES = np.linspace(-0.6, 0.6, 16)
R_CENTRES = np.linspace(-3.0, 3.0, 6)
CRITIC = {"w": None}  # module state: the fit survives robot resets


def tuning(value, centres):
    span = centres[-1]
    step = centres[1] - centres[0]
    clipped = min(span, max(-span, value))
    return np.exp(-(((centres - clipped) / step) ** 2) / 2.0)


def curves(pitch, rate, speed):
    v = max(-1.0, min(1.0, speed / 1.5))
    return tuning(pitch, P_CENTRES), tuning(rate, R_CENTRES), np.array([max(0.0, v), max(0.0, -v)])


def state_features(pitch, rate, speed):
    p, r, v = curves(pitch, rate, speed)
    return np.concatenate(([1.0], p, r, v, np.outer(p, r).ravel()))


def predict_and_learn(features, reward):
    if CRITIC["w"] is None:
        CRITIC["w"] = np.zeros(len(features))
    w = CRITIC["w"]
    delta = reward - float(w @ features)
    w += (ETA * delta / (float(features @ features) + 1e-6)) * features
    return delta


@nrp.MapRobotSubscriber("imu", Topic("/robot/imu", sensor_msgs.msg.Imu))
@nrp.MapVariable("speed_command", scope=nrp.GLOBAL, initial_value=0.0)
@nrp.MapVariable("exploration", scope=nrp.GLOBAL, initial_value=1.0)
@nrp.MapVariable("previous", initial_value=None)
@nrp.MapSpikeSource("dopamine", nrp.map_neurons(range(2), lambda i: nrp.brain.dopamine[i]),
                    nrp.fixed_frequency, weight=1.0, delay=1.0)
@nrp.MapCSVRecorder("rates", filename="dopamine_rates.csv", headers=["t", "rate"])
@nrp.Robot2Neuron()
def dopamine(t, imu, speed_command, exploration, previous, dopamine, rates):
    z = 0.0
    reading = imu.value
    if reading is not None:
        pitch, rate, speed = reading.pitch, reading.angular_velocity.y, speed_command.value
        s = pitch + TAU_S * rate + K_V * speed
        last = previous.value
        if (last is not None and abs(pitch - last[0]) < RESET_JUMP and abs(pitch) < HOPELESS
                and abs(speed) < SATURATED):
            now = np.concatenate(curves(pitch, rate, speed))
            delta = predict_and_learn(np.concatenate((last[2], now)), abs(last[1]) - abs(s))
            z = exploration.value * max(-CLIP, min(CLIP, delta / SCALE))
        previous.value = (pitch, s, state_features(pitch, rate, speed))
    level = max(0.0, D0 * (1.0 + z / CLIP) - COST_HZ * exploration.value**2)
    dopamine.rate = level
    rates.record_entry(t, level)
