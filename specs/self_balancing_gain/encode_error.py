# TF1 (Robot2Neuron): the pitch error, encoded by Gaussian receptive fields (the paper's eq. 1).
#
# e = pitch + 0.08 s * pitch rate + 0.015 s * commanded speed + 0.01 /m * distance from the start
# (rad; the last term keeps the robot off the arena walls). Each sensory neuron i of a
# population of N gets a Poisson rate alpha * exp(-(i - b)^2 / (2 c^2)), b placing the peak over
# [-pi/2, pi/2]; the peak alpha = 400 Hz * min(1, |e| / 0.35 rad) shrinks with the error.
import math


def gaussian_rates(error, size, width, peak):
    clipped = max(-math.pi / 2, min(math.pi / 2, error))
    centre = (clipped + math.pi / 2) / math.pi * (size - 1)
    return [peak * math.exp(-((i - centre) ** 2) / (2.0 * width**2)) for i in range(size)]


@nrp.MapRobotSubscriber("imu", Topic("/robot/imu", sensor_msgs.msg.Imu))
@nrp.MapRobotSubscriber("pose", Topic("/robot/pose", geometry_msgs.msg.Pose))
@nrp.MapVariable("error", scope=nrp.GLOBAL, initial_value=0.0)
@nrp.MapVariable("velocity", scope=nrp.GLOBAL, initial_value=0.0)
@nrp.MapSpikeSource("main", nrp.map_neurons(range(18), lambda i: nrp.brain.sensory_main[i]),
                    nrp.poisson, weight=1.0, delay=1.0)
@nrp.MapSpikeSource("mult", nrp.map_neurons(range(6), lambda i: nrp.brain.sensory_mult[i]),
                    nrp.poisson, weight=1.0, delay=1.0)
@nrp.Robot2Neuron()
def encode_error(t, imu, pose, error, velocity, main, mult):
    reading, where = imu.value, pose.value
    if reading is None or where is None:
        return
    e = (reading.pitch + 0.08 * reading.angular_velocity.y + 0.015 * velocity.value
         + 0.01 * where.position.x)
    error.value = e
    peak = 400.0 * min(1.0, abs(e) / 0.35)
    main.rate = gaussian_rates(e, 18, 1.0, peak)
    mult.rate = gaussian_rates(e, 6, 0.8, peak)
