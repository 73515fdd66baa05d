# CANDIDATE R5 (not shipped; explore.py as R4's, plus the fall level shared as fall_level): the shipped explore.py; once the robot has stood ~46 s after its
# last fall (fall level < FREEZE) no exploration current, and exploration.value = 0 tells
# dopamine.py to stop learning.
# Exploration (Robot2Neuron): a zero-mean current pushing the two motor neurons in opposite
# directions (+x into motor[0], -x into motor[1]), x an Ornstein-Uhlenbeck process held for
# a period and correlated over ~4 periods (RHO per period, tau = 80 ms), so the push that
# explored is still on when its effect comes back as dopamine two periods later. Its size
# anneals with the recent fall rate: SIGMA_PA while the robot falls five times in 20 s or more,
# down to SIGMA_MIN_PA once it stays up. The level (0..1) is shared with dopamine.py.
import math
SIGMA_PA = 100.0
SIGMA_MIN_PA = 20.0
RHO = 0.78
FALLS_FULL = 5.0  # recent falls at which exploration is full
FALL_TAU_S = 20.0  # memory of the recent-falls count
FREEZE = 0.02  # CANDIDATE R4: below this fall level (~46 s after one fall) learning and exploration stop
RESET_JUMP = 0.15  # rad: a pitch jump this large between periods is a reset after a fall
PERIOD_S = 0.02
STATE = {"x": 0.0, "falls": FALLS_FULL, "pitch": None}  # module state survives robot resets


@nrp.MapVariable("exploration", scope=nrp.GLOBAL, initial_value=1.0)
@nrp.MapVariable("fall_level", scope=nrp.GLOBAL, initial_value=1.0)
@nrp.MapRobotSubscriber("imu", Topic("/robot/imu", sensor_msgs.msg.Imu))
@nrp.MapSpikeSource("current", nrp.map_neurons(range(2), lambda i: nrp.brain.motor[i]),
                    nrp.dc_source)
@nrp.Robot2Neuron()
def explore(t, exploration, fall_level, imu, current):
    reading = imu.value
    if reading is not None:
        if STATE["pitch"] is not None and abs(reading.pitch - STATE["pitch"]) > RESET_JUMP:
            STATE["falls"] += 1.0
        STATE["pitch"] = reading.pitch
    STATE["falls"] *= math.exp(-PERIOD_S / FALL_TAU_S)
    level = min(1.0, STATE["falls"] / FALLS_FULL)
    sigma = SIGMA_MIN_PA + (SIGMA_PA - SIGMA_MIN_PA) * level
    if level < FREEZE:
        sigma = 0.0
        STATE["x"] = 0.0
    exploration.value = sigma / SIGMA_PA  # 0: frozen (dopamine.py holds dopamine at b)
    fall_level.value = level if level >= FREEZE else 0.0
    STATE["x"] = RHO * STATE["x"] + sigma * math.sqrt(1.0 - RHO**2) * random.gauss(0.0, 1.0)
    current.amplitude = [STATE["x"] / 1000.0, -STATE["x"] / 1000.0]  # nA
