# TF3 (Neuron2Robot): motor activity to a forward-speed command.
#
# Activity A = max(0, V_m - V_rest) / (V_th - V_rest) + spikes in the period, V_rest being the
# motor neurons' biased resting potential (E_L + I_e tau_m / C_m = -58 mV) and V_th -55 mV. The
# multiplier motor neuron scales the main one ("voltage multiplier"): a = sign(e) * 1 m/s^2 *
# A_main * (1 + 0.5 A_mult), integrated into the speed command (clipped to +-1.5 m/s).
V_REST = -58.0
V_TH = -55.0
PERIOD = 0.02


def activity(voltmeter, spikes):
    return max(0.0, voltmeter.voltage - V_REST) / (V_TH - V_REST) + len(spikes.times)


@nrp.MapSpikeSink("main_v", nrp.brain.motor_main, nrp.voltmeter)
@nrp.MapSpikeSink("main_spikes", nrp.brain.motor_main, nrp.spike_recorder)
@nrp.MapSpikeSink("mult_v", nrp.brain.motor_mult, nrp.voltmeter)
@nrp.MapSpikeSink("mult_spikes", nrp.brain.motor_mult, nrp.spike_recorder)
@nrp.MapVariable("error", scope=nrp.GLOBAL, initial_value=0.0)
@nrp.MapVariable("velocity", scope=nrp.GLOBAL, initial_value=0.0)
@nrp.Neuron2Robot(Topic("/robot/cmd_vel", geometry_msgs.msg.Twist))
def drive(t, main_v, main_spikes, mult_v, mult_spikes, error, velocity):
    sign = (error.value > 0) - (error.value < 0)
    push = sign * activity(main_v, main_spikes) * (1.0 + 0.5 * activity(mult_v, mult_spikes))
    velocity.value = max(-1.5, min(1.5, velocity.value + push * PERIOD))
    return geometry_msgs.msg.Twist(linear=geometry_msgs.msg.Vector3(x=velocity.value))
