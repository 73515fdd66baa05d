# Robot2Neuron: the speed pair encodes the commanded speed plus the odometry's distance from the
# start over T_X (x: the speed command integrated, back to 0 when the robot is reset after a
# fall), a push-pull pair: speed[0] fires for u > 0, speed[1] for u < 0, PEAK_HZ at LIMIT.
# The x term is integral action on the speed: a controller that leans against u holds its
# position on average, where a speed-only term leaves a steady speed against a steady push.
PEAK_HZ = 1000.0
LIMIT = 1.5
T_X = 20.0  # s
PERIOD_S = 0.02
RESET_JUMP = 0.15  # rad: a pitch jump this large between periods is a reset after a fall
STATE = {"x": 0.0, "pitch": None}


@nrp.MapRobotSubscriber("imu", Topic("/robot/imu", sensor_msgs.msg.Imu))
@nrp.MapVariable("speed_command", scope=nrp.GLOBAL, initial_value=0.0)
@nrp.MapSpikeSource("speed", nrp.map_neurons(range(2), lambda i: nrp.brain.speed[i]),
                    nrp.poisson, weight=1.0, delay=1.0)
@nrp.Robot2Neuron()
def encode_speed(t, imu, speed_command, speed):
    reading = imu.value
    if reading is not None:
        if STATE["pitch"] is not None and abs(reading.pitch - STATE["pitch"]) > RESET_JUMP:
            STATE["x"] = 0.0
        STATE["pitch"] = reading.pitch
    STATE["x"] += speed_command.value * PERIOD_S
    u = speed_command.value + STATE["x"] / T_X
    v = max(-LIMIT, min(LIMIT, u)) / LIMIT
    speed.rate = [PEAK_HZ * max(0.0, v), PEAK_HZ * max(0.0, -v)]
