# TF3 (Neuron2Robot): the motor neurons to a forward-speed command. motor[0] accelerates the
# robot forward, motor[1] backward, GAIN m/s^2 per spike in the period; the acceleration is
# integrated into the speed command (clipped to +-1.5 m/s), which is shared as speed_command.
# Which of them should fire when is what the network learns.
GAIN = 2.0
PERIOD_S = 0.02
LIMIT = 1.5


@nrp.MapSpikeSink("motor", nrp.brain.motor, nrp.spike_recorder)
@nrp.MapVariable("speed", global_key="speed_command", scope=nrp.GLOBAL, initial_value=0.0)
@nrp.Neuron2Robot(Topic("/robot/cmd_vel", geometry_msgs.msg.Twist))
def drive(t, motor, speed):
    forward = sum(1 for neuron, _ in motor.times if neuron == 0)
    backward = len(motor.times) - forward
    accel = GAIN * (forward - backward)
    speed.value = max(-LIMIT, min(LIMIT, speed.value + accel * PERIOD_S))
    return geometry_msgs.msg.Twist(linear=geometry_msgs.msg.Vector3(x=speed.value))
